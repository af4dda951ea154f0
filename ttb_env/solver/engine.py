"""Stepping a coupled model: :func:`step` and :func:`simulate`.

``step(model, excitation, state, n, accel)`` advances the state in place, as MuJoCo's
``mj_step`` does with ``mjModel``/``mjData``. Per step (t -> t + dt), Newmark on both
subsystems: average acceleration for the bridge; for the vehicles ``gamma = 0.6,
beta = 0.3025`` (see :func:`~ttb_env.solver.model.build_model`):

1. the train advances (speed changed by ``accel`` over the step); wheel positions,
   irregularity and the deck points under the wheels (Hermite shape functions, rail
   offsets) are evaluated once;
2. fixed-point iteration: the bridge takes a trial step under the current loads on the
   deck (plus the vessel impact); the rail motion under each wheel follows
   (displacement, and velocity including the convective ``V du/dx`` term); the vehicles
   take one modified-Newton Newmark update on a tangent per coach (suspension plus the
   contact linearised at equilibrium, rebuilt when the speed changes by 0.1 m/s, by
   0.01 m/s below 2 m/s, or crosses ``v_min``); the kernel gives new wheel-rail forces;
3. the iteration stops when the change of the wheel-rail forces (and of the pad forces
   on elastic rails) falls below ``tol * Q0``. When a wheel runs onto its flange or
   lifts, an iteration that stops contracting re-linearises the contact of the coaches
   not yet converged at the current iterate (one directional difference of the kernel
   along the Newmark direction ``(dq, c1 dq)``), and a coach keeps that tangent from
   step to step (in the State); an iteration whose residual grows has its updates
   damped. A step that still ends above the tolerance after ``max_iter``, diverges or
   puts a wheel off its table is tried once more from the equilibrium tangents if it
   started from kept ones, then redone from its start as two steps of dt/2 (down to
   dt/4: a flange impact on rigid rails lasts a few ms), counted in ``halved_steps``;
   one that fails even then is committed and counted (``unconverged_steps``), or
   raised (divergence, derailment) with the time and wheelset. A derailment raised
   inside a halved step leaves the state at the last committed part.

The structure owns its side of a step (``model.bridge``, a
:class:`~ttb_env.solver.structure.BridgeStep`): the modal bridge (:mod:`rom.step`) runs
whole stretches of steps in one compiled call, so Python only sees the rare halved
step; the full order (:mod:`ttb_env.solver.full_step`) forms its point compliance by
sparse solves each step and runs the same compiled iteration. The engine never asks
which one it holds.
"""
from __future__ import annotations

from dataclasses import dataclass
from time import perf_counter

import numpy as np

from ..progress import steps as progress_steps
from . import compiled as cc
from .excitation import Excitation
from .model import MAX_HALVINGS, Model
from .newmark import DivergenceError, Interrupted, WheelsetOffTable
from .result import TrainResult
from .state import State


@dataclass
class Records:
    """Preallocated step outputs (row ``i`` for the ``i``-th recorded step)."""

    tsv: np.ndarray               # (n, 3): time, head position, speed
    Q: np.ndarray                 # (n, n_ws, 2)
    Y: np.ndarray
    carbody_acc: np.ndarray       # (n, n_c, 2, 2)
    wheelset_lateral: np.ndarray  # (n, n_ws)
    sensor_disp: np.ndarray       # (n, 3 n_s)
    sensor_acc: np.ndarray
    impact_N: np.ndarray          # (n,)
    iterations: np.ndarray        # (n,) int

    @classmethod
    def empty(cls, model: Model, n: int) -> "Records":
        n_ws, n_c = model.n_ws, model.n_coaches
        ns3 = 3 * len(model.sensors.names)
        return cls(np.zeros((n, 3)), np.zeros((n, n_ws, 2)), np.zeros((n, n_ws, 2)),
                   np.zeros((n, n_c, 2, 2)), np.zeros((n, n_ws)), np.zeros((n, ns3)),
                   np.zeros((n, ns3)), np.zeros(n), np.zeros(n, np.int64))

    def args(self) -> tuple:
        return (self.tsv, self.Q, self.Y, self.carbody_acc, self.wheelset_lateral,
                self.sensor_disp, self.sensor_acc, self.impact_N, self.iterations)


# --------------------------------------------------------------- one step
def _raise(model: Model, state: State, status: int, level: int) -> None:
    wk = state.work
    t1 = state.t + model.veh.dts[level]
    note = f"now {model.dt:g} s" + ("" if level == 0 else f"; it failed at {model.veh.dts[level]:g} s")
    if status == cc.OFF_TABLE:
        w = int(wk.out_int[1])
        raise WheelsetOffTable(
            f"wheelset {w + 1} left the contact table (|y - y_rail| > "
            f"{model.table.y[-1] * 1e3:.0f} mm) at t = {t1:.4f} s: flange climbing "
            f"(derailment), or a numerical instability if it persists at a smaller "
            f"solver.dt_s ({note})", t1, w + 1)
    if status == cc.BRIDGE_DIVERGED:
        raise DivergenceError(f"bridge response diverged at t = {t1:.4f} s (non-finite); "
                              f"reduce solver.dt_s ({note}) or check the model for mechanisms")
    raise DivergenceError(f"vehicle response diverged at t = {t1:.4f} s; reduce "
                          f"solver.dt_s ({note})")


def _one(model: Model, ex, st: State, level: int, accel: float, sens_d, sens_a) -> int:
    """One attempt at ``level``, committed unless it fails (at the finest level a
    non-converged step is committed)."""
    return model.bridge.attempt(model, ex, st, level, accel, level == MAX_HALVINGS, sens_d,
                                sens_a)


def _advance(model: Model, ex, st: State, level: int, accel: float, sens_d, sens_a,
             failed: int = cc.PENDING) -> bool:
    """A step at ``level``, halved where it fails; returns whether every part converged
    (raises where a divergence or derailment persists at the finest level). ``failed``:
    the status of an attempt at this level already made (by the compiled stretch)."""
    status = failed if failed != cc.PENDING else _one(model, ex, st, level, accel, sens_d, sens_a)
    if status != cc.OK and level == 0 and st.work.out_int[2]:
        # a tangent kept from an earlier step may no longer fit (a wheel that has left
        # its flange): the step is tried again from the equilibrium tangents before it
        # is halved
        st.arrays.kept[:] = False
        status = _one(model, ex, st, level, accel, sens_d, sens_a)
    if status == cc.OK:
        return True
    if level == MAX_HALVINGS:
        if status == cc.NOT_CONVERGED:
            return False
        _raise(model, st, status, level)
    st.arrays.count[cc.HALVED] += 1
    first = _advance(model, ex, st, level + 1, accel, sens_d, sens_a)
    second = _advance(model, ex, st, level + 1, accel, sens_d, sens_a)
    return first and second


def step(model: Model, excitation: Excitation, state: State, n: int = 1, accel: float = 0.0,
         records: Records | None = None, record_every: int = 1) -> Records:
    """Advance ``state`` by ``n`` steps of ``model.dt``; ``accel`` (m/s^2) changes the
    speed (the speed stops at zero).

    With ``records``, the outputs of every ``record_every``-th step and of the last go
    to the rows of :func:`~ttb_env.solver.compiled.record_row`; without, the last
    step's outputs go to one row that the next call overwrites. Returns the records.
    Raises :class:`WheelsetOffTable` (a derailment: the state stays at the last
    committed step) or :class:`DivergenceError`.
    """
    if not np.isfinite(accel):
        raise ValueError(f"accel = {accel!r}: must be finite (m/s^2)")
    if n < 0:
        raise ValueError(f"n = {n}: must be >= 0 steps")
    if records is None:
        if state.last is None:
            state.last = Records.empty(model, 1)
        records, record_every = state.last, max(n, 1)
    _steps(model, excitation.arrays(model), state, 0, n, n - 1, records,
           max(int(record_every), 1), accel)
    return records


def _steps(model: Model, ex, state: State, i0: int, i1: int, last: int, rec: Records,
           every: int, accel: float) -> None:
    """Steps ``i0 .. i1-1`` of a call whose last step is ``last``."""
    ns3 = 3 * len(model.sensors.names)
    sens_d, sens_a = np.zeros(ns3), np.zeros(ns3)
    wk = state.work
    i = i0
    while i < i1:
        # the structure runs what it can in one call (the modal bridge: a stretch of
        # steps up to the first that needs halving; the full order: none, PENDING)
        i, status = model.bridge.run(model, ex, state, i, i1, last, accel, every, rec.args())
        if status == cc.OK:
            break
        if not _advance(model, ex, state, 0, accel, sens_d, sens_a, failed=status):
            state.arrays.count[cc.UNCONVERGED] += 1
        row = cc.record_row(i, every, last)
        if row >= 0:
            cc.record(model.veh, state.arrays, wk, sens_d, sens_a, wk.out_f[0], wk.out_int[0],
                      min(row, rec.tsv.shape[0] - 1), *rec.args())
        i += 1


def simulate(model: Model, excitation: Excitation, state: State, n_steps: int, *,
             progress: bool = False, record_every: int = 1) -> TrainResult:
    """Run ``n_steps`` steps at constant speed and record every ``record_every``-th
    (the tangents cached in ``state`` carry on: a fresh :func:`initial_state` starts
    from none, so a run depends only on the model, excitation and start).

    A derailment (a wheelset off its contact table) ends the run and is reported in
    ``TrainResult.derailment`` with what was computed up to it. Ctrl-C raises
    :class:`~ttb_env.solver.newmark.Interrupted` (a ``KeyboardInterrupt``) carrying the
    partial result.
    """
    if n_steps < 1:
        raise ValueError(f"n_steps = {n_steps}: must be >= 1")
    every = max(int(record_every), 1)
    n_rows = (n_steps - 1) // every + 2
    ex = excitation.arrays(model)
    rec = Records.empty(model, n_rows)
    chunk = max(1, min(n_steps, 500))
    derailment = None
    interrupted = False
    done = 0
    tick = perf_counter()
    try:
        for _ in progress_steps((n_steps + chunk - 1) // chunk, f"train-bridge ({model.kind})",
                                progress, block=chunk, total=n_steps):
            m = min(chunk, n_steps - done)
            try:
                _steps(model, ex, state, done, done + m, n_steps - 1, rec, every, 0.0)
            except WheelsetOffTable as exc:
                # a result, not a failure: keep what was computed up to the derailment
                derailment = {"time_s": exc.time_s, "wheelset": exc.wheelset,
                              "head_x_m": state.head_x_m, "message": str(exc)}
                off_table = exc
                break
            done += m
    except KeyboardInterrupt:
        interrupted = True                  # raised below, with what was computed
    wall = perf_counter() - tick
    rows = _rows_written(rec, state)
    if rows == 0:
        if interrupted:
            raise Interrupted(None) from None
        if derailment:
            raise off_table                  # derailed before the first recorded row
        raise DivergenceError("no step was computed")
    r = Records(*(a[:rows] for a in rec.args()))
    d = state.diagnostics
    ns = len(model.sensors.names)
    tsv = r.tsv
    result = TrainResult(tsv[:, 0].copy(), tsv[:, 1].copy(), tsv[:, 2].copy(), r.Q, r.Y, model.veh.Q0,
                       r.carbody_acc, r.wheelset_lateral, model.veh.ws_offsets, model.sensors.names,
                       r.sensor_disp.reshape(rows, ns, 3), r.sensor_acc.reshape(rows, ns, 3),
                       r.impact_N, model.kind, d.max_iterations, d.max_force_residual_N,
                       model.bridge_length_m, derailment, d.unconverged_steps, d.tangent_updates,
                       d.halved_steps, model.train.coach_x[:, None] + model.veh.carbody_x,
                       model.veh.ws_coach, wall_time_s=wall)
    if interrupted:
        raise Interrupted(result) from None
    return result


def _rows_written(rec: Records, state: State) -> int:
    """Rows of ``rec`` filled so far (times are positive and increasing)."""
    t = rec.tsv[:, 0]
    return int(np.count_nonzero(t > 0.0)) if t.size else 0
