"""The coupled model: the physical system only, immutable and picklable.

:class:`Model` holds the train, the contact table, the structure operator, the sensors,
the unit impact loads of every pier and the arrays the compiled step reads
(:class:`VehicleArrays`), with the structure's side of a
step (:class:`~ttb_env.solver.structure.BridgeStep`). What varies from run to run (the
irregularity sample, the impact, the rail deformation of a thermal state) is the
:class:`~ttb_env.solver.excitation.Excitation`; what evolves is the
:class:`~ttb_env.solver.state.State`.

Factorisations (the full-order Newmark LU per step level, in its
:class:`~ttb_env.solver.full_step.FullOrderStep`) are built lazily in each process and
never pickled, so a model can go to worker processes.

Vehicle coordinates are deviations from equilibrium on rigid level track, and the
wheel-rail forces enter as their deviation from the equilibrium ones (standing, or
rolling, which adds the speed-independent spin-creep forces), so a train on rigid
track stays exactly in equilibrium: at rest with ``Q = Q0``.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from ..bridge.sampler import DeckSampler
from ..contact.geometry import ContactTable
from ..contact.kernel import (ContactForces, ContactLaw, WheelsetMotion, contact_law,
                              static_approach, wheel_rail_forces)
from ..track.rail_support import RailSupport, augment
from ..vehicle.dampers import N_PAR
from ..vehicle.model import PITCH, Train, longitudinal_loads
from .bridge_only import SensorSet
from .newmark import effective_matrix
from .structure import BridgeStep, StructureOperator



class VehicleArrays(NamedTuple):
    M: np.ndarray              # (n_c, nd, nd) (its shape: the nonlinear step reads the
    #                            condensed matrices below)
    Ut: np.ndarray             # (n_c, m, nd) condensed coordinates z = Ut q: contact dofs
    #                            of the coach's wheelsets (and rails), then bumpstop rows,
    #                            then the hydraulic dampers' rows not already among them
    S: np.ndarray              # (n_lev, n_c, m, m) Ut K_eff^-1 Ut^T per step level dt / 2^level
    E: np.ndarray              # (n_lev, n_c, nd, m) q1 = b + E (z - a)
    KiM: np.ndarray            # (n_lev, n_c, nd, nd) K_eff^-1 M
    KiC: np.ndarray            # (n_lev, n_c, nd, nd) K_eff^-1 C
    KiL: np.ndarray            # (n_lev, n_c, nd) K_eff^-1 times the load per m/s^2 of train acceleration
    dts: np.ndarray            # (n_lev,) step of each level
    bump_par: np.ndarray       # (n_c, 3): gap, travel, k
    n_bump: int                # bumpstop rows of a coach
    damp_row: np.ndarray       # (n_c, n_d) the z coordinate of each damper group
    damp_par: np.ndarray       # (n_c, n_d, N_PAR) its packed law (vehicle.dampers)
    ws_coach: np.ndarray       # (n_ws,)
    ws_dofs: np.ndarray        # (n_ws, 5)
    contact_dofs: np.ndarray   # (n_ws, 5 or 9): the wheelset's and its rail dofs
    rail_dofs: np.ndarray      # (n_ws, 4) or (n_ws, 0)
    sup_k: np.ndarray          # (2,) rail support stiffness lateral, vertical (elastic)
    sup_c: np.ndarray          # (2,)
    bounded: np.ndarray        # (n_c, nd) bool
    ws_offsets: np.ndarray     # (n_ws,)
    head_coach_x: float        # the first car body's centre behind the head
    carbody_x: np.ndarray      # (n_c, 2)
    Q0: np.ndarray             # (n_ws,)
    a0: np.ndarray             # (n_ws,)
    gen0: np.ndarray           # (2, n_ws, 5) standing, rolling
    rl0: np.ndarray            # (2, n_ws, 2, 2)
    contact: ContactLaw        # the contact table and laws of the kernel
    gamma: float
    beta: float
    tol: float
    max_iter: int
    keep_tangents: bool        # keep re-linearised tangents from step to step
    deck_long: bool            # the deck carries the longitudinal wheel-rail forces

MAX_HALVINGS = 2
"""A step that fails is redone as two of dt/2, and those down to dt/4."""


@dataclass(frozen=True)
class ImpactLoads:
    """Unit loads of a vessel impact on each pier that can be hit (1 N at the impact
    height, in the impact direction)."""

    pier_x_m: np.ndarray          # (n_p,) pier positions along the deck
    patterns: np.ndarray          # (n_dof, n_p) physical unit load vectors
    generalised: np.ndarray       # (n, n_p) on the structure's coordinates
    residual: np.ndarray | None   # (n_dof, n_p) static residual (reduced order) or None


@dataclass(frozen=True, eq=False)
class Model:
    """Compiled, read-only coupled model (see :func:`build_model`).

    Attributes
    ----------
    train, table, structure, sensors, support
        The parts it was built from.
    dt : float, s
        The run's time step (finer steps, ``dt / 2**level``, are used where a step must
        be halved).
    veh : VehicleArrays
        Vehicle matrices (with the elastic rail dofs, if any), wheelset maps, contact
        table and equilibrium forces.
    bridge : BridgeStep
        The structure's side of a step (``structure.stepper(...)``): the modal
        bridge's compiled arrays, or the full order's point compliance by sparse solves.
    impact : ImpactLoads or None
        Unit impact loads of every pier.

    Nothing of a run lives here: the scratch arrays and the tangent cache are the
    State's, the rail deformation of a thermal state is an Excitation term. The only
    thing built lazily is the full order's factorised Newmark matrix per step level
    (in ``bridge``), a function of the model alone.
    """

    train: Train
    table: ContactTable
    structure: StructureOperator
    sensors: SensorSet
    support: RailSupport | None
    rail_offsets: np.ndarray
    dt: float
    veh: VehicleArrays
    bridge: BridgeStep
    sampler: DeckSampler
    sensor_obs: object
    impact: ImpactLoads | None = None
    bridge_length_m: float = 0.0

    @property
    def n_ws(self) -> int:
        return self.veh.ws_coach.size

    @property
    def n_coaches(self) -> int:
        return self.veh.M.shape[0]

    @property
    def Q0(self) -> np.ndarray:
        """(n_ws,) static wheel load of each wheelset's wheels, N."""
        return self.veh.Q0

    @property
    def kind(self) -> str:
        return self.structure.kind

    @property
    def tol_N(self) -> float:
        return self.veh.tol * float(self.veh.Q0.max())

    def with_solver(self, **changes) -> "Model":
        """The same model with other solver settings (``tol``, ``max_iter``,
        ``fastsim``, ``mu``, ``contact_damping``, ``keep_tangents``)."""
        allowed = {"tol", "max_iter", "fastsim", "mu", "contact_damping", "keep_tangents"}
        bad = set(changes) - allowed
        if bad:
            raise ValueError(f"with_solver: {sorted(bad)[0]!r} is not a solver setting; "
                             f"allowed: {', '.join(sorted(allowed))}")
        law = {_LAW_FIELD[k]: v for k, v in changes.items() if k in _LAW_FIELD}
        veh = self.veh._replace(contact=self.veh.contact._replace(**law),
                                **{k: v for k, v in changes.items() if k not in _LAW_FIELD})
        return replace(self, veh=_with_equilibrium(veh))


# the solver settings :meth:`Model.with_solver` takes that belong to the contact law
_LAW_FIELD = {"fastsim": "fastsim", "mu": "mu", "contact_damping": "damping"}


def _with_equilibrium(veh: VehicleArrays) -> VehicleArrays:
    """``veh`` with its reference (equilibrium) wheel-rail forces on level rigid track,
    standing and rolling: rolling adds the spin-creep forces, which do not depend on
    the speed (xi_sp = -sin(delta)/r0), so q = 0 is an equilibrium at any constant
    speed. They depend on the contact settings, so every change of those recomputes
    them."""
    n_ws = veh.Q0.size
    gen0, rl0 = [], []
    for Vref in (0.0, max(1.0, 10 * veh.contact.v_min)):
        z = np.zeros((n_ws, 5))
        base = np.zeros((n_ws, 2, 2))
        out = ContactForces(np.zeros((n_ws, 5)), np.zeros((n_ws, 2, 4)),
                            np.zeros((n_ws, 2, 2)), np.zeros(n_ws, np.int64))
        wheel_rail_forces(veh.contact, veh.a0, WheelsetMotion(z, z, base, base, np.zeros(n_ws)),
                          float(Vref), out)
        gen0.append(out.gen)
        rl0.append(out.rail)
    return veh._replace(gen0=np.array(gen0), rl0=np.array(rl0))


def _condensation(M, C, K, long_load, rows, contact_dofs, ws_coach, gamma: float, beta: float,
                  dts: np.ndarray) -> dict:
    """The vehicles' Newmark step condensed onto the coordinates the nonlinear forces
    act on (static condensation of the effective stiffness, exact).

    Per coach, ``z = Ut q``: the contact dofs of its wheelsets (and rails), then its
    ``rows`` (n_c, n_r, nd: bumpstops, dampers). With ``K_eff q1 = U f(z) + rhs``
    (``U = Ut^T``, ``rhs`` the Newmark history and the train acceleration's load) the
    step is ``z = a + S f(z)`` with ``b = K_eff^-1 rhs``, ``a = Ut b`` and
    ``S = Ut K_eff^-1 U``; once ``z`` is found,
    ``q1 = b + E (z - a)`` with ``E = K_eff^-1 U S^-1``. Returns, per step level and
    coach, ``Ut`` (n_c, m, nd), ``S`` (n_lev, n_c, m, m), ``E`` (n_lev, n_c, nd, m) and
    ``K_eff^-1`` times ``M``, ``C`` and the longitudinal load (``KiM``, ``KiC``, ``KiL``).
    """
    n_c, nd = M.shape[:2]
    n_wc = contact_dofs.shape[0] // n_c
    m_ws = contact_dofs.shape[1]
    n_b = rows.shape[1]
    m = n_wc * m_ws + n_b
    Ut = np.zeros((n_c, m, nd))
    for w in range(contact_dofs.shape[0]):
        c, loc = ws_coach[w], w - ws_coach[w] * n_wc
        Ut[c, loc * m_ws + np.arange(m_ws), contact_dofs[w]] = 1.0
    Ut[:, n_wc * m_ws:, :] = rows
    out = {k: [] for k in ("S", "E", "KiM", "KiC", "KiL")}
    for h in dts:
        Keff = effective_matrix(M, C, K, h, gamma, beta)
        S_l, E_l, M_l, C_l, L_l = [], [], [], [], []
        for c in range(n_c):
            T = np.linalg.solve(Keff[c], Ut[c].T)                  # K_eff^-1 U
            S = Ut[c] @ T
            S_l.append(S)
            E_l.append(np.linalg.solve(S.T, T.T).T)                 # T S^-1
            M_l.append(np.linalg.solve(Keff[c], M[c]))
            C_l.append(np.linalg.solve(Keff[c], C[c]))
            L_l.append(np.linalg.solve(Keff[c], long_load[c]))
        for k, v in zip(("S", "E", "KiM", "KiC", "KiL"), (S_l, E_l, M_l, C_l, L_l)):
            out[k].append(v)
    out = {k: np.ascontiguousarray(np.array(v, float)) for k, v in out.items()}
    out["Ut"] = np.ascontiguousarray(Ut)
    return out


def _nonlinear_rows(coaches, nd: int, n_zc: int):
    """Each coach's nonlinear rows (bumpstops, then the damper groups' elongations not
    equal to a bumpstop's or an earlier damper's, which share that row), the z
    coordinate of each damper group and its packed law."""
    n_d = {c.damper_rows.shape[0] for c in coaches}
    n_b = {c.bump_rows.shape[0] for c in coaches}
    if len(n_d) != 1 or len(n_b) != 1:
        raise ValueError("every vehicle of a train must have the same number of bumpstops and "
                         f"of hydraulic damper groups (got {sorted(n_b)} bumpstops, "
                         f"{sorted(n_d)} damper groups)")
    rows, index = [], []
    for c in coaches:
        own = [np.pad(r, (0, nd - c.n_dof)) for r in c.bump_rows]
        idx = []
        for r in c.damper_rows:
            r = np.pad(r, (0, nd - c.n_dof))
            same = [i for i, o in enumerate(own) if np.allclose(o, r, rtol=0, atol=1e-12)]
            if not same:
                own.append(r)
                same = [len(own) - 1]
            idx.append(n_zc + same[0])
        if own and np.linalg.matrix_rank(np.array(own)) < len(own):
            # e.g. two yaw-damper kinds at one height on other arms: their rows combine
            # to each other's, the condensed step's S would be singular
            raise ValueError(f"vehicle {c.name!r}: its bumpstop and damper rows are not "
                             "independent (dampers of one axis at one height on one bogie: "
                             "give them as one kind, or at their own heights)")
        rows.append(own)
        index.append(idx)
    if len({len(r) for r in rows}) != 1:
        raise ValueError("every vehicle of a train must have its hydraulic dampers where the "
                         "others have theirs (their rows differ in number)")
    n_c, n_r = len(coaches), len(rows[0])
    out = np.zeros((n_c, n_r, nd))
    for c, own in enumerate(rows):
        if n_r:
            out[c] = own
    par = np.zeros((n_c, n_d.pop(), N_PAR))
    for c, coach in enumerate(coaches):
        par[c] = coach.damper_par
    return out, np.array(index, np.int64).reshape(n_c, -1), par


def build_model(train: Train, table: ContactTable, structure: StructureOperator,
                sensors: SensorSet, dt: float, *, rail_offsets: np.ndarray,
                impact: ImpactLoads | None = None,
                mu: float = 0.3, fastsim: bool = False, tol: float = 1e-4,
                gamma: float = 0.6, contact_damping: float = 0.0,
                rail_support: RailSupport | None = None, max_iter: int = 30,
                keep_tangents: bool = True, deck_longitudinal_loads: bool = True,
                v_min: float = 0.1, bridge_length_m: float = 0.0) -> Model:
    """Assemble the coupled model from its parts.

    ``rail_support``: an elastic rail under every wheel (four rail dofs per wheelset
    appended to its vehicle, see :mod:`ttb_env.track.rail_support`); ``None``: the rail
    heads follow the deck rigidly. ``deck_longitudinal_loads``: the deck carries the
    longitudinal wheel-rail forces of the last step (False: as before the engine, when
    it did not). ``keep_tangents``: a coach keeps its re-linearised contact tangent from
    step to step (False: every step starts from equilibrium). The vehicles' Newmark
    uses ``gamma`` (0.6 by default) with ``beta = (gamma + 1/2)^2 / 4``: it damps the
    wheelset modes on the Hertz contact (100-200 Hz, unresolved at dt ~ 1 ms) and the
    body modes (1-10 Hz) only by ``(gamma - 1/2) omega dt / 2``.
    """
    coaches = train.coaches
    if len({(c.n_dof, len(c.wheelset_bodies)) for c in coaches}) != 1:
        raise ValueError("every vehicle of a train must have the same number of dofs "
                         "and wheelsets")
    mats = [(c.M, c.K, c.C) for c in coaches]
    n_wc = len(coaches[0].wheelset_bodies)
    rail_dofs = np.zeros((len(coaches) * n_wc, 0), np.int64)
    if rail_support is not None:
        mats, rd = [], []
        for c in coaches:
            *mkc, dofs = augment(c.M, c.K, c.C, n_wc, rail_support)
            mats.append(mkc)
            rd.append(dofs)
        rail_dofs = np.vstack(rd).astype(np.int64)
    M, K, C = (np.ascontiguousarray(np.array([m[i] for m in mats], float)) for i in range(3))
    nd = M.shape[1]
    contact_dofs_per_ws = 5 + rail_dofs.shape[1]
    rows, damp_row, damp_par = _nonlinear_rows(coaches, nd, n_wc * contact_dofs_per_ws)
    long_load = np.array([np.pad(longitudinal_loads(c), (0, nd - c.n_dof)) for c in coaches])
    bump_par = np.array([c.bump_par for c in coaches], float)
    Q0 = train.static_wheel_loads
    a0 = static_approach(table, Q0)
    n_ws = Q0.size
    beta = (gamma + 0.5) ** 2 / 4
    dts = dt / 2.0 ** np.arange(MAX_HALVINGS + 1)
    ws_coach = np.concatenate([np.full(len(c.wheelset_bodies), i)
                               for i, c in enumerate(coaches)]).astype(np.int64)
    ws_dofs = np.vstack([c.wheelset_dofs(k) for c in coaches
                         for k in range(len(c.wheelset_bodies))]).astype(np.int64)
    bounded = np.ones(M.shape[:2], bool)
    bounded[ws_coach, ws_dofs[:, PITCH]] = False      # spin angles: no spring holds them
    sup_k = rail_support.stiffness_N_m if rail_support is not None else np.zeros(2)
    sup_c = rail_support.damping_Ns_m if rail_support is not None else np.zeros(2)
    contact_dofs = np.ascontiguousarray(np.hstack([ws_dofs, rail_dofs]))
    veh = VehicleArrays(
        M=M, **_condensation(M, C, K, long_load, rows, contact_dofs, ws_coach, gamma, beta, dts),
        dts=dts, bump_par=bump_par, n_bump=int(coaches[0].bump_rows.shape[0]),
        damp_row=damp_row, damp_par=damp_par, ws_coach=ws_coach,
        ws_dofs=ws_dofs, contact_dofs=contact_dofs, rail_dofs=rail_dofs,
        sup_k=np.asarray(sup_k, float), sup_c=np.asarray(sup_c, float), bounded=bounded,
        ws_offsets=train.wheelset_offsets.astype(float), head_coach_x=float(train.coach_x[0]),
        carbody_x=np.array([[c.params.half_bogie_distance, -c.params.half_bogie_distance]
                            if c.params else [0.0, 0.0] for c in coaches], float),
        Q0=Q0.astype(float), a0=a0, gen0=np.zeros((2, n_ws, 5)), rl0=np.zeros((2, n_ws, 2, 2)),
        contact=contact_law(table, mu, v_min, fastsim, contact_damping), gamma=float(gamma),
        beta=float(beta), tol=float(tol), max_iter=int(max_iter),
        keep_tangents=bool(keep_tangents), deck_long=bool(deck_longitudinal_loads))
    veh = _with_equilibrium(veh)
    sampler = DeckSampler(structure.fe)
    offs = np.asarray(rail_offsets, float)
    obs = structure.observation(sensors.S)
    bridge = structure.stepper(sampler, offs, sensors, obs, impact, dts)
    return Model(train=train, table=table, structure=structure, sensors=sensors,
                 support=rail_support, rail_offsets=offs, dt=float(dt), veh=veh, bridge=bridge,
                 sampler=sampler, sensor_obs=obs, impact=impact,
                 bridge_length_m=float(bridge_length_m))


def _digest(h, obj) -> None:
    """Feed ``obj`` (arrays, sparse matrices, named tuples, dataclasses, scalars) into
    the hash ``h``."""
    import dataclasses

    if obj is None or isinstance(obj, (bool, int, float, str)):
        h.update(repr(obj).encode())
    elif isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        h.update(f"{a.dtype.str}{a.shape}".encode())
        h.update(a.tobytes())
    elif sp.issparse(obj):
        c = sp.csr_matrix(obj)
        c.sort_indices()
        for part in (c.shape, c.data, c.indices, c.indptr):
            _digest(h, np.asarray(part))
    elif isinstance(obj, tuple):                    # named tuples included
        for item in obj:
            _digest(h, item)
    elif dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            _digest(h, getattr(obj, f.name))
    else:
        raise TypeError(f"fingerprint: cannot hash a {type(obj).__name__}")


def fingerprint(model: Model) -> str:
    """SHA-256 of everything a run on ``model`` reads: the compiled vehicle arrays and
    those of the structure's step, the contact table, the structure's matrices, the deck
    sampler, the sensors' observation, the unit impact loads, the rail offsets and the time step. Two models
    with the same fingerprint step identically."""
    import hashlib

    h = hashlib.sha256()
    op = model.structure
    smp = model.sampler
    for part in (model.veh, model.bridge.arrays, model.table, op.M, op.C, op.K, smp.x0, smp.L,
                 smp.idx, smp.mask, smp._U, smp._Th, model.sensor_obs, model.impact, model.rail_offsets, model.dt,
                 model.bridge_length_m):
        _digest(h, part)
    return h.hexdigest()
