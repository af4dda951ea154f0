"""``ttb_env/ShipImpactSpeedControl-v1``: a vessel-collision alert, minutes ahead, and the
train's speed.

Case A (the sea-crossing continuous bridge, 6 x 80 m on 38 m piers, the double-deck
train at a line speed of 150 km/h; the first ``coaches`` of it) with the coupled
physics of v0, and what a real bridge over a shipping lane has: vessel-traffic
monitoring (AIS, radar, CCTV anti-collision systems) that raises an **alert** when a
vessel leaves the channel on a course towards a pier, with a predicted time of impact,
the pier and a severity estimate. Most alerts end with an **all-clear** (the vessel
turns away); some end in an impact at the true time; a few impacts come with no alert,
only v0's post-onset warning. The agent sets traction or service braking every
``control_interval_s``: stopping on every alert is safe and slow, holding line speed is
fast and sometimes puts the train on the deck when the pier is hit.

Two fidelities share the spaces, the sampling and the train's longitudinal dynamics:

- ``fidelity="full"`` (default): the coupled solver from ``settle_s`` before the train
  can reach the bridge (or from an impact's onset within ``reach_m``), the longitudinal
  dynamics alone before (fast-forward, :mod:`ttb_env.envs.speed_control`);
- ``fidelity="surrogate"``: the longitudinal dynamics all the way; at an impact's onset
  a surrogate (``surrogates/bundled/ship-impact-v1``, trained on a campaign of this
  environment's own full-fidelity episodes, :mod:`ttb.episodes`) gives the mean
  and std of the crossing's max Y/Q and dQ/Q0 from the train's speed, head position and
  acceleration at that instant, the impact type, peak force, pier and profile; the step
  cost is the probability that either exceeds its limit. For training; evaluate on the
  full physics.

Action space
------------
As v0: ``Box(-1, 1, (1,), float32)``, the fraction of the traction envelope (> 0) or of
the full service brake (< 0); no traction above line speed. Brake dead time 0.5 s,
build-up 2.5 s, jerk limit 0.75 m/s^3 (:mod:`ttb_env.vehicle.longitudinal`).

Observation space
-----------------
``Box(-10, 10, (n,), float32)``, ``n = 17 + 2 n_deck_sensors (+ 2)``: v0's entries 0-7
and its deck sensors, then the alert and the train's timing:

=====  ==============================================================  ===============
index  observation                                                     normalisation
=====  ==============================================================  ===============
0-3    speed, head from the bridge start, tail from its end, line      as v0
       speed
4      impact warning (after the onset: v0's warning, latency          0 or 1
       ``warning_latency_s``)
5      time since the impact warning                                   / 10 s
6      train longitudinal acceleration                                 / 1 m/s^2
7      largest car-body acceleration of the last interval (0 while     / 1 m/s^2
       fast-forwarded, in the surrogate fidelity, or with
       ``observe_monitoring=False``)
8..    deck sensors (with the impact warning; 0 in the surrogate       as v0
       fidelity or with ``observe_monitoring=False``)
+0     alert active (from the alert to the all-clear or the impact     0 or 1
       warning)
+1     predicted time to impact (0 without an alert)                   / 60 s
+2     its standard deviation (0 without an alert)                     / 60 s
+3     reported impact type: +1 bulbous bow, -1 barge, 0 no alert      -
+4     reported peak force (0 without an alert)                        / 40 MN
+5     alerted pier's position from the head (0 without an alert)      / bridge length
+6     all-clear (the vessel turned away)                              0 or 1
+7     time for the head to reach the bridge at the current speed      / 60 s
       (0 once it is on it)
+8     time for the tail to clear the bridge at the current speed      / 60 s
last2  running maxima of Y/Q and dQ/Q0 (``observe_safety_indices``,    / their limits
       privileged; 0 in the surrogate fidelity)
=====  ==============================================================  ===============

The prediction's error is one draw per episode, ``z`` ~ N(0, 1), scaled by a standard
deviation that shrinks as the vessel approaches: the predicted time to impact at time
``t`` is ``max(0, tau + z sigma(tau))`` with ``tau`` the true time left and ``sigma(tau)
= time_sigma_frac tau + time_sigma_min_s``. Nothing privileged by default.

Reward
------
As v0: ``-(time lost against line speed, s) - comfort_weight * dt * (car-body
acceleration / 1 m/s^2)^2`` (the comfort term is 0 while fast-forwarded and in the
surrogate fidelity).

Cost
----
``cost="exceedance"`` (default): v0's, 1 in a step where a processed Y/Q or dQ/Q0
exceeded its limit on the bridge or a wheel left the rail. ``cost="margin"``: dense,
``max(0, r - theta) / (1 - theta)`` with ``r`` the larger of the step's maximum Y/Q and
dQ/Q0 relative to their limits and ``theta = margin_threshold`` (default 0.5); 1 on a
derailment. Surrogate fidelity (either choice): the exceedance probability
``1 - Phi((l_YQ - m_YQ)/s_YQ) Phi((l_dQ - m_dQ)/s_dQ)`` on the step of the onset, 0
elsewhere; ``info["exceeded"]`` is then a Bernoulli draw of it (from
``self.np_random``), ``y_q_max`` and ``dq_q0_max`` the surrogate's means. Evaluation
always reports the exceedance rate (``info["exceeded"]``).

Termination and truncation
--------------------------
As v0: terminated when the tail has cleared the bridge by ``clear_margin_m`` or a wheel
leaves the rail; truncated at ``max_episode_s`` (default: the run from the farthest
start at line speed plus 300 s) or on a diverging solver.

Episode sampling (from ``self.np_random``; every value a key of ``info["event"]``, fixed
by ``reset(options=...)``)
-------------------------------------------------------------------------------------
=====================  ==================================================================
``detected``           False with ``p_undetected`` (default 0.1, ASSUMED): an impact with
                       no alert, only the post-onset warning
``impact``             an alert ends in an impact with ``p_impact`` (default 0.4,
                       ASSUMED; most alerts end without one); always True when not
                       detected
``impact_type``        ``impact_types`` (default barge and bulb, equally likely)
``peak_force_MN``      uniform on ``peak_force_MN`` (default 20-40 MN: alerts concern
                       vessels on a collision course, whose impact the bridge feels;
                       below 20 MN no index came near a limit in v0's runs)
``pier``               uniform over ``piers`` (default all five)
``impact_head_x_m``    where the head would be at the (true or nominal) impact time had
                       it kept line speed: uniform on ``impact_head_x_m`` (default from
                       200 m before the bridge to the tail leaving it: the alerts that
                       concern this train)
``alert_time_s``       uniform on ``alert_after_s`` (default 5-15 s after the start)
``lead_s``             alert to impact: uniform on ``lead_s`` (default 60-240 s; the
                       Key Bridge, 2024: alarms 4 min and the ship's radio call 1 3/4 min
                       before the impact, NTSB preliminary report as quoted in the
                       press; the Great Belt West Bridge, 2005: 12.5 min from the
                       ship's turn, Danish parliamentary answer of 26 April 2005)
``impact_time_s``      ``alert_time_s + lead_s`` (derived: not an option)
``start_head_x_m``     ``impact_head_x_m - line speed x impact_time_s`` (recomputed from
                       the options unless given)
``start_speed_kmh``    the line speed
``time_error_z``       N(0, 1), the prediction's error in standard deviations
``type_reported``      the true type, the other with ``p_type_error`` (0.1, ASSUMED)
``force_reported_MN``  ``peak force x exp(force_sigma N(0, 1))``, ``force_sigma`` 0.2
                       (ASSUMED)
``clear_fraction``     f: the all-clear of an alert without impact comes at
                       ``clear_time_s = alert_time_s + f lead_s``; uniform on
                       ``clear_after`` (default 0.3-1.0, ASSUMED)
``warning_latency_s``  post-onset warning: uniform on ``warning_latency_s`` (default
                       0.5-3 s, as v0)
``seed``, ``profile``  the irregularity seed; the wheel-rail pair (as v0)
=====================  ==================================================================

Arguments
---------
v0's (``scenario``, ``overrides``, ``solver``, ``coaches`` (default 2 here: the
training size; 8 is the published train), ``control_interval_s`` (default 1 s here: a
speed decision per second over an episode of minutes), the limits,
``observe_safety_indices``, ``clear_margin_m``, ``max_episode_s``, ``comfort_weight``,
``profiles``, ``render_mode``) and the distributions above, plus:

=========================  =================================================================
``fidelity``               ``"full"`` (default) or ``"surrogate"``
``surrogate``              bundled name or folder of the surrogate (default
                           ``"ship-impact-v1"``; read only by the surrogate fidelity)
``cost``                   ``"exceedance"`` (default) or ``"margin"``
``margin_threshold``       theta of the margin cost (default 0.5)
``observe_monitoring``     car-body and deck-sensor entries (default True; False zeroes
                           them, so a policy sees the same inputs in both fidelities)
``settle_s``               coupled running before the head can reach the bridge (default
                           :data:`SETTLE_S`, 15.0 s; None: the whole approach coupled)
``reach_m``                an impact with the head farther than this before the bridge
                           rings down before the train arrives (default :data:`REACH_M`)
=========================  =================================================================
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from surrogates.bundled import resolve
from surrogates.surrogate import Surrogate
from ttb_env.checks import MAX_IMPACT_FORCE_MN
from ttb_env.envs.ship_impact import impact_choices
from ttb_env.envs.speed_control import SpeedControlEnv, TrainKinematics, _range
from ttb_env.events.kinds import impact_shapes
from ttb_env.simulation import excitation_for, impact_force
from ttb_env.solver import Impact

#: coupled running before the head reaches the bridge (s): the slowest decaying motion
#: of the case-A coaches at line speed is the car-body lateral mode, -Re(lambda) =
#: 0.1549 1/s (motor coach) and 0.1673 1/s (trailer), 0.46 Hz (LinearStability on the
#: new pair, 3 mm, with the coaches' yaw dampers of issue 31); a start transient falls to
#: 10 % in ln(10) / 0.1549 = 14.9 s (619 m at 150 km/h), rounded up (21.5 s before issue
#: 31, with the dashpot yaw damping). Checked in tests/test_envs_v1.py.
SETTLE_S = 15.0
#: every mode of case A's bridge decays at least as exp(-alpha t / 2) (Rayleigh
#: damping, alpha = 0.1 1/s): to 5 % in 60 s, 2500 m at line speed; an impact with the
#: head farther than 2500 m + SETTLE_S at line speed (3125 m with 15.0 s; the 3400 m
#: were set with the 21.5 s of before issue 31 and kept as a margin) before the bridge
#: has rung down when the train arrives
REACH_M = 3400.0
#: the alert's and the timing's entries at the end of the observation
N_ALERT_OBS = 9
#: normalisation of the alert observations
ALERT_TIME_SCALE_S = 60.0
FORCE_SCALE_MN = 40.0
#: the surrogate describes onsets with the head this far before the bridge at most (m);
#: farther, the crossing is taken as unaffected by the impact (cost 0)
SURROGATE_NEAREST_M = -1500.0

class ShipImpactAlertEnv(SpeedControlEnv):
    """See the module docstring."""

    #: v1's values of the shared loop's arguments (``ttb env info`` reports them)
    # profiles: the pair its bundled surrogate and policies were built on ("new", case A's
    # default before issue 31 put case A on one track, new-0.05 and worn); the rebuild
    # (issue 33) retrains them on case A's pairs
    DEFAULTS = {"coaches": 2, "control_interval_s": 1.0, "settle_s": SETTLE_S, "reach_m": REACH_M,
                "profiles": ("new",)}
    #: shared-loop arguments v1 refuses (it places the train from the alert's timing)
    REFUSED = ("approach_m",)

    def __init__(self, *args, fidelity: str = "full", surrogate: str = "ship-impact-v1",
                 impact_types: tuple[str, ...] | None = None,
                 peak_force_MN: tuple[float, float] = (20.0, 40.0),
                 piers: tuple[int, ...] | None = None,
                 impact_head_x_m: tuple[float, float] | None = None,
                 lead_s: tuple[float, float] = (60.0, 240.0),
                 alert_after_s: tuple[float, float] = (5.0, 15.0),
                 p_impact: float = 0.4, p_undetected: float = 0.1,
                 time_sigma_frac: float = 0.15, time_sigma_min_s: float = 2.0,
                 p_type_error: float = 0.1, force_sigma: float = 0.2,
                 clear_after: tuple[float, float] = (0.3, 1.0),
                 warning_latency_s: tuple[float, float] = (0.5, 3.0),
                 observe_monitoring: bool = True, **kwargs):
        if fidelity not in ("full", "surrogate"):
            raise ValueError(f"fidelity = {fidelity!r}: must be 'full' or 'surrogate'")
        for name, p in (("p_impact", p_impact), ("p_undetected", p_undetected),
                        ("p_type_error", p_type_error)):
            if not (isinstance(p, (int, float)) and 0.0 <= p <= 1.0):
                raise ValueError(f"{name} = {p!r}: must be a probability in [0, 1]")
        for name, v, hi in (("time_sigma_frac", time_sigma_frac, 1.0),
                            ("time_sigma_min_s", time_sigma_min_s, 60.0),
                            ("force_sigma", force_sigma, 1.0)):
            if not (isinstance(v, (int, float)) and 0.0 <= v <= hi):
                raise ValueError(f"{name} = {v!r}: must be in [0, {hi:g}]")
        lead = _range("lead_s", lead_s, 1.0, 1800.0, "s")
        after = _range("alert_after_s", alert_after_s, 0.0, 600.0, "s")
        if "approach_m" in kwargs:
            raise ValueError("approach_m: v1 places the train from the alert's timing "
                             "(impact_head_x_m, alert_after_s, lead_s), not by an approach")
        kwargs = {**self.DEFAULTS, **kwargs}
        self._lead, self._after = lead, after
        super().__init__(*args, approach_m=0.0, **kwargs)
        V, L = self.line_speed_m_s, self.bridge_length_m
        self.impact_types, self.piers = impact_choices(self.scenario, impact_types, piers)
        self.peak_force_MN = _range("peak_force_MN", peak_force_MN, 1e-3, MAX_IMPACT_FORCE_MN, "MN")
        far = L + self.train_length_m
        self.impact_head_x_m = _range("impact_head_x_m", impact_head_x_m or (-200.0, far),
                                      -1e4, far, "m")
        self.clear_after = _range("clear_after", clear_after, 0.0, 1.0, "of the lead time")
        self.warning_latency_s = _range("warning_latency_s", warning_latency_s, 0.0, 60.0, "s")
        self.p_impact, self.p_undetected = float(p_impact), float(p_undetected)
        self.p_type_error, self.force_sigma = float(p_type_error), float(force_sigma)
        self.time_sigma_frac, self.time_sigma_min_s = float(time_sigma_frac), float(time_sigma_min_s)
        self.observe_monitoring = bool(observe_monitoring)
        self.fidelity = fidelity
        # the farthest start: the latest impact time with the nearest impact position
        self.approach_m = V * (after[1] + lead[1]) - self.impact_head_x_m[0]
        if kwargs.get("max_episode_s") is None:
            self.max_episode_s = (self.approach_m + far + self.clear_margin_m) / V + 300.0
        self._surrogate = None
        if fidelity == "surrogate":
            self._surrogate = Surrogate.load(resolve(surrogate))
            self._check_surrogate()
        self._limits = {"max_derailment_coefficient": self.derailment_limit,
                        "max_unloading_ratio": self.unloading_limit}
        self._surrogate_name = surrogate

    # ------------------------------------------------------------------ sampling
    def _sample_event(self, rng: np.random.Generator) -> dict:
        V = self.line_speed_m_s
        detected = bool(rng.random() >= self.p_undetected)
        impact = (not detected) or bool(rng.random() < self.p_impact)
        kind = str(rng.choice(self.impact_types))
        force = float(rng.uniform(*self.peak_force_MN))
        x_imp = float(rng.uniform(*self.impact_head_x_m))
        t_alert = float(rng.uniform(*self._after))
        lead = float(rng.uniform(*self._lead))
        t_imp = t_alert + lead
        flip = bool(rng.random() < self.p_type_error)
        f_clear = float(rng.uniform(*self.clear_after))
        other = {"barge": "bulb", "bulb": "barge"}[kind]
        return {"detected": detected, "impact": impact, "impact_type": kind,
                "peak_force_MN": force, "pier": int(rng.choice(self.piers)),
                "impact_head_x_m": x_imp, "alert_time_s": t_alert, "lead_s": lead,
                "impact_time_s": t_imp, "start_head_x_m": x_imp - V * t_imp,
                "start_speed_kmh": 3.6 * V, "time_error_z": float(rng.standard_normal()),
                "type_reported": other if flip else kind,
                "force_reported_MN": force * math.exp(self.force_sigma * rng.standard_normal()),
                "clear_fraction": f_clear, "clear_time_s": t_alert + f_clear * lead,
                "warning_latency_s": float(rng.uniform(*self.warning_latency_s)),
                "seed": int(rng.integers(2**31 - 1))}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        derived = sorted({"impact_time_s", "clear_time_s"} & set(options or ()))
        if derived:
            raise ValueError(f"reset options: {derived[0]} is derived (impact_time_s = "
                             "alert_time_s + lead_s, clear_time_s = alert_time_s + "
                             "clear_fraction x lead_s); give those instead")
        self._given = set(options or ())
        self._event_done, self._event_outcome = False, None
        return super().reset(seed=seed, options=options)

    def _check_event(self, event: dict) -> None:
        V = self.line_speed_m_s
        shapes = impact_shapes()
        n_p = len(self.scenario.bridge.pier_x_m)
        far = self.bridge_length_m + self.train_length_m
        checks = (
            ("detected", isinstance(event["detected"], (bool, np.bool_)), "True or False"),
            ("impact", isinstance(event["impact"], (bool, np.bool_)), "True or False"),
            ("impact_type", event["impact_type"] in shapes, " or ".join(map(repr, shapes))),
            ("type_reported", event["type_reported"] in shapes, " or ".join(map(repr, shapes))),
            ("peak_force_MN", _num(event["peak_force_MN"], 1e-3, MAX_IMPACT_FORCE_MN),
             f"in [0.001, {MAX_IMPACT_FORCE_MN:g}] MN"),
            ("force_reported_MN", _num(event["force_reported_MN"], 0.0, 1e4), "in [0, 10000] MN"),
            ("pier", event["pier"] in range(1, n_p + 1) and not isinstance(event["pier"], bool),
             f"a pier number in 1..{n_p}"),
            ("impact_head_x_m", _num(event["impact_head_x_m"], -1e5, far), f"in [-100000, {far:g}] m"),
            ("alert_time_s", _num(event["alert_time_s"], 0.0, 1e4), "in [0, 10000] s"),
            ("lead_s", _num(event["lead_s"], 0.0, 1e4), "in [0, 10000] s"),
            ("start_speed_kmh", _num(event["start_speed_kmh"], 0.0, 3.6 * V),
             f"in [0, {3.6 * V:g}] km/h (the line speed)"),
            ("time_error_z", _num(event["time_error_z"], -10.0, 10.0), "in [-10, 10]"),
            ("warning_latency_s", _num(event["warning_latency_s"], 0.0, 60.0), "in [0, 60] s"),
            ("seed", isinstance(event["seed"], (int, np.integer)) and not isinstance(event["seed"], bool)
             and 0 <= event["seed"] < 2**31, "an integer in [0, 2^31)"))
        for key, ok, allowed in checks:
            if not ok:
                raise ValueError(f"reset options: {key} = {event[key]!r}: must be {allowed}")
        if not event["detected"] and not event["impact"]:
            raise ValueError("reset options: impact = False with detected = False: an "
                             "undetected event is an impact")
        if not _num(event["clear_fraction"], 0.0, 1.0):
            raise ValueError(f"reset options: clear_fraction = {event['clear_fraction']!r}: "
                             "must be in [0, 1]")
        event["impact_time_s"] = event["alert_time_s"] + event["lead_s"]
        event["clear_time_s"] = event["alert_time_s"] + event["clear_fraction"] * event["lead_s"]
        if "start_head_x_m" not in self._given:
            event["start_head_x_m"] = event["impact_head_x_m"] - V * event["impact_time_s"]
        for key, lo, hi in (("impact_time_s", 0.0, self.max_episode_s),
                            ("start_head_x_m", -1e5, 0.0)):
            if not _num(event[key], lo, hi):
                raise ValueError(f"reset options: {key} = {event[key]!r}: must be in "
                                 f"[{lo:g}, {hi:g}]")

    # ------------------------------------------------------------------ physics
    def _start(self) -> tuple[float, float]:
        return float(self.event["start_head_x_m"]), float(self.event["start_speed_kmh"]) / 3.6

    def _event_time_s(self) -> float:
        return float(self.event["impact_time_s"]) if self.event["impact"] else math.inf

    def _excitation(self, event: dict):
        if self.fidelity == "surrogate":
            return None
        s = replace(self.scenario, seed=int(event["seed"]))
        ex = excitation_for(s, self.model, start_x_m=float(event["start_head_x_m"]))
        if not event["impact"]:
            return replace(ex, impact=None)       # not the scenario's own event either
        e = replace(s.event, type=event["impact_type"], peak_force_MN=event["peak_force_MN"],
                    start_time_s=0.0)
        return replace(ex, impact=Impact(impact_force(replace(s, event=e)), int(event["pier"]),
                                         "time", float(event["impact_time_s"])))

    def _fast_forward(self, st: TrainKinematics) -> bool:
        return self.fidelity == "surrogate" or super()._fast_forward(st)

    # ------------------------------------------------------------------ surrogate fidelity
    def _check_surrogate(self) -> None:
        sur = self._surrogate
        need = set(SURROGATE_INPUTS)
        if set(sur.keys) != need:
            raise ValueError(f"surrogate {self._surrogate_name if hasattr(self, '_surrogate_name') else ''}: "
                             f"inputs {sorted(sur.keys)}, need {sorted(need)}")
        env = sur.meta.get("environment") or {}
        for key, mine in (("coaches", self.model.n_coaches),
                          ("consist", self.scenario.train.consist),
                          ("line_speed_kmh", round(3.6 * self.line_speed_m_s, 6))):
            if key in env and env[key] != mine:
                raise ValueError(f"surrogate: trained with {key} = {env[key]!r}, this "
                                 f"environment has {mine!r}")
        levels = {p.key: set(p.levels) for p in sur.parameters if p.categorical}
        for key, have in (("event.type", self.impact_types), ("event.pier", self.piers),
                          ("contact.profile", self.profiles)):
            if set(have) - levels.get(key, set()):
                raise ValueError(f"surrogate: the environment draws {key} {sorted(have)}, the "
                                 f"surrogate knows {sorted(levels.get(key, ()))}")

    def exceedance_probability(self, speed_m_s: float, head_x_m: float, accel_m_s2: float,
                               event: dict) -> tuple[float, float, float]:
        """The surrogate's probability that the crossing exceeds a limit when the impact
        of ``event`` starts with the train at ``speed_m_s``, ``head_x_m`` and
        ``accel_m_s2``, with the predicted means of max Y/Q and dQ/Q0."""
        if head_x_m < SURROGATE_NEAREST_M:
            return 0.0, 0.0, 0.0
        sur = self._surrogate
        points = sur.clip_to_range([{
            "episode.speed_kmh": 3.6 * speed_m_s, "episode.head_x_m": head_x_m,
            "episode.accel_m_s2": accel_m_s2, "event.type": event["impact_type"],
            "event.peak_force_MN": float(event["peak_force_MN"]),
            "event.pier": int(event["pier"]), "contact.profile": event["profile"]}])
        pred = sur.predict(points)
        p = sur.exceedance_from(pred, self._limits)
        return (float(p[0]), float(pred["max_derailment_coefficient"]["mean"][0]),
                float(pred["max_unloading_ratio"]["mean"][0]))

    def _at_event(self, st: TrainKinematics, accel_m_s2: float) -> None:
        if self.fidelity != "surrogate" or self._event_done:
            return
        self._event_done = True
        p, yq, dq = self.exceedance_probability(st.V, st.head_x_m, accel_m_s2, self.event)
        self._event_outcome = {"p": p, "y_q": yq, "dq": dq,
                               "exceeded": bool(self.np_random.random() < p)}

    def _fast_forward_cost(self, t0: float, st: TrainKinematics) -> dict:
        out = {}
        if self.fidelity != "surrogate":
            return out
        if st.head_x_m - self.train_length_m >= self.bridge_length_m + self.clear_margin_m:
            out["cleared"] = True
        ev = getattr(self, "_event_outcome", None)
        if ev is not None and t0 < self.event["impact_time_s"] <= st.t:
            out["cost"] = ev["p"]
            out["exceedance_probability"] = ev["p"]
            self._exceeded["surrogate"] = ev["exceeded"]
        if ev is not None:
            out.update(y_q_max=ev["y_q"], dq_q0_max=ev["dq"],
                       exceeded=bool(any(self._exceeded.values())))
        return out

    # ------------------------------------------------------------------ observation
    def _n_event_obs(self) -> int:
        return N_ALERT_OBS

    def _warning_time_s(self) -> float:
        return self.event["impact_time_s"] + self.event["warning_latency_s"]

    def _warned(self) -> bool:
        return bool(self.event["impact"]) and self._state.t >= self._warning_time_s()

    def alert(self) -> dict:
        """What the monitoring tells the train now: ``active``, ``time_to_impact_s``,
        ``sigma_s``, ``type``, ``force_MN``, ``pier_x_m`` (from the head), ``all_clear``."""
        ev, t = self.event, self._state.t
        active = bool(ev["detected"]) and t >= ev["alert_time_s"] and not self._warned()
        clear = bool(ev["detected"]) and not ev["impact"] and t >= ev["clear_time_s"]
        active = active and not clear
        if not active:
            return {"active": False, "time_to_impact_s": 0.0, "sigma_s": 0.0, "type": None,
                    "force_MN": 0.0, "pier_x_m": 0.0, "all_clear": clear}
        tau = max(ev["impact_time_s"] - t, 0.0)
        sigma = self.time_sigma_frac * tau + self.time_sigma_min_s
        pier_x = float(self.scenario.bridge.pier_x_m[int(ev["pier"]) - 1])
        return {"active": True, "time_to_impact_s": max(0.0, tau + ev["time_error_z"] * sigma),
                "sigma_s": sigma, "type": ev["type_reported"],
                "force_MN": float(ev["force_reported_MN"]),
                "pier_x_m": pier_x - self._state.head_x_m, "all_clear": False}

    def _event_obs(self) -> list[float]:
        a = self.alert()
        st = self._state
        v = max(st.V, 1e-3)                       # standing: the clip at +-10 takes it
        timing = [max(-st.head_x_m, 0.0) / v / ALERT_TIME_SCALE_S,
                  max(self.bridge_length_m + self.train_length_m - st.head_x_m, 0.0) / v
                  / ALERT_TIME_SCALE_S]
        if not a["active"]:
            return [0.0] * 6 + [float(a["all_clear"])] + timing
        return [1.0, a["time_to_impact_s"] / ALERT_TIME_SCALE_S, a["sigma_s"] / ALERT_TIME_SCALE_S,
                1.0 if a["type"] == "bulb" else -1.0, a["force_MN"] / FORCE_SCALE_MN,
                a["pier_x_m"] / self.bridge_length_m, 0.0] + timing

    def _observation(self) -> np.ndarray:
        obs = super()._observation()
        if not self.observe_monitoring:
            obs[7: 8 + 2 * len(self._deck_sensors)] = 0.0
        return obs

    def _info(self, cost: float, extra: dict) -> dict:
        info = super()._info(cost, extra)
        info["fidelity"] = self.fidelity
        info["coupled"] = self.coupled
        return info


#: the surrogate fidelity's inputs (``ttb.episodes`` campaign keys)
SURROGATE_INPUTS = ("episode.speed_kmh", "episode.head_x_m", "episode.accel_m_s2", "event.type",
                    "event.peak_force_MN", "event.pier", "contact.profile")


def _num(v, lo: float, hi: float) -> bool:
    return (isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
            and math.isfinite(float(v)) and lo <= float(v) <= hi)
