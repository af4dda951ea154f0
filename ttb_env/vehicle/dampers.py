"""Hydraulic dampers as components: a dashpot with a piecewise-linear force-velocity law
(blow-off) in series with the stiffness of its joints and oil (a Maxwell element).

A yaw (anti-hunting) damper or a secondary lateral damper is mounted between car body
and bogie frame at its own lateral arm and height. Its elongation ``Delta`` (m) is the
relative displacement of its two ends along its axis; the series spring ``k_s`` and the
dashpot share the force::

    F = k_s (Delta - u_d),      F = f(u_d')

with ``u_d`` the dashpot's own stroke, an internal state. ``f`` is odd and
piecewise linear through ``(0, 0)`` and the knots ``(v_k, F_k)``, continuing with
``end_slope`` beyond the last knot (0: the force stays at its last value). Below the
first knot it is the low-velocity slope ``c_0 = F_0 / v_0``, the value the linear
stability analysis takes. An infinite ``k_s`` is the pure dashpot ``F = f(Delta')``.

The coupled step integrates the internal state with the trapezoidal rule, implicit
(:func:`maxwell_step`): over a step ``dt`` with the dashpot velocity ``w`` (``u_d' = w``),

    u_d1 = u_d0 + dt (w0 + w1) / 2,       f(w1) + (k_s dt / 2) w1 = k_s (Delta1 - u_d0 - dt w0 / 2),

whose left side increases strictly with ``w1``, so the step has one solution even where
``f`` is flat (blow-off at a constant force); it is found exactly, segment by segment.
With a series spring the step has one mode, the element's relaxation, ``F1 / F0 =
(1 - a) / (1 + a)`` at a held elongation with ``a = k_s dt / (2 c)`` on the law's
segment: no alternating mode while ``a < 1`` (0.002-0.35 on the bundled dampers'
segments at 1 ms, the largest on CRH2's lateral dampers' second slope; on a flat segment
the force is held). A pure dashpot (infinite ``k_s``, ``a`` infinite) takes the
trapezoidal velocity, whose alternating mode a step change of the elongation leaves
undamped (the vehicles' Newmark, gamma 0.6, damps it): give a damper its series
stiffness, as every bundled one has, or a rotational dashpot as ``yaw_damping``. The
coupling iteration's tangent takes each damper at rest (:func:`tangent_at_rest`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

MAX_KNOTS = 4
"""Knots of a force-velocity law (after the origin) the compiled step holds."""
N_PAR = 3 + 2 * MAX_KNOTS
"""Compiled parameters of one damper: k_s, n_knots, end slope, v_1..v_n, F_1..F_n."""


@dataclass(frozen=True)
class HydraulicDamper:
    """One kind of hydraulic damper of a bogie (all of a kind alike).

    Attributes
    ----------
    velocity_m_s, force_N : tuple of float
        Knots of the force-velocity law after the origin, increasing (m/s, N).
    end_slope_Ns_m : float
        Slope beyond the last knot (N s/m; 0: the force holds its last value).
    series_stiffness_N_m : float
        Stiffness in series (joints, oil), N/m; ``math.inf`` for a pure dashpot.
    axis : str
        ``"x"``: longitudinal, a yaw damper at ``+-half_span_m`` (one each side per
        ``per_bogie / 2``); ``"y"``: lateral, a secondary lateral damper at the bogie
        centre.
    per_bogie : int
        Dampers of this kind per bogie (even for ``"x"``: half on each side).
    half_span_m : float
        Lateral distance of a yaw damper from the centre line (m).
    height_m : float
        Height of its axis above the rail (m).
    source : str
    """

    velocity_m_s: tuple[float, ...]
    force_N: tuple[float, ...]
    end_slope_Ns_m: float
    series_stiffness_N_m: float
    axis: str
    per_bogie: int
    half_span_m: float = 0.0
    height_m: float = 0.0
    source: str = ""

    def __post_init__(self):
        v, f = np.asarray(self.velocity_m_s, float), np.asarray(self.force_N, float)
        if not 1 <= v.size <= MAX_KNOTS or v.shape != f.shape:
            raise ValueError(f"HydraulicDamper: 1 to {MAX_KNOTS} knots of velocity and force "
                             f"of equal length, got {v.size} and {f.size}")
        if v[0] <= 0 or np.any(np.diff(v) <= 0) or f[0] <= 0 or np.any(np.diff(f) < 0):
            raise ValueError("HydraulicDamper: knot velocities must increase from > 0 m/s and "
                             "forces be > 0 N and not decrease")
        if not self.end_slope_Ns_m >= 0:
            raise ValueError(f"HydraulicDamper.end_slope_Ns_m = {self.end_slope_Ns_m}: must "
                             "be >= 0 N s/m")
        if not self.series_stiffness_N_m > 0:
            raise ValueError(f"HydraulicDamper.series_stiffness_N_m = "
                             f"{self.series_stiffness_N_m}: must be > 0 N/m (inf: a dashpot)")
        if self.axis not in ("x", "y"):
            raise ValueError(f"HydraulicDamper.axis = {self.axis!r}: must be 'x' or 'y'")
        if self.per_bogie < 1 or (self.axis == "x" and self.per_bogie % 2):
            raise ValueError(f"HydraulicDamper.per_bogie = {self.per_bogie}: >= 1, even for "
                             "a yaw damper (half on each side)")
        if self.axis == "x" and not self.half_span_m > 0:
            raise ValueError("HydraulicDamper.half_span_m: a yaw damper needs a lateral arm "
                             "> 0 m")

    @property
    def low_velocity_slope_Ns_m(self) -> float:
        """``c_0``: the slope below the first knot (N s/m)."""
        return self.force_N[0] / self.velocity_m_s[0]

    def packed(self, count: int = 1) -> np.ndarray:
        """The law and the series stiffness as the compiled step reads them
        (:data:`N_PAR` values), of ``count`` such dampers on one elongation (``count``
        times the forces, slopes and stiffness)."""
        out = np.zeros(N_PAR)
        n = len(self.velocity_m_s)
        out[0] = count * self.series_stiffness_N_m
        out[1] = n
        out[2] = count * self.end_slope_Ns_m
        out[3:3 + n] = self.velocity_m_s
        out[3 + MAX_KNOTS:3 + MAX_KNOTS + n] = count * np.asarray(self.force_N, float)
        return out

    def force(self, velocity_m_s) -> np.ndarray:
        """``f(v)``: the dashpot's force (N) at ``velocity_m_s`` (m/s)."""
        p = self.packed()
        return np.vectorize(lambda v: law_force(p, v)[0], otypes=[float])(velocity_m_s)

    def complex_stiffness(self, omega_rad_s) -> np.ndarray:
        """``k* = k_s c_0 i w / (k_s + c_0 i w)`` (N/m) of the element linearised at its
        low-velocity slope; ``c_0 i w`` for a dashpot."""
        iw = 1j * np.asarray(omega_rad_s, float)
        c = self.low_velocity_slope_Ns_m
        if math.isinf(self.series_stiffness_N_m):
            return c * iw
        k = self.series_stiffness_N_m
        return k * c * iw / (k + c * iw)


@njit(cache=True)
def law_force(p, v):
    """``(f(v), f'(v))`` of the packed law ``p`` (odd in ``v``)."""
    n = int(p[1])
    a = abs(v)
    v_prev, f_prev = 0.0, 0.0
    for i in range(n):
        vk, fk = p[3 + i], p[3 + MAX_KNOTS + i]
        if a <= vk:
            slope = (fk - f_prev) / (vk - v_prev)
            f = f_prev + slope * (a - v_prev)
            return (f if v >= 0.0 else -f), slope
        v_prev, f_prev = vk, fk
    f = f_prev + p[2] * (a - v_prev)
    return (f if v >= 0.0 else -f), p[2]


@njit(cache=True)
def _solve_velocity(p, a, R):
    """``w`` with ``f(w) + a w = R`` (``a >= 0``, strictly increasing left side), and
    ``f'(w)``."""
    n = int(p[1])
    r = abs(R)
    v_prev, g_prev, f_prev = 0.0, 0.0, 0.0
    for i in range(n):
        vk, fk = p[3 + i], p[3 + MAX_KNOTS + i]
        gk = fk + a * vk
        if r <= gk:
            slope = (fk - f_prev) / (vk - v_prev)
            w = v_prev + (r - g_prev) / (slope + a)
            return (w if R >= 0.0 else -w), slope
        v_prev, g_prev, f_prev = vk, gk, fk
    w = v_prev + (r - g_prev) / (p[2] + a)
    return (w if R >= 0.0 else -w), p[2]


@njit(cache=True)
def low_velocity_slope(p):
    """``c_0`` (N s/m) of the packed law ``p``: its slope below the first knot."""
    return p[3 + MAX_KNOTS] / p[3]


@njit(cache=True)
def tangent_at_rest(p, dt):
    """``dF1/ddelta1`` of :func:`maxwell_step` at rest (N/m): ``k_s c_0 / (c_0 + k_s dt/2)``,
    ``2 c_0 / dt`` for a dashpot; the coupling iteration's tangent of the damper's row."""
    c0 = low_velocity_slope(p)
    ks = p[0]
    if math.isinf(ks):
        return 2.0 * c0 / dt
    return ks * c0 / (c0 + 0.5 * ks * dt)


@njit(cache=True)
def maxwell_step(p, dt, delta1, ud0, w0):
    """One trapezoidal step of the element (module docstring) to elongation ``delta1``
    (m) from the stroke ``ud0`` (m) and dashpot velocity ``w0`` (m/s) at the step's
    start. Returns ``(F1, dF1/ddelta1, ud1, w1)``."""
    ks = p[0]
    if math.isinf(ks):
        # the pure dashpot: the stroke is the elongation
        w1 = 2.0 * (delta1 - ud0) / dt - w0
        f1, slope = law_force(p, w1)
        return f1, 2.0 * slope / dt, delta1, w1
    a = 0.5 * ks * dt
    w1, slope = _solve_velocity(p, a, ks * (delta1 - ud0 - 0.5 * dt * w0))
    ud1 = ud0 + 0.5 * dt * (w0 + w1)
    return ks * (delta1 - ud1), ks * slope / (slope + a), ud1, w1
