"""Nonlinear critical speed of one coach on tangent track, with the full coupled model.

The coach runs alone on perfect, level, rigid, tangent track (no irregularity, no
event): the approach track ahead of the simply supported beam scenario's bridge, which
it never reaches. At the start every wheelset is displaced laterally by ``y0`` (3 mm by
default); then the full nonlinear model (contact table with flange patches, Kalker +
Shen-Hedrick-Elkins creep, bumpstops) runs for ``duration`` seconds. A run is

- **stable** when the front wheelset's lateral amplitude (its peak ``|y|``) in the last
  2 s is below 99 % of that in the 2 s before (a converged limit cycle keeps it to
  1e-3; a slow decay at 0.2 Hz on a very low conicity loses 4 % in 2 s), or below
  ``floor`` (0.05 mm);
- **unstable** otherwise: the motion grows, or it has settled on a limit cycle (its
  amplitude, the last window's, is reported), or a wheelset left its table.

:func:`nonlinear_critical_speed` scans a speed grid upwards to the first unstable speed
(stability need not be monotonic in speed: a car-body mode may go unstable and stable
again below a bogie mode), then bisects between it and the stable speed below. What it finds depends on the perturbation, as the theory of a subcritical Hopf
bifurcation says (True 1999, VSD Suppl. 33, and the references there): the centred
running loses stability at the linear critical speed ``V_lin``; below it a large enough
perturbation already reaches the limit cycle, down to the speed at which the cycle
exists at all (the saddle-node, the nonlinear critical speed ``V_nl``), so
``V_nl <= V(y0) <= V_lin``. :func:`ramp_down` finds ``V_nl`` itself: it starts on the
limit cycle of an unstable speed and lowers the speed in steps, each continuing from the
state of the step before, until the cycle dies.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .solver import Excitation, WheelsetOffTable, build_model, initial_state, simulate
from .vehicle import COACHES, build_coach, train_of

Y0_M = 3e-3
DURATION_S = 12.0
_WINDOW_S = 2.0
_FLOOR_M = 5e-5
_KEPT = 0.99


def _model(coach: str, profile: str, dt: float, mu: float):
    from .contact import named_table
    from .scenario import load
    from .simulation import compile_bridge, rail_offsets

    if coach not in COACHES:
        raise ValueError(f"coach {coach!r}: must be one of {', '.join(COACHES)}")
    p = COACHES[coach]
    s = load("simply-supported-beam", ["event.type='none'"])
    cb = compile_bridge(s)
    return build_model(train_of([build_coach(p)]), named_table(profile, r0=p.wheel_radius),
                       cb.structure, cb.sensors, dt, rail_offsets=rail_offsets(s), mu=mu)


@dataclass(frozen=True)
class PerturbedRun:
    """One run from a lateral perturbation.

    Attributes
    ----------
    speed_m_s : float
    unstable : bool
    amplitude_m : float
        Peak ``|y|`` of the front wheelset over the last window (the limit-cycle
        amplitude when unstable).
    previous_amplitude_m : float
        The same over the window before.
    frequency_hz : float
        Zero crossings of the front wheelset over the last half of the run.
    derailed : bool
        A wheelset left its contact table.
    """

    speed_m_s: float
    unstable: bool
    amplitude_m: float
    previous_amplitude_m: float
    frequency_hz: float
    derailed: bool = False

    def as_dict(self) -> dict:
        return {"speed_kmh": self.speed_m_s * 3.6, "unstable": self.unstable,
                "amplitude_mm": self.amplitude_m * 1e3,
                "previous_amplitude_mm": self.previous_amplitude_m * 1e3,
                "frequency_hz": self.frequency_hz, "derailed": self.derailed}


def _classify(t, y, V, derailed) -> PerturbedRun:
    end = t[-1]
    if derailed:
        return PerturbedRun(float(V), True, float(np.abs(y).max()), float(np.abs(y).max()),
                            0.0, True)
    last = np.abs(y[t > end - _WINDOW_S]).max()
    prev = np.abs(y[(t > end - 2 * _WINDOW_S) & (t <= end - _WINDOW_S)]).max()
    half = t > end / 2
    yh = y[half] - y[half].mean()
    crossings = np.count_nonzero(np.diff(np.sign(yh)) != 0)
    freq = crossings / 2 / (t[half][-1] - t[half][0]) if half.sum() > 1 else 0.0
    unstable = derailed or (last >= _FLOOR_M and last >= _KEPT * prev)
    return PerturbedRun(float(V), bool(unstable), float(last), float(prev), float(freq),
                        bool(derailed))


def _run(model, V: float, y0: float, duration: float, state=None):
    st = state if state is not None else initial_state(model, V, -(V * duration + 200.0))
    if state is None:
        v = model.veh
        st.q[v.ws_coach, v.ws_dofs[:, 0]] = y0
    else:
        st.arrays.scal[2] = V
    n = int(round(duration / model.dt))
    try:
        res = simulate(model, Excitation(), st, n, record_every=5)
    except WheelsetOffTable:
        # a wheelset left its table before the first recorded row of this hold (a
        # ramp-down's continued state): a derailment, unstable; a numerical divergence
        # is not caught
        return PerturbedRun(float(V), True, np.nan, np.nan, 0.0, True), st
    return _classify(res.time_s - res.time_s[0], res.wheelset_lateral[:, 0], V,
                     res.derailment is not None), st


def perturbed_run(coach: str, profile: str, speed_m_s: float, *, y0_m: float = Y0_M,
                  duration_s: float = DURATION_S, dt: float = 1e-3, mu: float = 0.3,
                  model=None) -> PerturbedRun:
    """One coach from a lateral perturbation ``y0_m`` of every wheelset (module doc)."""
    _check(speed_m_s, y0_m, duration_s)
    model = model or _model(coach, profile, dt, mu)
    return _run(model, speed_m_s, y0_m, duration_s)[0]


def _check(V, y0, duration):
    if not V > 0:
        raise ValueError(f"speed = {V} m/s: must be > 0")
    if not 0 < y0 <= 0.012:
        raise ValueError(f"y0 = {y0 * 1e3:g} mm: must be in (0, 12] mm")
    if not duration >= 3 * _WINDOW_S:
        raise ValueError(f"duration = {duration} s: must be >= {3 * _WINDOW_S:g} s")


def nonlinear_critical_speed(coach: str, profile: str, lo_m_s: float, hi_m_s: float, *,
                             y0_m: float = Y0_M, duration_s: float = DURATION_S,
                             tol_m_s: float = 0.5, n_grid: int = 13, dt: float = 1e-3,
                             mu: float = 0.3, progress=None) -> dict:
    """The lowest speed in ``[lo_m_s, hi_m_s]`` at which a perturbation of ``y0_m`` no
    longer decays: a scan of ``n_grid`` speeds upwards to the first unstable one, then
    bisection to ``tol_m_s`` between it and the grid speed below (module docstring).

    Returns
    -------
    dict
        ``critical_speed_m_s`` (the midpoint of the final bracket; ``None`` when stable
        over the grid, ``lo_m_s`` when already unstable there), ``bracket_m_s``, and
        ``runs`` (every :class:`PerturbedRun`, by speed).
    """
    if not 0 < lo_m_s < hi_m_s:
        raise ValueError(f"speeds: need 0 < lo ({lo_m_s}) < hi ({hi_m_s}) m/s")
    if n_grid < 2:
        raise ValueError(f"n_grid = {n_grid}: must be >= 2")
    _check(lo_m_s, y0_m, duration_s)
    model = _model(coach, profile, dt, mu)
    runs = {}

    def run(V):
        r = _run(model, V, y0_m, duration_s)[0]
        runs[V] = r
        if progress:
            progress(r)
        return r.unstable

    out = {"coach": coach, "profile": profile, "y0_m": y0_m, "critical_speed_m_s": None,
           "bracket_m_s": None}
    grid = np.linspace(lo_m_s, hi_m_s, n_grid)
    prev = None
    for V in grid:
        if run(float(V)):
            if prev is None:
                out.update(critical_speed_m_s=float(V), bracket_m_s=[0.0, float(V)])
            else:
                a, b = prev, float(V)
                while b - a > tol_m_s:
                    m = 0.5 * (a + b)
                    a, b = (a, m) if run(m) else (m, b)
                out.update(critical_speed_m_s=0.5 * (a + b), bracket_m_s=[a, b])
            break
        prev = float(V)
    out["runs"] = [runs[V] for V in sorted(runs)]
    return out


def ramp_down(coach: str, profile: str, start_m_s: float, step_m_s: float, *,
              y0_m: float = Y0_M, hold_s: float = DURATION_S, dt: float = 1e-3,
              mu: float = 0.3, min_m_s: float = 1.0, progress=None) -> dict:
    """The nonlinear critical speed ``V_nl`` by continuation: from the perturbed run at
    ``start_m_s`` (which must reach a limit cycle) the speed is lowered by ``step_m_s``
    every ``hold_s`` seconds, each hold continuing from the state the last one left,
    until the cycle decays. ``V_nl`` lies between the last speed that kept it and the
    first that lost it (``bracket_m_s``)."""
    _check(start_m_s, y0_m, hold_s)
    if not step_m_s > 0:
        raise ValueError(f"step = {step_m_s} m/s: must be > 0")
    model = _model(coach, profile, dt, mu)
    r, st = _run(model, start_m_s, y0_m, hold_s)
    runs = [r]
    if progress:
        progress(r)
    out = {"coach": coach, "profile": profile, "critical_speed_m_s": None,
           "bracket_m_s": None}
    if not r.unstable or r.derailed:
        out["runs"] = runs
        out["message"] = (f"the run at {start_m_s * 3.6:.1f} km/h derails: no limit cycle to "
                          "start from" if r.derailed else
                          f"no limit cycle at {start_m_s * 3.6:.1f} km/h to start from")
        return out
    V = start_m_s
    while V - step_m_s >= min_m_s:
        V -= step_m_s
        r, st = _run(model, V, y0_m, hold_s, state=st)
        runs.append(r)
        if progress:
            progress(r)
        if r.derailed:            # the cycle grew into flange climbing: nothing to continue
            out["message"] = f"derailed at {V * 3.6:.1f} km/h during the ramp"
            break
        if not r.unstable:
            out.update(critical_speed_m_s=V + 0.5 * step_m_s, bracket_m_s=[V, V + step_m_s])
            break
    out["runs"] = runs
    return out
