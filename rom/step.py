"""The reduced structure's side of a coupled step (:class:`ModalStep`).

The solver holds a structure's step object and never asks which kind it is
(:class:`ttb_env.solver.structure.BridgeStep`). This one keeps the modal bridge as the
compiled step reads it (:class:`~ttb_env.solver.structure.ModalArrays`: mode shapes at
the two rails per deck element as cubic monomials, Newmark inverses per step level,
sensors) and runs whole stretches of steps in one compiled call: the kinematics, the
bridge's free response at the rail points (:func:`modal_prepare`), the coupling
iteration shared with the full order (:func:`ttb_env.solver.compiled.iterate`, matrix
free: ``B K_eff^-1 B^T f``), and the commit (:func:`modal_commit`).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from ttb_env.solver.compiled import (BRIDGE_DIVERGED, ITERATIONS, MODAL, NOT_CONVERGED, OK,
                                     STEPS, advance_train, commit_vehicles,
                                     equilibrium_tangent, impact_amplitude, iterate,
                                     locate_on_deck, rails_at, record, record_row,
                                     supports_at)
from ttb_env.solver.structure import ModalArrays
from ttb_env.solver.newmark import effective_matrix, history_vectors, newmark_rates


class ModalStep:
    """The modal bridge's step (see the module docstring); built by
    :meth:`rom.reduced.ReducedStructure.stepper`."""

    mode = MODAL

    def __init__(self, structure, sampler, rail_offsets, sensors, obs, impact, dts):
        self.arrays = modal_arrays(structure, sampler, rail_offsets, sensors, obs, impact, dts)

    def workspace_sizes(self, n_ws: int) -> tuple[int, int]:
        """(bridge coordinates, point-compliance size) of the step's scratch arrays."""
        return self.arrays.M.shape[0], 1

    def attempt(self, model, ex, st, level: int, accel: float, commit_unconverged: bool,
                sens_d: np.ndarray, sens_a: np.ndarray) -> int:
        return modal_step(model.veh, self.arrays, ex, st.arrays, st.work, level, float(accel),
                          commit_unconverged, sens_d, sens_a)

    def run(self, model, ex, st, i0: int, i1: int, last: int, accel: float, every: int,
            rec_args: tuple) -> tuple[int, int]:
        return modal_steps(model.veh, self.arrays, ex, st.arrays, st.work, i0, i1, last,
                           float(accel), every, *rec_args)


def modal_arrays(structure, sampler, rail_offsets: np.ndarray, sensors, obs: np.ndarray,
                 impact, dts: np.ndarray) -> ModalArrays:
    """The modal bridge for the compiled step: mode shapes at the two rails per deck
    element as cubic monomials in the local coordinate (exact: the Hermite
    interpolation of :class:`~ttb_env.bridge.sampler.DeckSampler` projected on the
    modes), the impact residual the same way, Newmark inverses per step level."""
    phi = structure.basis.shapes
    n = structure.n
    ne = sampler.elems.size
    r = np.asarray(rail_offsets, float)
    P = np.zeros((ne, 2, 4, 2, n))
    Px = np.zeros((ne, 2, 4, n))
    res = impact.residual if impact is not None and impact.residual is not None else None
    n_res = 0 if res is None else res.shape[1]
    R = np.zeros((ne, 2, 4, 2, n_res))
    for s in range(2):
        off = np.zeros((3, 3))
        off[0, 1], off[0, 2] = -r[s, 2], r[s, 1]
        off[1, 0], off[1, 2] = r[s, 2], -r[s, 0]
        off[2, 0], off[2, 1] = -r[s, 1], r[s, 0]
        for m in range(4):
            full = (sampler._U[:, m] - off @ sampler._Th[:, m]) * sampler.mask[:, None, :]
            coef = full[:, 1:3, :]                                 # lateral, vertical
            P[:, s, m] = np.einsum("ecj,ejm->ecm", coef, phi[sampler.idx])
            Px[:, s, m] = np.einsum("ej,ejm->em", full[:, 0, :], phi[sampler.idx])
            if n_res:
                R[:, s, m] = np.einsum("ecj,ejp->ecp", coef, res[sampler.idx])
    M, C, K = (np.ascontiguousarray(np.asarray(a, float))
               for a in (structure.M, structure.C, structure.K))
    Kinv = np.array([np.linalg.inv(effective_matrix(M, C, K, dt)) for dt in dts])
    O = np.ascontiguousarray(obs, float)
    O_res = (np.asarray(sensors.S @ res).reshape(-1, n_res) if n_res and sensors.S.shape[0]
             else np.zeros((O.shape[0], n_res)))
    pattern = (np.ascontiguousarray(impact.generalised) if impact is not None
               else np.zeros((n, 0)))
    return ModalArrays(M, C, Kinv, dts, sampler.x0.copy(), sampler.L.copy(), sampler.x_end,
                       P, Px, R, pattern, O, np.ascontiguousarray(O_res))



@njit(cache=True)
def modal_prepare(veh, mb, ex, st, wk, level, accel):
    """Kinematics, rails, impact and the modal bridge's free response at the points for
    one step; returns ``(n_on, V1, t1, s1, amp, c1_bridge)``."""
    dt = veh.dts[level]
    V1, Vm, t1, s1 = advance_train(st.scal, accel, dt, veh.ws_offsets, wk.x)
    rails_at(ex, wk.x, V1, wk.base_d, wk.base_v, wk.psi)
    supports_at(ex, wk.x, wk.sup_dk)
    amp = impact_amplitude(ex, st.scal, t1, s1, Vm, veh.head_coach_x)
    wk.out_f[0] = amp
    n_on = locate_on_deck(wk.x, mb.elem_x0, mb.elem_L, mb.x_end, wk.on, wk.elem, wk.sloc)
    n = mb.M.shape[0]
    # bridge Newmark (average acceleration): history, free response, velocity constant
    gb, bb = 0.5, 0.25
    c1 = gb / (bb * dt)
    history_vectors(st.ub, st.vb, st.ab, dt, gb, bb, wk.x_m, wk.x_c)
    wk.hist[:] = np.dot(mb.M, wk.x_m) + np.dot(mb.C, wk.x_c)
    # v1 = c1 u1 + vconst: the velocity of u1 = 0
    wk.du[:] = 0.0
    newmark_rates(st.ub, st.vb, st.ab, wk.du, dt, gb, bb, wk.vconst, wk.x_m)
    if amp != 0.0:
        for i in range(n):
            wk.hist[i] += mb.pattern[i, ex.pier] * amp
    # mode shapes at the rails of the wheelsets on the deck (cubic in the local s)
    P = mb.P
    for p in range(n_on):
        e = wk.elem[p]
        sl = wk.sloc[p]
        L = mb.elem_L[e]
        s2 = sl * sl
        s3 = s2 * sl
        for s in range(2):
            for j in range(2):
                i = 4 * p + 2 * s + j
                P0, P1, P2, P3 = P[e, s, 0, j], P[e, s, 1, j], P[e, s, 2, j], P[e, s, 3, j]
                Bi = wk.B[i]
                Bxi = wk.Bx[i]
                for m in range(n):
                    Bi[m] = P0[m] + sl * P1[m] + s2 * P2[m] + s3 * P3[m]
                    Bxi[m] = (P1[m] + 2.0 * sl * P2[m] + 3.0 * s2 * P3[m]) / L
                if j == 0:
                    # the longitudinal wheel-rail force of the last step loads the deck
                    # (explicitly: the deck's longitudinal motion does not reach the
                    # contact, and the force changes slowly)
                    fx = -st.long_force[wk.on[p], s] if veh.deck_long else 0.0
                    if fx != 0.0:
                        Px = mb.Px[e, s]
                        Q0_, Q1_, Q2_, Q3_ = Px[0], Px[1], Px[2], Px[3]
                        for m in range(n):
                            wk.hist[m] += fx * (Q0_[m] + sl * Q1_[m] + s2 * Q2_[m] + s3 * Q3_[m])
                r = 0.0
                if amp != 0.0 and mb.R.shape[4]:
                    k = ex.pier
                    r = (mb.R[e, s, 0, j, k] + sl * mb.R[e, s, 1, j, k] + s2 * mb.R[e, s, 2, j, k]
                         + s3 * mb.R[e, s, 3, j, k]) * amp
                wk.resid[i] = r
    wk.u_free[:] = np.dot(mb.Kinv[level], wk.hist)
    n_pts = 4 * n_on
    if n_on:
        wk.Bu0[:n_pts] = np.dot(wk.B[:n_pts], wk.u_free)
        wk.Bxu0[:n_pts] = np.dot(wk.Bx[:n_pts], wk.u_free)
        wk.Bvc[:n_pts] = np.dot(wk.B[:n_pts], wk.vconst)
    return n_on, V1, t1, s1, amp, c1


@njit(cache=True)
def modal_commit(mb, ex, st, wk, level, n_on, t1, amp, sens_d, sens_a):
    """The bridge at the end of the step (the trial under the last iteration's loads)
    and the sensors."""
    dt = mb.dts[level]
    if n_on:
        # the last iteration's point response left the modal increment under these
        # loads (wk.fvec) in wk.du
        u1 = wk.u_free + wk.du
    else:
        u1 = wk.u_free.copy()
    v1, a1 = wk.x_m, wk.x_c
    newmark_rates(st.ub, st.vb, st.ab, u1, dt, 0.5, 0.25, v1, a1)
    for i in range(u1.size):
        if not (math.isfinite(u1[i]) and math.isfinite(v1[i])):
            return BRIDGE_DIVERGED
    st.ub[:] = u1
    st.vb[:] = v1
    st.ab[:] = a1
    if mb.O.shape[0]:
        sens_d[:] = np.dot(mb.O, u1)
        if amp != 0.0 and mb.O_res.shape[1]:
            sens_d[:] += mb.O_res[:, ex.pier] * amp
        sens_a[:] = np.dot(mb.O, a1)
    return OK


@njit(cache=True)
def modal_step(veh, mb, ex, st, wk, level, accel, commit_unconverged, sens_d, sens_a):
    """One step of the modal operator at ``level``: committed when converged (or when
    ``commit_unconverged``); the state is left as it was otherwise. Returns the
    status."""
    scal0 = st.scal.copy()
    n_on, V1, t1, s1, amp, c1b = modal_prepare(veh, mb, ex, st, wk, level, accel)
    equilibrium_tangent(veh, level, V1, wk)
    status = iterate(MODAL, veh, mb, level, st, wk, n_on, V1, c1b, accel)
    it = wk.out_int[0]
    if status == OK or (status == NOT_CONVERGED and commit_unconverged):
        bs = modal_commit(mb, ex, st, wk, level, n_on, t1, amp, sens_d, sens_a)
        if bs != OK:
            st.scal[:] = scal0
            return bs
        commit_vehicles(veh, st, wk, level, it, t1, s1, V1)
    else:
        st.scal[:] = scal0            # the impact trigger too
        st.count[STEPS] += 1
        st.count[ITERATIONS] += it
    return status



@njit(cache=True)
def modal_steps(veh, mb, ex, st, wk, i0, i1, last, accel, rec_every, rec_tsv, rec_Q, rec_Y,
                rec_carbody, rec_yw, rec_sd, rec_sa, rec_imp, rec_it):
    """Steps ``i0 .. i1-1`` at the run's step; stops at the first one that does not
    converge (the caller halves it). Returns ``(index of that step or i1, status)``;
    rows as :func:`record_row` (clipped to the record's length)."""
    sens_d = np.zeros(mb.O.shape[0])
    sens_a = np.zeros(mb.O.shape[0])
    for i in range(i0, i1):
        status = modal_step(veh, mb, ex, st, wk, 0, accel, False, sens_d, sens_a)
        if status != OK:
            return i, status
        row = record_row(i, rec_every, last)
        if row >= 0:
            record(veh, st, wk, sens_d, sens_a, wk.out_f[0], wk.out_int[0],
                   min(row, rec_tsv.shape[0] - 1), rec_tsv, rec_Q, rec_Y, rec_carbody, rec_yw,
                   rec_sd, rec_sa, rec_imp, rec_it)
    return i1, OK
