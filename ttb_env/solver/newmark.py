"""Newmark time integration of ``M a + C v + K u = F`` with the effective matrix
factorised once (sparse LU for the full order, dense LU for modal systems)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as sla
from numba import njit


class DivergenceError(RuntimeError):
    """The integration produced non-finite or runaway values."""


class Interrupted(KeyboardInterrupt):
    """A coupled run stopped by Ctrl-C. It is still a ``KeyboardInterrupt``, so whoever
    does not ask for it stops as before. ``result`` holds what was computed up to it (a
    partial :class:`~ttb_env.solver.result.TrainResult`, or None), and ``run`` may hold
    its summary (a partial ``TrainRun``)."""

    def __init__(self, result=None):
        super().__init__("interrupted")
        self.result = result
        self.run = None


class WheelsetOffTable(DivergenceError):
    """A wheelset left the lateral range of the contact table (flange climbing): the
    coupled simulation records a derailment and stops there."""

    def __init__(self, message: str, time_s: float, wheelset: int):
        super().__init__(message)
        self.time_s = time_s
        self.wheelset = wheelset


@njit(cache=True)
def history_vectors(u, v, a, dt, gamma, beta, x_m, x_c):
    """The state's part of the effective load is ``M x_m + C x_c``: fill ``x_m``, ``x_c``
    (shared by :class:`Newmark` and the compiled coupled step)."""
    c0 = 1.0 / (beta * dt * dt)
    c1 = gamma / (beta * dt)
    for i in range(u.size):
        x_m[i] = c0 * u[i] + v[i] / (beta * dt) + (0.5 / beta - 1.0) * a[i]
        x_c[i] = c1 * u[i] + (gamma / beta - 1.0) * v[i] + dt * (0.5 * gamma / beta - 1.0) * a[i]


@njit(cache=True)
def newmark_rates(u, v, a, u1, dt, gamma, beta, v1, a1):
    """Velocity ``v1`` and acceleration ``a1`` at ``t + dt`` for the displacement ``u1``
    (shared by :class:`Newmark` and the compiled coupled step)."""
    c0 = 1.0 / (beta * dt * dt)
    for i in range(u.size):
        a1[i] = c0 * (u1[i] - u[i]) - v[i] / (beta * dt) - (0.5 / beta - 1.0) * a[i]
        v1[i] = v[i] + dt * ((1.0 - gamma) * a[i] + gamma * a1[i])


@dataclass
class NewmarkState:
    """Mutable state: time (s) and generalised displacement, velocity, acceleration."""

    t: float
    u: np.ndarray
    v: np.ndarray
    a: np.ndarray

    @classmethod
    def at_rest(cls, n: int, t: float = 0.0) -> "NewmarkState":
        z = np.zeros(n)
        return cls(t, z.copy(), z.copy(), z.copy())


def effective_matrix(M, C, K, dt: float, gamma: float = 0.5, beta: float = 0.25):
    """Newmark's effective stiffness ``K + C gamma/(beta dt) + M/(beta dt^2)``."""
    return K + C * gamma / (beta * dt) + M / (beta * dt**2)


class Newmark:
    """Implicit Newmark integrator for a fixed time step (average acceleration by
    default: ``gamma = 1/2``, ``beta = 1/4``, unconditionally stable, no numerical
    damping).

    Parameters
    ----------
    M, C, K : sparse matrix or ndarray
        System matrices in any consistent units (SI here).
    dt : float, s
        Time step.
    """

    def __init__(self, M, C, K, dt: float, gamma: float = 0.5, beta: float = 0.25):
        if dt <= 0:
            raise ValueError(f"dt = {dt}: must be > 0")
        self.dt, self.gamma, self.beta = float(dt), float(gamma), float(beta)
        self.M, self.C, self.K = M, C, K
        self.sparse = sp.issparse(K)
        self._c0 = 1.0 / (beta * dt**2)
        self._c1 = gamma / (beta * dt)
        keff = effective_matrix(M, C, K, dt, gamma, beta)
        if self.sparse:
            self._lu = sla.splu(sp.csc_matrix(keff))
            self._solve = self._lu.solve
        else:
            # modal systems are small and dense: one matrix-vector product per solve
            # (coupled solvers call it every iteration)
            inv = la.inv(np.asarray(keff), check_finite=False)
            self._solve = inv.__matmul__

    def initial_acceleration(self, state: NewmarkState, f0: np.ndarray) -> None:
        """Set ``a = M^-1 (f0 - C v - K u)`` (skipped when the right side is zero, which
        also covers singular lumped mass matrices starting at rest)."""
        r = f0 - self.C @ state.v - self.K @ state.u
        if np.any(r):
            state.a = (sla.spsolve(sp.csc_matrix(self.M), r) if self.sparse
                       else np.linalg.solve(self.M, r))

    def history(self, state: NewmarkState) -> np.ndarray:
        """The part of the effective load that comes from ``state`` (independent of the
        load at ``t + dt``; coupled solvers form it once per step)."""
        x_m, x_c = np.empty_like(state.u), np.empty_like(state.u)
        history_vectors(state.u, state.v, state.a, self.dt, self.gamma, self.beta, x_m, x_c)
        return self.M @ x_m + self.C @ x_c

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """``K_eff^-1 rhs`` (one or several right-hand sides)."""
        return self._solve(rhs)

    def rates(self, state: NewmarkState, u1: np.ndarray):
        """``(v, a)`` at ``t + dt`` for the displacement ``u1``."""
        v1, a1 = np.empty_like(u1), np.empty_like(u1)
        newmark_rates(state.u, state.v, state.a, u1, self.dt, self.gamma, self.beta, v1, a1)
        return v1, a1

    def trial(self, state: NewmarkState, f_next: np.ndarray, history: np.ndarray | None = None):
        """``(u, v, a)`` at ``t + dt`` under load ``f_next``, leaving ``state`` as it is
        (coupled solvers iterate on the load before committing); ``history``: the
        state's :meth:`history`, if already formed."""
        dt = self.dt
        rhs = f_next + (self.history(state) if history is None else history)
        u1 = self._solve(rhs)
        v1, a1 = self.rates(state, np.ascontiguousarray(u1, float))
        if not (np.isfinite(u1).all() and np.isfinite(v1).all()):
            raise DivergenceError(
                f"integration diverged at t = {state.t + dt:.6g} s (non-finite response); "
                f"reduce solver.dt_s (now {dt:g} s) or check the model for mechanisms")
        return u1, v1, a1

    def step(self, state: NewmarkState, f_next: np.ndarray) -> None:
        """Advance ``state`` by one step in place, with load ``f_next`` at ``t + dt``."""
        state.u, state.v, state.a = self.trial(state, f_next)
        state.t += self.dt
