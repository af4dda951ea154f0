"""Rayleigh damping ``C = alpha M + beta K``."""
from __future__ import annotations

import math


def rayleigh_from_frequencies(f1_hz: float, f2_hz: float, zeta1: float,
                              zeta2: float) -> tuple[float, float]:
    """Coefficients (alpha 1/s, beta s) that give damping ratio ``zeta1`` at ``f1_hz``
    and ``zeta2`` at ``f2_hz``, from ``zeta(w) = alpha/(2 w) + beta w/2``."""
    if not (0 < f1_hz < f2_hz):
        raise ValueError(f"need 0 < f1_hz < f2_hz, got f1_hz={f1_hz}, f2_hz={f2_hz}")
    w1, w2 = 2 * math.pi * f1_hz, 2 * math.pi * f2_hz
    den = w2**2 - w1**2
    alpha = 2 * w1 * w2 * (zeta1 * w2 - zeta2 * w1) / den
    beta = 2 * (zeta2 * w2 - zeta1 * w1) / den
    return alpha, beta


def rayleigh_ratio(alpha: float, beta: float, f_hz: float) -> float:
    """Damping ratio of the Rayleigh law at frequency ``f_hz``."""
    w = 2 * math.pi * f_hz
    return alpha / (2 * w) + beta * w / 2


def rayleigh_coefficients(spec) -> tuple[float, float]:
    """(alpha 1/s, beta s) of a ``[bridge.damping]`` table (given directly, or from two
    frequencies and damping ratios)."""
    if spec.mode == "coefficients":
        return spec.alpha_1_s, spec.beta_s
    return rayleigh_from_frequencies(spec.f1_hz, spec.f2_hz, spec.zeta1, spec.zeta2)
