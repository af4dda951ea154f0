"""The full-order structure's side of a coupled step (:class:`FullOrderStep`).

Each step forms the structure's point compliance at the wheels' rail points by sparse
solves with the factorised Newmark matrix, ``G = B K_eff^-1 B^T`` (and its slope rows),
then runs the coupling iteration the reduced structure runs too
(:func:`ttb_env.solver.compiled.iterate`, in its point-compliance mode), and commits the
bridge under the iteration's last rail loads. One step at a time: Python drives it.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from . import compiled as cc
from .structure import ModalArrays
from .newmark import Newmark, NewmarkState


@lru_cache(maxsize=1)
def _no_modal() -> ModalArrays:
    """Placeholder modal arrays for the compiled iteration in its point-compliance
    mode (which reads the compliance instead)."""
    z1, z2 = np.zeros(1), np.zeros((1, 1))
    return ModalArrays(z2, z2, np.zeros((1, 1, 1)), z1, z1, z1, 0.0, np.zeros((1, 2, 4, 2, 1)),
                       np.zeros((1, 2, 4, 1)), np.zeros((1, 2, 4, 2, 0)), np.zeros((1, 0)),
                       np.zeros((0, 1)), np.zeros((0, 0)))


class FullOrderStep:
    """The full-order bridge's step (see the module docstring); built by
    :meth:`ttb_env.solver.structure.FullOrderStructure.stepper`. Its factorised Newmark
    matrix per step level is built on first use in each process (a function of the
    structure alone; never pickled)."""

    mode = cc.COMPLIANCE
    arrays = None

    def __init__(self, structure, sampler, rail_offsets, impact, obs, dts):
        self.structure = structure
        self.sampler = sampler
        self.rail_offsets = np.asarray(rail_offsets, float)
        self.impact = impact
        self.obs = obs
        self.dts = np.asarray(dts, float)
        self._newmark: dict = {}

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_newmark"] = {}
        return state

    def workspace_sizes(self, n_ws: int) -> tuple[int, int]:
        """(bridge coordinates, point-compliance size) of the step's scratch arrays."""
        return 1, 4 * n_ws

    def integrator(self, level: int) -> Newmark:
        """Average-acceleration Newmark (sparse LU) at the step of ``level``."""
        if level not in self._newmark:
            op = self.structure
            self._newmark[level] = Newmark(op.M, op.C, op.K, float(self.dts[level]))
        return self._newmark[level]

    def run(self, model, ex, st, i0: int, i1: int, last: int, accel: float, every: int,
            rec_args: tuple) -> tuple[int, int]:
        """No compiled stretch: every step goes through :meth:`attempt`."""
        return i0, cc.PENDING

    def attempt(self, model, ex, st, level: int, accel: float, commit_unconverged: bool,
                sens_d: np.ndarray, sens_a: np.ndarray) -> int:
        """One step at ``level``: committed when converged (or when
        ``commit_unconverged``); the state is left as it was otherwise."""
        veh, wk, sa = model.veh, st.work, st.arrays
        dt = float(veh.dts[level])
        scal0 = sa.scal.copy()
        V1, Vm, t1, s1 = cc.advance_train(sa.scal, accel, dt, veh.ws_offsets, wk.x)
        cc.rails_at(ex, wk.x, V1, wk.base_d, wk.base_v, wk.psi)
        cc.supports_at(ex, wk.x, wk.sup_dk)
        amp = cc.impact_amplitude(ex, sa.scal, t1, s1, Vm, veh.head_coach_x)
        wk.out_f[0] = amp
        op = self.structure
        integ = self.integrator(level)
        bridge = NewmarkState(float(sa.scal[cc.T]), sa.ub, sa.vb, sa.ab)
        hist = integ.history(bridge)
        if amp:
            hist = hist + self.impact.patterns[:, ex.pier] * amp
        vconst = integ.rates(bridge, np.zeros_like(hist))[0]        # v1 = c1 u1 + vconst
        c1 = 0.5 / (0.25 * dt)
        on = np.flatnonzero(self.sampler.on_deck(wk.x))
        n_on = on.size
        W = None
        wk.resid[:] = 0.0
        if n_on:
            wk.on[:n_on] = on
            xp = np.repeat(wk.x[on], 2)
            offs = np.tile(self.rail_offsets, (n_on, 1))
            coef, dcoef, idx = self.sampler.sample(xp, offs, slope=True)
            B = op.point_operator(coef[:, 1:3, :], idx)
            Bx = op.point_operator(dcoef[:, 1:3, :], idx)
            # the longitudinal wheel-rail forces of the last step load the deck (as in
            # the modal step)
            if veh.deck_long:
                B_long = op.point_operator(coef[:, 0:1, :], idx)
                hist = hist - B_long.T @ sa.long_force[on].reshape(-1)
        u_free = integ.solve(hist)
        if n_on:
            W = integ.solve(np.asarray(B.T.todense()))             # (n, 4 n_on)
            n_p = 4 * n_on
            wk.G[:n_p * n_p] = np.asarray(B @ W).ravel()
            wk.Gx[:n_p * n_p] = np.asarray(Bx @ W).ravel()
            wk.Bu0[:n_p] = B @ u_free
            wk.Bxu0[:n_p] = Bx @ u_free
            wk.Bvc[:n_p] = B @ vconst
        cc.equilibrium_tangent(veh, level, V1, wk)
        status = cc.iterate(cc.COMPLIANCE, veh, _no_modal(), level, sa, wk, n_on, V1, c1,
                            float(accel))
        it = int(wk.out_int[0])
        if status == cc.OK or (status == cc.NOT_CONVERGED and commit_unconverged):
            u1 = u_free + (W @ wk.fvec[:4 * n_on] if n_on else 0.0)
            v1, a1 = integ.rates(bridge, u1)
            if not (np.isfinite(u1).all() and np.isfinite(v1).all()):
                sa.scal[:] = scal0
                return cc.BRIDGE_DIVERGED
            sa.ub[:], sa.vb[:], sa.ab[:] = u1, v1, a1
            if sens_d.size:
                sens_d[:] = self.obs @ u1
                sens_a[:] = self.obs @ a1
            cc.commit_vehicles(veh, sa, wk, level, it, t1, s1, V1)
        else:
            sa.scal[:] = scal0
            sa.count[cc.STEPS] += 1
            sa.count[cc.ITERATIONS] += it
        return status
