"""From a validated :class:`~ttb_env.scenario.Scenario` to a compiled bridge model and a
bridge-only run. A run is a pure function of the scenario (overrides and seed included).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from rom import ModalReductor

from .bridge.builders import DECK, build_bridge, pier_line
from .bridge.model import FrameModel
from .events.impact import ImpactForce, default_impact, impact_pattern, read_impact_csv
from .events.thermal import member_strains, rail_profiles, static_solution, thermal_load_vector
from .scenario import Scenario, ScenarioError
from .solver.bridge_only import BridgeLoads, BridgeResult, SensorSet, simulate_bridge
from .solver.structure import FullOrderStructure, StructureOperator


@dataclass(frozen=True)
class CompiledBridge:
    """What a scenario compiles into for bridge-only work (read-only)."""

    scenario: Scenario
    fe: FrameModel
    structure: StructureOperator
    sensors: SensorSet
    loads: BridgeLoads
    impact: ImpactForce | None
    build_time_s: float


def _pier_points(s: Scenario) -> dict[int, list[float]]:
    pts: dict[int, list[float]] = {}
    if s.event.type in ("barge", "bulb", "csv"):
        pts.setdefault(s.event.pier, []).append(s.event.height_m)
    for sn in s.sensors:
        if sn.kind == "pier":
            pts.setdefault(sn.pier, []).append(sn.z_m)
    return pts


def sensor_set(fe: FrameModel, s: Scenario) -> SensorSet:
    rows = []
    for sn in s.sensors:
        line, pos = (DECK, sn.x_m) if sn.kind == "deck" else (pier_line(sn.pier), sn.z_m)
        rows.append(fe.point_matrix(line, pos)[:3])
    S = sp.vstack(rows).tocsr() if rows else sp.csr_matrix((0, fe.n_dof))
    return SensorSet(tuple(sn.name for sn in s.sensors), S)


def impact_force(s: Scenario) -> ImpactForce | None:
    e = s.event
    if e.type in ("barge", "bulb"):
        return default_impact(e.type, e.peak_force_N, e.start_time_s, e.sample_rate_hz)
    if e.type == "csv":
        try:
            return read_impact_csv(e.csv, e.peak_force_N, e.start_time_s)
        except ValueError as exc:
            raise ScenarioError(str(exc)) from None
    return None


def _loads(fe: FrameModel, s: Scenario, impact: ImpactForce | None) -> BridgeLoads:
    e = s.event
    if impact is not None:
        P = impact_pattern(fe, e.pier, e.height_m, e.direction)[:, None]
        return BridgeLoads(P, lambda t: np.array([impact(t)]))
    if e.type == "moving_force":
        v, F, L = e.speed_kmh / 3.6, e.force_kN * 1e3, s.bridge.length_m
        off = (0.0, s.track.lateral_offset_m, s.track.rail_height_m)
        f6 = np.array([0.0, 0.0, -F, 0.0, 0.0, 0.0])

        def moving(t: float) -> np.ndarray:
            x = v * t
            if not 0.0 <= x <= L:
                return np.zeros(fe.n_dof)
            return np.asarray(fe.point_matrix(DECK, x, off).T @ f6).ravel()

        return BridgeLoads(np.zeros((fe.n_dof, 0)), lambda t: np.zeros(0), moving)
    return BridgeLoads.none(fe.n_dof)


def compile_bridge(s: Scenario, solver: str | None = None) -> CompiledBridge:
    """Build the FE bridge, its structure operator (full or reduced), sensors and loads."""
    t0 = time.perf_counter()
    kind = solver or s.solver.kind
    if kind not in ("full", "reduced"):
        raise ScenarioError(f"solver.kind = {kind!r}: must be one of 'reduced', 'full'")
    impact = impact_force(s)
    fe = build_bridge(s.bridge, _pier_points(s))
    full = FullOrderStructure(fe)
    op: StructureOperator = full
    if kind == "reduced":
        op = ModalReductor(cutoff_hz=s.solver.cutoff_hz or None, n_modes=s.solver.n_modes or None,
                           static_correction=s.solver.static_correction).reduce(full)
    return CompiledBridge(s, fe, op, sensor_set(fe, s), _loads(fe, s, impact), impact,
                          time.perf_counter() - t0)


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
        raise ScenarioError("train.enabled = true: the coupled train-bridge solver is not "
                            "available in this version; set train.enabled=false to run the "
                            "bridge under the event alone")
    t0 = time.perf_counter()
    cb = compile_bridge(s, solver)
    summary = {"scenario": s.name, "solver": cb.structure.kind,
               "structure": cb.structure.describe(), "event": _event_info(s, cb.impact),
               "build_time_s": cb.build_time_s}
    if s.event.type == "thermal":
        th = thermal_state(cb)
        peaks = {name: {"peak_disp_m": dict(zip("xyz", map(float, np.abs(d)))),
                        "peak_acc_m_s2": {"x": 0.0, "y": 0.0, "z": 0.0}}
                 for name, d in th["sensor_disp_m"].items()}
        summary.update(simulated_time_s=0.0, wall_time_s=time.perf_counter() - t0,
                       bridge={"sensors": peaks, "static": True})
        return BridgeRun(None, summary, th)
    res = simulate_bridge(cb.structure, cb.loads, cb.sensors, s.solver.dt_s, s.solver.duration_s,
                          progress=progress)
    summary.update(simulated_time_s=float(res.time_s[-1]), wall_time_s=time.perf_counter() - t0,
                   bridge={"sensors": res.peaks()})
    return BridgeRun(res, summary)


def thermal_state(cb: CompiledBridge, n_points: int = 0) -> dict:
    """Static thermal deformation: sensor displacements and rail profiles along the deck.

    The static solution uses the full FE stiffness (a static load case needs no
    reduction), for both solver kinds.
    """
    s = cb.scenario
    f = thermal_load_vector(cb.fe, member_strains(s.bridge, s.event))
    u = static_solution(cb.fe, f)
    d = np.asarray(cb.sensors.S @ u).reshape(-1, 3)
    n = n_points or int(np.ceil(s.bridge.length_m)) + 1
    prof = rail_profiles(cb.fe, u, s.track, np.linspace(0.0, s.bridge.length_m, n))
    return {"u": u, "sensor_disp_m": dict(zip(cb.sensors.names, d)), "rail_profiles": prof}


def _event_info(s: Scenario, impact: ImpactForce | None) -> dict:
    e = s.event
    info: dict = {"type": e.type}
    if impact is not None:
        info.update(peak_force_MN=impact.peak_N / 1e6, pier=e.pier, height_m=e.height_m,
                    direction=e.direction, start_time_s=e.start_time_s,
                    duration_s=impact.duration_s, impulse_MNs=impact.impulse_Ns() / 1e6)
    elif e.type == "thermal":
        info.update(delta_T_degC=e.delta_T_degC, members=e.members, gradient=e.gradient)
    elif e.type == "moving_force":
        info.update(force_kN=e.force_kN, speed_kmh=e.speed_kmh)
    return info
