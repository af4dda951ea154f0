"""Hertzian normal contact, exact via complete elliptic integrals.

Undeformed gap ``h = A x^2 + B y^2`` (``x`` rolling direction, ``A``, ``B`` > 0 in
1/m). With ``rho = 2/(A+B)``, ``g = min(a,b)/max(a,b)`` and ``k^2 = 1 - g^2``, the axis
ratio solves ``min(A,B)/max(A,B) = g^2 D(k)/B(k)`` (Fukushima's integrals
``B = (E - g^2 K)/k^2``, ``D = (K - E)/k^2``), and

    c = sqrt(ab) = [3 N rho E(k) / (4 pi E* sqrt(g))]^(1/3),
    delta = 2 c^2 g K(k) / (rho E(k)),

so ``N = C_H delta^1.5``. The longer semi-axis lies along the smaller curvature.
``E* = E / (2 (1 - nu^2))`` for two bodies of the same material.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq
from scipy.special import ellipe, ellipk


def effective_modulus(E: float = 2.1e11, nu: float = 0.28) -> float:
    """``E*`` (Pa) of two bodies of the same material."""
    return E / (2.0 * (1.0 - nu**2))


def _ratio(m: float) -> float:
    """g^2 D/B as a function of m = k^2 (decreasing from 1 at m = 0 to 0 at m -> 1)."""
    if m < 1e-12:
        return 1.0
    K, E = ellipk(m), ellipe(m)
    g2 = 1.0 - m
    return g2 * (K - E) / (E - g2 * K)


@dataclass(frozen=True)
class HertzPatch:
    """Hertz solution for fixed curvatures: ``N = C_H delta^1.5``; semi-axes
    ``a = a_coef N^(1/3)`` (rolling direction) and ``b = b_coef N^(1/3)``."""

    C_H: float
    a_coef: float
    b_coef: float

    def semi_axes(self, N: float) -> tuple[float, float]:
        c = max(N, 0.0) ** (1.0 / 3.0)
        return self.a_coef * c, self.b_coef * c

    def force(self, delta: float) -> float:
        """Normal force (N) at normal approach ``delta`` (m); zero in separation."""
        return self.C_H * delta**1.5 if delta > 0 else 0.0


def hertz(A: float, B: float, E_star: float) -> HertzPatch:
    """Hertz constants for relative curvatures ``A`` (rolling) and ``B`` (lateral), 1/m."""
    if A <= 0 or B <= 0 or E_star <= 0:
        raise ValueError(f"Hertz needs A > 0, B > 0 and E* > 0 (got A={A}, B={B}, E*={E_star})")
    target = min(A, B) / max(A, B)
    if target > 1 - 1e-12:
        m = 0.0
    else:
        m = brentq(lambda mm: _ratio(mm) - target, 1e-14, 1 - 1e-15, xtol=1e-15, rtol=1e-14)
    g = math.sqrt(1.0 - m)
    K, E = (math.pi / 2, math.pi / 2) if m == 0 else (float(ellipk(m)), float(ellipe(m)))
    rho = 2.0 / (A + B)
    c_coef = (3.0 * rho * E / (4.0 * math.pi * E_star * math.sqrt(g))) ** (1.0 / 3.0)
    # delta = 2 c^2 g K/(rho E) with c = c_coef N^(1/3)  =>  N = C_H delta^1.5
    C_H = (rho * E / (2.0 * c_coef**2 * g * K)) ** 1.5
    long_, short = c_coef / math.sqrt(g), c_coef * math.sqrt(g)
    a_coef, b_coef = (long_, short) if A <= B else (short, long_)
    return HertzPatch(C_H, a_coef, b_coef)


def max_pressure(N: float, a: float, b: float) -> float:
    """Peak Hertz pressure ``3 N / (2 pi a b)`` (Pa)."""
    return 3.0 * N / (2.0 * math.pi * a * b)

