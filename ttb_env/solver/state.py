"""The mutable state of a coupled run: preallocated arrays only.

:class:`State` is what evolves (train position and speed, vehicle and bridge
coordinates, the last wheel-rail and deck forces, the impact time);
:meth:`State.copy` gives an independent snapshot and :meth:`State.restore` puts one
back, so a learning loop can branch and rewind. The contact tangents a coach
keeps from step to step are part of it too, so a restored state steps exactly as the
original did. The step's counters (iterations, halvings, unconverged steps,
re-linearisations) travel with it in two small arrays and are read through
:class:`Diagnostics`.

Its :class:`WorkArrays` (``State.work``) are the step's
scratch arrays and the cache of the equilibrium contact tangents per speed bin: they
belong to the state, not to the :class:`~ttb_env.solver.model.Model`, so one model
serves any number of states (threads, branches) and a run depends only on its model,
excitation and start. A copy copies them too, so a branch steps bit for bit as the
original would have.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import compiled as cc



class StateArrays(NamedTuple):
    scal: np.ndarray           # t, head position, V, t_impact (nan before the impact),
    #                            speed key of the kept tangents
    q: np.ndarray              # (n_c, nd)
    v: np.ndarray
    a: np.ndarray
    ub: np.ndarray             # (n,) bridge
    vb: np.ndarray
    ab: np.ndarray
    rail_force: np.ndarray     # (n_ws, 2, 2) load on the deck under each wheel
    contact_force: np.ndarray  # (n_ws, 2, 2) wheel-rail forces on the rails
    long_force: np.ndarray     # (n_ws, 2) longitudinal wheel-rail force on each wheel
    kept: np.ndarray           # (n_c,) bool: the coach keeps a re-linearised tangent
    Kinv_kept: np.ndarray      # (n_c, m, m) those tangents (at the run's step)
    count: np.ndarray          # int64 counters
    stat: np.ndarray           # float diagnostics
    damper: np.ndarray         # (n_c, n_d, 2) hydraulic dampers' stroke (m) and its rate


class WorkArrays(NamedTuple):
    x: np.ndarray              # (n_ws,)
    base_d: np.ndarray         # (n_ws, 2, 2)
    base_v: np.ndarray
    psi: np.ndarray
    sup_dk: np.ndarray         # (n_ws,) vertical rail support factor - 1 under each wheelset
    on: np.ndarray             # (n_ws,) wheelsets on the deck
    elem: np.ndarray           # (n_ws,) their deck element
    sloc: np.ndarray           # (n_ws,) local coordinate in it
    B: np.ndarray              # (4 n_ws, n) point operator (modal)
    Bx: np.ndarray
    Bu0: np.ndarray            # (4 n_ws,) point displacement without the rail loads
    Bxu0: np.ndarray
    Bvc: np.ndarray            # point velocity's constant part
    Bu: np.ndarray
    Bxu: np.ndarray
    G: np.ndarray              # (4 n_ws)^2 point compliance, row-major (full order)
    Gx: np.ndarray             # its x-derivative rows
    resid: np.ndarray          # (4 n_ws,) impact static residual at the points
    fvec: np.ndarray           # (4 n_ws,) rail loads at the points
    hist: np.ndarray           # (n,) bridge
    x_m: np.ndarray            # (n,) scratch of the Newmark history and rates
    x_c: np.ndarray
    u_free: np.ndarray
    du: np.ndarray
    g: np.ndarray
    vconst: np.ndarray
    q1: np.ndarray             # (n_c, nd)
    v1: np.ndarray
    a1: np.ndarray
    a_h: np.ndarray
    v_h: np.ndarray
    b: np.ndarray              # (n_c, nd) K_eff^-1 (history + acceleration load)
    F: np.ndarray              # (n_c, nd) contact forces (deviation from equilibrium)
    z: np.ndarray              # (n_c, m) condensed coordinates (see VehicleArrays.Ut)
    za: np.ndarray             # (n_c, m) Ut b
    fz: np.ndarray             # (n_c, m) nonlinear forces on z
    gz: np.ndarray             # (n_c, m) residual z - za - S fz
    dz: np.ndarray
    qw: np.ndarray             # (n_ws, 5)
    vw: np.ndarray
    gen: np.ndarray
    d: np.ndarray              # (n_ws, 2, 2) rail heads, deck + irregularity (+ rail)
    dv: np.ndarray
    d_rail: np.ndarray         # (n_ws, 2, 2) deck + irregularity
    v_rail: np.ndarray
    wheel: np.ndarray          # (n_ws, 2, 4)
    rl: np.ndarray             # (n_ws, 2, 2)
    rail_force: np.ndarray
    contact: np.ndarray
    status: np.ndarray         # (n_ws,) int64
    Kinv: np.ndarray           # (n_lev, n_c, m, m) inverse condensed tangent at
    #                            equilibrium per level: (I - S J)^-1, J the contact's
    Kinv_key: np.ndarray       # (n_lev, 2): speed key (0.1 m/s) and creep flag; nan = none
    Kinv_it: np.ndarray        # (n_lev, n_c, m, m) re-linearised tangents (finer steps)
    use_it: np.ndarray         # (n_lev, n_c) bool: the coach iterates on its Kinv_it
    Kinv_prev: np.ndarray
    out_int: np.ndarray        # (3,) iterations, failing wheelset, 1 if kept tangents were used
    out_f: np.ndarray          # (2,) impact amplitude, last force residual


@dataclass(frozen=True)
class Diagnostics:
    """Counters of the coupling iteration since the state was created."""

    steps: int                    # attempts, halved ones included
    iterations: int
    max_iterations: int
    unconverged_steps: int        # run steps with a part above the tolerance at dt/4
    tangent_updates: int          # contact re-linearisations inside a step
    halved_steps: int
    max_force_residual_N: float

    @property
    def mean_iterations(self) -> float:
        return self.iterations / max(self.steps, 1)


class State:
    """Everything that evolves in a coupled run (SI).

    Attributes
    ----------
    arrays : StateArrays
        The arrays the compiled step updates in place.
    work : WorkArrays
        The step's scratch arrays and the equilibrium-tangent cache.
    """

    __slots__ = ("arrays", "work", "last")

    def __init__(self, arrays: StateArrays, work: WorkArrays):
        self.arrays = arrays
        self.work = work
        self.last = None          # the one-row Records of step() without records

    # scalar views
    @property
    def t(self) -> float:
        """Time, s."""
        return float(self.arrays.scal[cc.T])

    @property
    def head_x_m(self) -> float:
        """Position of the train head along the line, m."""
        return float(self.arrays.scal[cc.X_HEAD])

    @property
    def V(self) -> float:
        """Speed, m/s."""
        return float(self.arrays.scal[cc.V])

    @property
    def t_impact(self) -> float | None:
        """Time of the vessel's first contact, s (None before it)."""
        t = float(self.arrays.scal[cc.T_IMPACT])
        return None if math.isnan(t) else t

    @property
    def q(self) -> np.ndarray:
        return self.arrays.q

    @property
    def v(self) -> np.ndarray:
        return self.arrays.v

    @property
    def a(self) -> np.ndarray:
        return self.arrays.a

    @property
    def bridge_u(self) -> np.ndarray:
        return self.arrays.ub

    @property
    def contact_force(self) -> np.ndarray:
        return self.arrays.contact_force

    @property
    def diagnostics(self) -> Diagnostics:
        c, f = self.arrays.count, self.arrays.stat
        return Diagnostics(int(c[cc.STEPS]), int(c[cc.ITERATIONS]), int(c[cc.MAX_ITER]),
                           int(c[cc.UNCONVERGED]), int(c[cc.TANGENT_UPDATES]),
                           int(c[cc.HALVED]), float(f[cc.MAX_RESIDUAL]))

    def copy(self) -> "State":
        """An independent copy (no array is shared, the tangent cache included)."""
        return State(StateArrays(*(a.copy() for a in self.arrays)),
                     WorkArrays(*(a.copy() for a in self.work)))

    def restore(self, other: "State") -> None:
        """Overwrite this state with ``other`` (in place, arrays keep their identity)."""
        for mine, theirs in zip((*self.arrays, *self.work), (*other.arrays, *other.work)):
            mine[...] = theirs


def new_workspace(model) -> WorkArrays:
    """Scratch arrays and an empty equilibrium-tangent cache for a state of ``model``."""
    veh = model.veh
    n_c, nd = veh.M.shape[:2]
    mz = veh.S.shape[3]
    n_ws = veh.ws_coach.size
    n_b, n_pg = model.bridge.workspace_sizes(n_ws)
    n_p = 4 * n_ws
    n_lev = veh.dts.size
    z = np.zeros
    return WorkArrays(
        x=z(n_ws), base_d=z((n_ws, 2, 2)), base_v=z((n_ws, 2, 2)), psi=z(n_ws), sup_dk=z(n_ws),
        on=z(n_ws, np.int64), elem=z(n_ws, np.int64), sloc=z(n_ws),
        B=z((n_p, n_b)), Bx=z((n_p, n_b)), Bu0=z(n_p), Bxu0=z(n_p), Bvc=z(n_p), Bu=z(n_p),
        Bxu=z(n_p), G=z(n_pg * n_pg), Gx=z(n_pg * n_pg), resid=z(n_p), fvec=z(n_p),
        hist=z(n_b), x_m=z(n_b), x_c=z(n_b), u_free=z(n_b), du=z(n_b), g=z(n_b), vconst=z(n_b),
        q1=z((n_c, nd)), v1=z((n_c, nd)), a1=z((n_c, nd)), a_h=z((n_c, nd)),
        v_h=z((n_c, nd)), b=z((n_c, nd)), F=z((n_c, nd)), z=z((n_c, mz)), za=z((n_c, mz)),
        fz=z((n_c, mz)), gz=z((n_c, mz)), dz=z((n_c, mz)), qw=z((n_ws, 5)), vw=z((n_ws, 5)),
        gen=z((n_ws, 5)), d=z((n_ws, 2, 2)), dv=z((n_ws, 2, 2)), d_rail=z((n_ws, 2, 2)),
        v_rail=z((n_ws, 2, 2)), wheel=z((n_ws, 2, 4)), rl=z((n_ws, 2, 2)),
        rail_force=z((n_ws, 2, 2)), contact=z((n_ws, 2, 2)),
        status=z(n_ws, np.int64), Kinv=z((n_lev, n_c, mz, mz)),
        Kinv_key=np.full((n_lev, 2), np.nan), Kinv_it=z((n_lev, n_c, mz, mz)),
        use_it=np.zeros((n_lev, n_c), bool),
        Kinv_prev=z((n_c, mz, mz)), out_int=z(3, np.int64), out_f=z(2))


def initial_state(model, speed_m_s: float, start_x_m: float) -> State:
    """The train in equilibrium with its head at ``start_x_m`` on rigid, level track,
    moving at ``speed_m_s``; the bridge at rest. Any start position works: the
    excitation fades its irregularity in from where the run starts."""
    if not (np.isfinite(speed_m_s) and speed_m_s >= 0.0):
        raise ValueError(f"speed_m_s = {speed_m_s!r}: must be finite and >= 0 m/s")
    if not np.isfinite(start_x_m):
        raise ValueError(f"start_x_m = {start_x_m!r}: must be finite (m)")
    veh = model.veh
    n_c, nd = veh.M.shape[:2]
    wr = 1.0 if speed_m_s >= veh.contact.v_min else speed_m_s / veh.contact.v_min
    rl = (1.0 - wr) * veh.rl0[0] + wr * veh.rl0[1]
    n_b = model.structure.n
    arrays = StateArrays(
        scal=np.array([0.0, float(start_x_m), float(speed_m_s), np.nan, np.nan]),
        q=np.zeros((n_c, nd)), v=np.zeros((n_c, nd)), a=np.zeros((n_c, nd)),
        ub=np.zeros(n_b), vb=np.zeros(n_b), ab=np.zeros(n_b),
        rail_force=rl, contact_force=rl.copy(),
        long_force=np.zeros((veh.ws_coach.size, 2)), kept=np.zeros(n_c, bool),
        Kinv_kept=np.zeros((n_c, veh.S.shape[3], veh.S.shape[3])), count=np.zeros(6, np.int64),
        stat=np.zeros(1), damper=np.zeros((n_c, veh.damp_row.shape[1], 2)))
    return State(arrays, new_workspace(model))
