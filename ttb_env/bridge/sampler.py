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
        # global (u, theta) of the 2 nodes -> local 12 dofs, and local -> global rotation
        self.T = np.array([fe._T[e] for e in self.elems])            # (ne, 12, 12)
        self.R = np.array([fe.element_axes(e) for e in self.elems])   # (ne, 3, 3)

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
        N = self._shape(s, L, 0)
        out = [self._global(N, e, offsets)]
        if slope:
            out.append(self._global(self._shape(s, L, 1), e, offsets))
        return (*out, self.idx[e])

    @staticmethod
    def _shape(s: np.ndarray, L: np.ndarray, order: int) -> np.ndarray:
        """(k, 6, 12) local beam interpolation (u, theta from the 12 element dofs) at
        s = x/L, or its x-derivative (``order = 1``)."""
        k = s.size
        if order == 0:
            a1, a2 = 1 - s, s
            n1, n2 = 1 - 3 * s**2 + 2 * s**3, L * (s - 2 * s**2 + s**3)
            n3, n4 = 3 * s**2 - 2 * s**3, L * (-s**2 + s**3)
            d1, d2 = (-6 * s + 6 * s**2) / L, 1 - 4 * s + 3 * s**2
            d3, d4 = (6 * s - 6 * s**2) / L, -2 * s + 3 * s**2
        else:
            a1, a2 = -1 / L, 1 / L
            n1, n2 = (-6 * s + 6 * s**2) / L, 1 - 4 * s + 3 * s**2
            n3, n4 = (6 * s - 6 * s**2) / L, -2 * s + 3 * s**2
            d1, d2 = (-6 + 12 * s) / L**2, (-4 + 6 * s) / L
            d3, d4 = (6 - 12 * s) / L**2, (-2 + 6 * s) / L
        N = np.zeros((k, 6, 12))
        N[:, 0, 0], N[:, 0, 6] = a1, a2
        N[:, 3, 3], N[:, 3, 9] = a1, a2
        N[:, 1, 1], N[:, 1, 5], N[:, 1, 7], N[:, 1, 11] = n1, n2, n3, n4
        N[:, 5, 1], N[:, 5, 5], N[:, 5, 7], N[:, 5, 11] = d1, d2, d3, d4
        N[:, 2, 2], N[:, 2, 4], N[:, 2, 8], N[:, 2, 10] = n1, -n2, n3, -n4
        N[:, 4, 2], N[:, 4, 4], N[:, 4, 8], N[:, 4, 10] = -d1, d2, -d3, d4
        return N

    def _global(self, N: np.ndarray, e: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """(k, 3, 12) global translation of the offset points from local interpolation N."""
        k = N.shape[0]
        local = N @ self.T[e]                                         # (k, 6, 12)
        Rt = np.transpose(self.R[e], (0, 2, 1))
        trans = Rt @ local[:, :3]                                     # global u
        rot = Rt @ local[:, 3:]                                       # global theta
        r = np.asarray(offsets, float)
        off = np.zeros((k, 3, 3))
        off[:, 0, 1], off[:, 0, 2] = -r[:, 2], r[:, 1]
        off[:, 1, 0], off[:, 1, 2] = r[:, 2], -r[:, 0]
        off[:, 2, 0], off[:, 2, 1] = -r[:, 1], r[:, 0]
        coef = trans - off @ rot                                      # u + theta x r
        return coef * self.mask[e][:, None, :]
