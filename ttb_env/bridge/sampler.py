"""Vectorised evaluation of points on the deck (rail positions under moving wheels).

For ``k`` points at deck positions ``x`` with rigid offsets ``r`` (m), :meth:`sample`
returns the coefficients ``coef`` (k, 3, 12) and the free-dof indices ``idx`` (k, 12)
such that the translation ``(ux, uy, uz)`` of point ``i`` is
``coef[i] @ u[idx[i]]`` (fixed dofs carry index 0 and a zero coefficient). The beam's
Hermite shape functions and the element rotations are those of
:meth:`FrameModel.element_point_matrix`, vectorised; the transpose distributes forces.
"""
from __future__ import annotations

import numpy as np

from .builders import DECK
from .model import FrameModel


class DeckSampler:
    def __init__(self, fe: FrameModel, line: str = DECK):
        elems = np.array(fe.lines[line])
        xi = fe.coords[[fe.beams[e].i for e in elems], 0]
        order = np.argsort(xi)
        self.elems = elems[order]
        self.x0 = xi[order]
        self.L = fe.element_length[self.elems]
        self.x_end = float(self.x0[-1] + self.L[-1])
        dofs = np.array([fe.element_dofs_global(fe.beams[e]) for e in self.elems])
        fi = fe.global_to_free[dofs]
        self.mask = fi >= 0
        self.idx = np.where(self.mask, fi, 0)
        # the interpolation is a cubic in s = x/L: N(s) = sum_m s^m N_m (local, 6 x 12).
        # Per element and power, the global translation of the deck axis and the global
        # rotation, so that a point at offset r moves by sum_m s^m (U_m - [r]x Th_m) u_e
        T = np.array([fe._T[e] for e in self.elems])                 # (ne, 12, 12)
        R = np.array([fe.element_axes(e) for e in self.elems])        # (ne, 3, 3)
        Nm = self._monomials(self.L)                                  # (ne, 4, 6, 12)
        local = Nm @ T[:, None]                                       # (ne, 4, 6, 12)
        Rt = np.transpose(R, (0, 2, 1))[:, None]
        self._U = Rt @ local[:, :, :3]                                # (ne, 4, 3, 12)
        self._Th = Rt @ local[:, :, 3:]

    @staticmethod
    def _monomials(L: np.ndarray) -> np.ndarray:
        """(ne, 4, 6, 12): the coefficients of 1, s, s^2, s^3 in the local beam
        interpolation (u, theta from the 12 element dofs; Hermite cubics for bending,
        linear for axial and twist)."""
        one = np.ones_like(L)
        a1, a2 = [one, -one, 0 * L, 0 * L], [0 * L, one, 0 * L, 0 * L]
        n1, n2 = [one, 0 * L, -3 * one, 2 * one], [0 * L, L, -2 * L, L]
        n3, n4 = [0 * L, 0 * L, 3 * one, -2 * one], [0 * L, 0 * L, -L, L]
        d1, d2 = [0 * L, -6 / L, 6 / L, 0 * L], [one, -4 * one, 3 * one, 0 * L]
        d3, d4 = [0 * L, 6 / L, -6 / L, 0 * L], [0 * L, -2 * one, 3 * one, 0 * L]
        N = np.zeros((L.size, 4, 6, 12))
        for m in range(4):
            N[:, m, 0, 0], N[:, m, 0, 6] = a1[m], a2[m]
            N[:, m, 3, 3], N[:, m, 3, 9] = a1[m], a2[m]
            N[:, m, 1, 1], N[:, m, 1, 5], N[:, m, 1, 7], N[:, m, 1, 11] = n1[m], n2[m], n3[m], n4[m]
            N[:, m, 5, 1], N[:, m, 5, 5], N[:, m, 5, 7], N[:, m, 5, 11] = d1[m], d2[m], d3[m], d4[m]
            N[:, m, 2, 2], N[:, m, 2, 4], N[:, m, 2, 8], N[:, m, 2, 10] = n1[m], -n2[m], n3[m], -n4[m]
            N[:, m, 4, 2], N[:, m, 4, 4], N[:, m, 4, 8], N[:, m, 4, 10] = -d1[m], d2[m], -d3[m], d4[m]
        return N

    def on_deck(self, x: np.ndarray) -> np.ndarray:
        return (x >= self.x0[0]) & (x <= self.x_end)

    def sample(self, x: np.ndarray, offsets: np.ndarray, slope: bool = False):
        """``(coef, idx)`` for points at ``x`` (k,) clipped to the deck, offsets (k, 3);
        with ``slope`` also the x-derivative of ``coef`` (exact, from the shape
        functions): ``(coef, dcoef, idx)``."""
        x = np.clip(np.asarray(x, float), self.x0[0], self.x_end)
        e = np.clip(np.searchsorted(self.x0, x, side="right") - 1, 0, self.x0.size - 1)
        L = self.L[e]
        s = np.clip((x - self.x0[e]) / L, 0.0, 1.0)
        zero, one = np.zeros_like(s), np.ones_like(s)
        powers = [np.stack([one, s, s * s, s**3], axis=1)]
        if slope:
            powers.append(np.stack([zero, one, 2 * s, 3 * s * s], axis=1) / L[:, None])
        r = np.asarray(offsets, float)
        off = np.zeros((x.size, 3, 3))                                # [r]x
        off[:, 0, 1], off[:, 0, 2] = -r[:, 2], r[:, 1]
        off[:, 1, 0], off[:, 1, 2] = r[:, 2], -r[:, 0]
        off[:, 2, 0], off[:, 2, 1] = -r[:, 1], r[:, 0]
        mask = self.mask[e][:, None, :]
        out = []
        for pw in powers:
            trans = np.einsum("km,kmij->kij", pw, self._U[e])
            rot = np.einsum("km,kmij->kij", pw, self._Th[e])
            out.append((trans - off @ rot) * mask)                  # u + theta x r
        return (*out, self.idx[e])
