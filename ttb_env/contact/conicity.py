"""Equivalent conicity by the EN 15302 integration (reference) method.

The kinematic motion of a wheelset with rolling-radius difference ``dr(y)`` obeys
``y'' = -dr(y) / (2 e0 r0)`` (``'`` = d/dx). Its first integral is
``(y')^2 = (S(y2) - S(y)) / (e0 r0)`` with ``S(y) = int_0^y dr``, between turning points
``y1 < y2`` where ``S(y1) = S(y2)``. For an amplitude ``y_hat`` the turning points are
``y2 - y1 = 2 y_hat`` (for a symmetric ``dr``, ``y1 = -y_hat``; otherwise the centre of
the oscillation shifts). The wavelength is ``lambda = 2 int_{y1}^{y2} dy / y'`` and

    tan(gamma_e) = e0 r0 (2 pi / lambda)^2,

which is why the result does not depend on ``e0`` or ``r0`` (they cancel); they matter
only for the wavelength itself (:func:`kinematic_wavelength`).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

_GT, _GW = np.polynomial.legendre.leggauss(400)
_THETA = 0.5 * math.pi * _GT          # theta in (-pi/2, pi/2)
_WTHETA = 0.5 * math.pi * _GW


class _PiecewiseLinear:
    """dr(y) linear between samples and its exact integral S(y) from y = 0."""

    def __init__(self, y: np.ndarray, dr: np.ndarray):
        self.y, self.dr = y, dr
        seg = 0.5 * (dr[1:] + dr[:-1]) * np.diff(y)
        cum = np.r_[0.0, np.cumsum(seg)]
        self._cum = cum - self._raw(0.0, cum)

    def _raw(self, yq, cum):
        y, dr = self.y, self.dr
        i = np.clip(np.searchsorted(y, yq, side="right") - 1, 0, y.size - 2)
        h = yq - y[i]
        slope = (dr[i + 1] - dr[i]) / (y[i + 1] - y[i])
        return cum[i] + dr[i] * h + 0.5 * slope * h * h

    def S(self, yq):
        return self._raw(np.asarray(yq, float), self._cum)


def _turning_points(f: _PiecewiseLinear, amplitude: float) -> tuple[float, float] | None:
    lo, hi = f.y[0], f.y[-1]
    a = 2.0 * amplitude
    if a > hi - lo:
        return None
    g = lambda y1: float(f.S(y1) - f.S(y1 + a))  # noqa: E731
    # a root of g on [lo, hi - a]: the oscillation must lie inside the table
    grid = np.linspace(lo, hi - a, 401)
    vals = np.array([g(v) for v in grid])
    sign = np.flatnonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) <= 0)
    if sign.size == 0:
        return None
    # the root nearest the symmetric position -amplitude
    k = sign[np.argmin(np.abs(grid[sign] + amplitude))]
    y1 = grid[k] if vals[k] == 0 else brentq(g, grid[k], grid[k + 1], xtol=1e-15)
    return y1, y1 + a


def equivalent_conicity(y, delta_r, amplitude, *, return_centre: bool = False):
    """Equivalent conicity ``tan(gamma_e)`` for one or several amplitudes.

    Parameters
    ----------
    y : (n,) array, m
        Lateral wheelset displacements, strictly increasing.
    delta_r : (n,) array, m
        Rolling-radius difference ``r_left - r_right`` at ``y``; linear in between.
    amplitude : float or array, m
        Half the peak-to-peak lateral excursion ``y_hat``.
    return_centre : bool
        Also return the centre ``(y1 + y2)/2`` of each oscillation (m).

    Returns
    -------
    float or ndarray
        ``tan(gamma_e)`` (dimensionless). It is NaN where the kinematic oscillation of
        that amplitude does not fit inside ``[y[0], y[-1]]`` (in the asymmetric EN
        15302 cases E5/E6 the centre shifts, so the largest amplitudes leave the table)
        or where ``delta_r`` has no restoring turning point there. An oscillation whose
        turning point lies in a band where ``delta_r = 0`` has zero conicity.
    """
    y = np.asarray(y, float)
    dr = np.asarray(delta_r, float)
    if y.ndim != 1 or y.shape != dr.shape or y.size < 3:
        raise ValueError("y and delta_r must be 1-D arrays of the same length (>= 3)")
    if np.any(np.diff(y) <= 0):
        raise ValueError("y must be strictly increasing")
    amps = np.atleast_1d(np.asarray(amplitude, float))
    if np.any(amps <= 0):
        raise ValueError(f"amplitude must be > 0 m, got {amps[amps <= 0][0]}")
    f = _PiecewiseLinear(y, dr)
    out, centre = np.full(amps.shape, np.nan), np.full(amps.shape, np.nan)
    for i, a in enumerate(amps):
        tp = _turning_points(f, a)
        if tp is None:
            continue
        y1, y2 = tp
        c, h = 0.5 * (y1 + y2), 0.5 * (y2 - y1)
        yy = c + h * np.sin(_THETA)
        energy = f.S(y2) - f.S(yy)
        if np.any(energy <= 0):
            if min(abs(np.interp(y1, y, dr)), abs(np.interp(y2, y, dr))) == 0.0:
                # a turning point in a band of zero rolling-radius difference: nothing
                # restores the wheelset there, the wavelength is infinite and the
                # conicity zero (EN 15302 case E4 at small amplitudes)
                out[i], centre[i] = 0.0, c
            continue
        # lambda / sqrt(e0 r0) = 2 int dy / sqrt(S(y2) - S(y)); dy = h cos(theta) dtheta
        half = float(np.sum(_WTHETA * h * np.cos(_THETA) / np.sqrt(energy)))
        lam = 2.0 * half
        out[i] = (2 * math.pi / lam) ** 2
        centre[i] = c
    res = out if np.ndim(amplitude) else float(out[0])
    if return_centre:
        return res, (centre if np.ndim(amplitude) else float(centre[0]))
    return res


def kinematic_wavelength(conicity: float, e0: float, r0: float) -> float:
    """Klingel's kinematic wavelength ``2 pi sqrt(e0 r0 / tan gamma)`` (m)."""
    if conicity <= 0:
        raise ValueError(f"conicity must be > 0, got {conicity}")
    return 2 * math.pi * math.sqrt(e0 * r0 / conicity)
