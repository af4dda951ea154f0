"""Running: the bridge-only or coupled run of a built scenario, from the step loop to
its result and JSON summary (the data flow's second half; :mod:`ttb_env.building`
builds what it steps). A run is a pure function of the scenario (overrides and seed
included).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from .building import compile_bridge, compile_train, event_kind, impact_force
from .events.impact import ImpactForce
from .events.thermal_state import thermal_state, thermal_summary
from .progress import stage
from .scenario import Scenario, ScenarioError
from .solver.bridge_only import BridgeResult, sensor_peaks, simulate_bridge
from .track.beam_end import beam_end_joints, beam_end_zones


@dataclass
class BridgeRun:
    """A finished bridge-only run: histories (dynamic events) or the static thermal
    state, and the JSON summary."""

    result: BridgeResult | None
    summary: dict
    thermal: dict | None = None

def run_bridge(s: Scenario, solver: str | None = None, progress: bool = False) -> BridgeRun:
    """Run the bridge under the scenario's event with ``train.enabled = false``."""
    if s.train.enabled:
        raise ScenarioError("train.enabled = true: use run_train (or 'ttb run') for a train run")
    t0 = time.perf_counter()
    static = event_kind(s).static
    if static:
        solver = "full"        # a static load case: no modal basis to build
    with stage(f"bridge model ({solver or s.solver.kind} order)", progress):
        cb = compile_bridge(s, solver)
    summary = {"scenario": s.name, "solver": cb.structure.kind,
               "structure": cb.structure.describe(), "event": _event_info(s, cb.impact),
               "build_time_s": cb.build_time_s}
    if static:
        th = thermal_state(cb)
        peaks = {name: {"peak_disp_m": dict(zip("xyz", map(float, np.abs(d)))),
                        "peak_acc_m_s2": {"x": 0.0, "y": 0.0, "z": 0.0}}
                 for name, d in th["sensor_disp_m"].items()}
        summary.update(simulated_time_s=0.0, wall_time_s=time.perf_counter() - t0,
                       bridge={"sensors": peaks, "static": True}, thermal=thermal_summary(th))
        return BridgeRun(None, summary, th)
    res = simulate_bridge(cb.structure, cb.loads, cb.sensors, s.solver.dt_s, s.solver.duration_s,
                          progress=progress)
    summary.update(simulated_time_s=float(res.time_s[-1]), wall_time_s=time.perf_counter() - t0,
                   bridge={"sensors": res.peaks()})
    return BridgeRun(res, summary)

def _event_info(s: Scenario, impact: ImpactForce | None) -> dict:
    return {"type": s.event.type, **event_kind(s).info(s, impact)}

@dataclass
class TrainRun:
    result: object
    summary: dict

def _support_info(sup) -> dict:
    """The rail support of a run, with its equivalent parameters per wheel."""
    if sup is None:
        return {"model": "rigid"}
    return {"model": "elastic",
            **{f"{k}_{d}": float(v[i]) for k, v in (("mass_kg", sup.mass_kg),
                                                      ("stiffness_N_m", sup.stiffness_N_m),
                                                      ("damping_Ns_m", sup.damping_Ns_m),
                                                      ("frequency_hz", sup.frequencies_hz()))
               for i, d in enumerate(("lateral", "vertical"))}}

def run_train(s: Scenario, solver: str | None = None, progress: bool = False,
              built: tuple | None = None) -> TrainRun:
    """Run a train over the bridge (``train.enabled = true``); ``built`` as in
    :func:`compile_train` (a model shared by runs of the same :func:`model_key`).
    Ctrl-C raises :class:`~ttb_env.solver.newmark.Interrupted` whose ``run`` holds the
    partial run (its summary marked ``"partial": true``)."""
    from .solver.engine import simulate
    from .solver.newmark import Interrupted

    if not s.train.enabled:
        raise ScenarioError("train.enabled = false: use run_bridge for a bridge-only run")

    t0 = time.perf_counter()
    cb, model, ex, state, n_steps = compile_train(s, solver, progress, built)
    t_build = time.perf_counter() - t0
    # numba compiles the engine on the first run on a machine (about a minute) and reads
    # it from its cache afterwards (about a second): one step on a copy of the state,
    # so neither counts in the stepping's time or its estimate of the time left
    from .solver import step
    with stage("engine (numba: compiled on the first run, then read from its cache)", progress):
        step(model, ex, state.copy())
    t_engine = time.perf_counter() - t0 - t_build
    try:
        res = simulate(model, ex, state, n_steps, progress=progress)
    except Interrupted as exc:
        if exc.result is not None:
            # what was computed up to Ctrl-C, summarised and marked partial
            exc.run = _train_run(s, cb, model, state, exc.result, t_build, progress,
                                 rail_check=False, t_engine=t_engine)
            exc.run.summary["partial"] = True
        raise
    run = _train_run(s, cb, model, state, res, t_build, progress, t_engine=t_engine)
    if ex.support_terms:
        run.summary["train"]["expansion_devices"] = _device_info(s, ex.support_terms)
    return run

def _device_info(s: Scenario, terms) -> dict:
    """Each expansion device of a run: its joint opening, movable bay and the range of its
    support factor (the rail's point stiffness over the slab track's)."""
    device = s.track.beam_end.device()
    joints = beam_end_joints(s)
    out = {}
    for t in terms:
        on = np.abs(t.x_m - joints[t.name]) <= 0.5 * device.length_m
        out[t.name] = {"joint_opening_mm": 1e3 * t.opening_m, "bay_m": device.bay_m(t.opening_m),
                       "support_factor_min": float(t.factor[on].min()),
                       "support_factor_max": float(t.factor[on].max())}
    return out

def _train_run(s: Scenario, cb, model, state, res, t_build: float, progress: bool,
               rail_check: bool = True, t_engine: float = 0.0) -> "TrainRun":
    """The :class:`TrainRun` of a simulated result: its summary (indices against the
    scenario's limits, coupling diagnostics, bridge peaks, the rail check)."""
    from .safety import Limits, train_summary

    sf = s.safety
    limits = Limits(sf.derailment_limit, sf.unloading_limit, sf.axle_force_alpha,
                    sf.carbody_vertical_limit_m_s2, sf.carbody_lateral_limit_m_s2, sf.sperling_limit,
                    sf.wheel_load_limit_kN * 1e3)
    zones = {**beam_end_zones(s), **{z.name: (z.x_start_m, z.x_end_m) for z in sf.zones}}
    bridge_peaks = sensor_peaks(res.sensor_names, res.sensor_disp, res.sensor_acc)
    summary = {"scenario": s.name, "solver": cb.structure.kind, "structure": cb.structure.describe(),
               "event": _event_info(s, impact_force(s)), "build_time_s": t_build,
               "startup_s": t_build, "engine_ready_s": t_engine,
               "simulated_time_s": float(res.time_s[-1]), "wall_time_s": res.wall_time_s,
               # simulated time over the stepping's wall time (> 1: faster than real time)
               "real_time_factor": float(res.time_s[-1]) / max(res.wall_time_s, 1e-12),
               "bridge": {"sensors": bridge_peaks},
               "train": {"consist": s.train.consist, "n_coaches": model.n_coaches,
                         "speed_kmh": s.train.speed_kmh, "contact_profile": model.table.name,
                         "rail_support": _support_info(model.support),
                         "coupling": {"max_iterations": res.max_iterations,
                                      "max_force_residual_N": res.max_force_residual_N,
                                      "unconverged_steps": res.unconverged_steps,
                                      "tangent_updates": res.tangent_updates,
                                      "halved_steps": res.halved_steps,
                                      "tolerance_N": model.tol_N},
                         **train_summary(res, limits, sf.filter, sf.approach_margin_m, zones)}}
    summary["train"]["derailment"] = res.derailment
    if res.derailment is not None:
        summary["train"]["exceedances"]["derailment_coefficient"]["exceeded"] = True
    if state.t_impact is not None:
        summary["event"]["impact_time_s"] = float(state.t_impact)
    if rail_check and s.rail_check.enabled:
        from .safety.rail_check import rail_check
        with stage("rail check (track-bridge interaction)", progress):
            summary["rail_check"] = rail_check(s, cb, model.train, res)
    return TrainRun(res, summary)

def run(scenario: "str | Scenario", overrides=(), solver: str | None = None) -> dict:
    """A pure run for campaigns: the JSON summary of ``scenario`` (a name, a path or a
    :class:`Scenario`) with ``overrides`` (``["train.speed_kmh=120", ...]``), with BLAS
    limited to one thread (one run per process; parallel runs go across processes).
    The same arguments give the same summary (every random draw is seeded by the
    scenario's ``seed``)."""
    from threadpoolctl import threadpool_limits

    from .scenario import load

    s = scenario if isinstance(scenario, Scenario) else load(scenario, list(overrides))
    if isinstance(scenario, Scenario) and overrides:
        raise ScenarioError("run(): give overrides with a scenario name or path, not with a "
                            "Scenario object (apply them when loading it)")
    with threadpool_limits(limits=1):
        out = run_train(s, solver) if s.train.enabled else run_bridge(s, solver)
    return out.summary
