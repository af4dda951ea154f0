"""Building a run: from a validated :class:`~ttb_env.scenario.Scenario` to the compiled
bridge (FE model, structure operator, sensors, loads), the coupled :class:`Model`, its
:class:`Excitation` and the initial :class:`State` (the data flow's first half;
:mod:`ttb_env.running` steps them). Every event-specific part comes from the event's
kind (:mod:`ttb_env.events.kinds`).
"""
from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from rom import ModalReductor

from .bridge.builders import DECK, build_bridge, pier_line
from .bridge.model import FrameModel
from .events.impact import ImpactForce
from .events.kinds import excitation_event_fields
from .progress import stage
from .registry import EVENT_KINDS
from .scenario import Scenario, ScenarioError
from .solver.bridge_only import BridgeLoads, SensorSet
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

def event_kind(s: Scenario):
    """The scenario's :class:`~ttb_env.events.kinds.EventKind` (its ``event.type``)."""
    return EVENT_KINDS.get_entry(s.event.type)

def _pier_points(s: Scenario) -> dict[int, list[float]]:
    pts: dict[int, list[float]] = {}
    for k, zs in event_kind(s).pier_points(s).items():
        pts.setdefault(k, []).extend(zs)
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
    """The event's force history, or None (its kind: :mod:`ttb_env.events.kinds`)."""
    return event_kind(s).force(s)

def _loads(fe: FrameModel, s: Scenario, impact: ImpactForce | None) -> BridgeLoads:
    return event_kind(s).bridge_loads(fe, s, impact) or BridgeLoads.none(fe.n_dof)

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

# ---------------------------------------------------------------------- trains
def irregularity_for(s: Scenario, x_start: float, length: float, components=None):
    """The scenario's random irregularity (seeded by ``s.seed``), scaled to the target
    standard deviations, faded in over ``track.taper_m`` from ``x_start``, or None."""
    from .track import by_name, generate

    tr = s.track
    if tr.irregularity == "none":
        return None
    spec = by_name(tr.irregularity)
    band = spec.wavelength_range_m
    lam = (tr.wavelength_min_m or band[0], tr.wavelength_max_m or band[1])
    target = {k: v for k, v in (("vertical", tr.vertical_std_mm * 1e-3),
                                ("alignment", tr.alignment_std_mm * 1e-3),
                                ("cross_level", tr.cross_level_std_mrad * 1e-3 * 2 * 0.75),
                                ("gauge", tr.gauge_std_mm * 1e-3)) if v > 0}
    try:
        irr = generate(spec, x_start, length, seed=s.seed, wavelength_range_m=lam,
                       dx_m=min(0.05, lam[0] / 4), target_std=target or None,
                       method=tr.synthesis,
                       **({"components": components} if components else {}))
    except ValueError as exc:
        raise ScenarioError(f"track: {exc}") from None
    return fade_in(irr, x_start, tr.taper_m)

def fade_in(irr, x_start: float, taper_m: float):
    """``irr`` (a TrackIrregularity) faded in over ``taper_m`` from ``x_start`` (a
    half-cosine from zero; before ``x_start`` zero), so a train that starts there in
    equilibrium on level track meets the irregularity gradually."""
    if taper_m <= 0:
        return irr
    xi = irr.x_m - x_start
    inside = xi < taper_m
    arg = np.pi * np.clip(xi, 0, None) / taper_m
    w = np.where(inside, 0.5 * (1 - np.cos(arg)), 1.0)
    dw = np.where(inside & (xi > 0), 0.5 * np.pi / taper_m * np.sin(arg), 0.0)
    vals = {c: v * w for c, v in irr.values.items()}
    slopes = {c: irr.slopes[c] * w + irr.values[c] * dw for c in irr.values}
    return type(irr)(irr.x_m, vals, slopes)

def impact_loads(cb: CompiledBridge):
    """Unit loads the coupled model holds for the scenario's event (a vessel impact: one
    pattern per pier at its height and direction, :class:`~ttb_env.solver.model.
    ImpactLoads`), or None."""
    return event_kind(cb.scenario).unit_loads(cb)

def run_length_s(s: Scenario, train_length_m: float) -> float:
    """Simulated time of a train run: the scenario's duration, or until the tail has
    left the bridge (plus 10 m)."""
    x0, V = s.train.start_x_m, s.train.speed_m_s
    if s.train.until == "duration":
        return s.solver.duration_s
    return ((s.bridge.length_m + 10.0) - (x0 - train_length_m)) / V

def rail_offsets(s: Scenario) -> np.ndarray:
    """(2, 3) offsets of the left and right rail heads from the deck line (m): the
    track's lateral offset plus and minus half the gauge, at the rail height."""
    tr = s.track
    return np.array([[0.0, tr.lateral_offset_m + tr.gauge_m / 2, tr.rail_height_m],
                     [0.0, tr.lateral_offset_m - tr.gauge_m / 2, tr.rail_height_m]])

def build_train_model(s: Scenario, solver: str | None = None, progress: bool = False):
    """The coupled model of a train scenario (bridge, train, contact table, unit loads):
    ``(CompiledBridge, Model)``; everything per run is in :func:`excitation_for`."""
    from .contact.pairs import named_table, pair_for, pair_table
    from .solver.model import build_model
    from .vehicle import build_train

    with stage(f"bridge model ({solver or s.solver.kind} order)", progress):
        cb = compile_bridge(s, solver)
    from .registry import PROFILE_PAIRS, TRAINS

    n_max = len(TRAINS[s.train.consist].coaches)
    if s.train.n_coaches > n_max:
        raise ScenarioError(f"train.n_coaches = {s.train.n_coaches}: the '{s.train.consist}' "
                            f"train has {n_max} coaches (0 = all)")
    train = build_train(s.train.consist, s.train.n_coaches or None)
    radii = {c.params.wheel_radius for c in train.coaches}
    if len(radii) != 1:
        raise ScenarioError(f"train.consist = {s.train.consist!r}: coaches with different wheel "
                            "radii need one contact table each (not supported)")
    name, pair = pair_for(s.contact, s.train.consist)
    with stage(f"contact table '{name}'", progress):
        r0 = radii.pop()
        table = (named_table(name, r0=r0) if name in PROFILE_PAIRS
                 else pair_table(name, pair, r0=r0))
    with stage(f"coupled model, {train.n_coaches} coaches", progress):
        model = build_model(train, table, cb.structure, cb.sensors, s.solver.dt_s,
                            rail_offsets=rail_offsets(s), impact=impact_loads(cb),
                            mu=s.contact.friction, fastsim=s.contact.creep == "fastsim",
                            tol=s.solver.coupling_tol,
                            contact_damping=s.contact.normal_damping_Ns_m,
                            rail_support=s.track.support.build(), bridge_length_m=s.bridge.length_m,
                            deck_longitudinal_loads=s.solver.deck_longitudinal_loads)
    return cb, model

def excitation_for(s: Scenario, model, progress: bool = False, start_x_m: float | None = None,
                   bridge: CompiledBridge | None = None):
    """The scenario's excitation on ``model``: its irregularity sample (seeded by
    ``s.seed``, faded in from the train's start: ``start_x_m``, default
    ``train.start_x_m``), its impact, for a thermal event the rail deformation of its
    thermal state on ``bridge`` (the :class:`CompiledBridge` the model was built from;
    one static solve), and the support of the beam-end zones' expansion devices at that
    state's joint openings (at mid-travel without one)."""
    from .solver.excitation import Excitation, SupportTerm
    from .track import TrackIrregularity
    from .track.expansion_device import zone_support_terms

    x0 = s.train.start_x_m if start_x_m is None else float(start_x_m)
    V = s.train.speed_m_s
    t_run = run_length_s(s, model.train.length) + max(s.train.start_x_m - x0, 0.0) / V
    with stage("track irregularity sample", progress):
        # the sample starts at the head's start position (so every wheel starts on level
        # track, in static equilibrium) and covers every position the head reaches
        irr = irregularity_for(s, x0, V * t_run + 50.0, components=tuple(s.track.components))
    impact, terms, needs_track = event_kind(s).excitation(s, bridge, progress)
    if needs_track and irr is None:        # level track for the event's rail terms
        x = np.arange(x0, x0 + V * t_run + 50.0, 0.05)
        z = {c: np.zeros_like(x) for c in ("vertical", "alignment", "cross_level", "gauge")}
        irr = TrackIrregularity(x, z, {c: np.zeros_like(x) for c in z})
    supports = tuple(t for t in terms if isinstance(t, SupportTerm))
    if not supports:                       # the devices at mid-travel without a thermal state
        supports = zone_support_terms(s)
    return Excitation(irr, impact, tuple(t for t in terms if not isinstance(t, SupportTerm)),
                      supports)

class TrainSetup(NamedTuple):
    """Everything a train run of a scenario starts from (see :func:`compile_train`)."""

    bridge: CompiledBridge
    model: object             # ttb_env.solver.Model
    excitation: object        # ttb_env.solver.Excitation
    state: object             # ttb_env.solver.State, at the scenario's start
    n_steps: int              # steps of the scenario's run length

# scenario fields that build_train_model does not read: they reach a run through
# excitation_for, the initial state or the post-processing only, so runs differing in
# them alone can share one Model (campaigns, Gymnasium resets)
EXCITATION_FIELDS = {
    "": ("name", "description", "seed", "safety", "rail_check"),
    "train": ("enabled", "speed_kmh", "start_x_m", "until"),
    "track": ("irregularity", "vertical_std_mm", "alignment_std_mm", "cross_level_std_mrad",
              "gauge_std_mm", "wavelength_min_m", "wavelength_max_m", "taper_m", "synthesis",
              "components"),
    "event": excitation_event_fields(),       # each kind's (ttb_env.events.kinds)
    "solver": ("duration_s",),
}

def model_key(s: Scenario, solver: str | None = None) -> str:
    """A SHA-256 of every scenario value the coupled :class:`Model` depends on (all but
    :data:`EXCITATION_FIELDS`; a vessel impact counts by its pier, height and direction,
    not by its shape; a thermal event not at all): two scenarios with the same key build
    identical models."""
    import hashlib
    import json

    d = dataclasses.asdict(s)
    for block, names in EXCITATION_FIELDS.items():
        if block == "event":
            names = excitation_event_fields()   # kinds registered since the import too
        node = d[block] if block else d
        for n in names:
            node.pop(n, None)
    # the kind counts as its model type: the impact shapes share one model, a thermal
    # event's rail deformation is an excitation term on the model of no event
    d["event"]["type"] = event_kind(s).model_type or s.event.type
    d["solver"]["kind"] = solver or s.solver.kind
    text = json.dumps(d, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()

def compile_train(s: Scenario, solver: str | None = None, progress: bool = False,
                  built: tuple | None = None) -> TrainSetup:
    """Model, excitation, initial state and run length (steps) of a train scenario
    (``progress``: report each build stage on stderr; ``built``: a ``(CompiledBridge,
    Model)`` of :func:`build_train_model` for a scenario with the same
    :func:`model_key`, reused instead of building)."""
    from .solver.state import initial_state

    cb, model = built if built is not None else build_train_model(s, solver, progress)
    ex = excitation_for(s, model, progress, bridge=cb)
    n_steps = int(math.ceil(run_length_s(s, model.train.length) / s.solver.dt_s - 1e-9))
    return TrainSetup(cb, model, ex, initial_state(model, s.train.speed_m_s, s.train.start_x_m),
                      n_steps)
