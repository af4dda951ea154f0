"""Hydraulic dampers (Maxwell element with a piecewise-linear law) against closed forms."""
import math

import numpy as np
import pytest

from ttb_env.vehicle.dampers import HydraulicDamper, law_force, maxwell_step

# Hindawi MPE 2019/7163732, Table 2: 300 kN s/m up to 3 kN (0.01 m/s), then 20 kN s/m,
# series stiffness 10 MN/m
MPE = dict(velocity_m_s=(0.01,), force_N=(3000.0,), end_slope_Ns_m=20e3, axis="x",
           per_bogie=2, half_span_m=1.35, height_m=0.8)


def _drive(p, X, omega, dt, n_cycles, w0):
    """The element under ``Delta = X sin(omega t)``; (t, Delta, F) of the last cycle."""
    n = int(round(2 * math.pi / omega / dt))
    t = np.arange(n_cycles * n + 1) * dt
    delta = X * np.sin(omega * t)
    F = np.zeros_like(t)
    ud, w = 0.0, w0
    for i in range(1, t.size):
        F[i], _, ud, w = maxwell_step(p, dt, delta[i], ud, w)
    return t[-n - 1:], delta[-n - 1:], F[-n - 1:]


def test_maxwell_complex_stiffness_matches_its_closed_form():
    # a linear law (one slope) in series with k_s: the steady harmonic force is
    # Im(k* X e^{i w t}) under X sin(w t), k* = k c i w / (k + c i w); at w = k / c it is
    # half spring, half dashpot. Trapezoidal rule, 2000 steps a cycle: O((w dt)^2) = 1e-5
    c, k = 300e3, 10e6
    d = HydraulicDamper(velocity_m_s=(0.01,), force_N=(c * 0.01,), end_slope_Ns_m=c,
                        series_stiffness_N_m=k, axis="x", per_bogie=2, half_span_m=1.35)
    for omega in (0.3 * k / c, k / c, 3.0 * k / c):
        X = 1e-4
        dt = 2 * math.pi / omega / 2000
        t, delta, F = _drive(d.packed(), X, omega, dt, 12, 0.0)
        ks = d.complex_stiffness(omega)
        want = np.imag(ks * X * np.exp(1j * omega * t))
        assert np.max(np.abs(F - want)) < 1e-4 * abs(ks) * X
        # energy per cycle: pi X^2 Im(k*)
        E = np.sum(0.5 * (F[1:] + F[:-1]) * np.diff(delta))
        assert E == pytest.approx(math.pi * X**2 * ks.imag, rel=1e-4)


def _bilinear_energy(c1, v0, c2, V, omega):
    """Energy per cycle (J) of ``f(v) = c1 v`` up to ``v0`` then ``c1 v0 + c2 (v - v0)``
    under ``v = V cos(w t)``, ``V > v0``: ``(4/w) int_0^(pi/2) f(V cos th) V cos th dth``,
    split at ``th0 = acos(v0/V)``."""
    th0 = math.acos(v0 / V)
    outer = c1 * V**2 * ((math.pi / 2 - th0) / 2 - math.sin(2 * th0) / 4)
    inner = ((c1 * v0 - c2 * v0) * V * math.sin(th0)
             + c2 * V**2 * (th0 / 2 + math.sin(2 * th0) / 4))
    return 4.0 / omega * (outer + inner)


@pytest.mark.parametrize("V", [0.005, 0.02, 0.1])
def test_energy_per_cycle_of_the_bilinear_law(V):
    # the MPE 2019 yaw-damper law as a pure dashpot under a harmonic stroke: the energy
    # it takes per cycle against the closed form; below the blow-off velocity it is
    # linear (pi c X^2 w). The trapezoidal velocity is exact for a harmonic stroke up
    # to O((w dt)^2); 4000 steps a cycle: 1e-6, the knot's kink adds O(dt): 1e-4
    d = HydraulicDamper(series_stiffness_N_m=math.inf, **MPE)
    omega = 2 * math.pi * 3.0
    X = V / omega
    t, delta, F = _drive(d.packed(), X, omega, 2 * math.pi / omega / 4000, 3, V)
    E = np.sum(0.5 * (F[1:] + F[:-1]) * np.diff(delta))
    want = (_bilinear_energy(300e3, 0.01, 20e3, V, omega) if V > 0.01
            else math.pi * 300e3 * X**2 * omega)
    assert E == pytest.approx(want, rel=1e-4)


def test_infinite_series_stiffness_recovers_the_dashpot():
    # k_s -> inf: the Maxwell element's force history tends to the dashpot's (the series
    # spring's share F/k_s of the stroke is 1e-7 of it at k_s = 1e12 N/m)
    stiff = HydraulicDamper(series_stiffness_N_m=1e12, **MPE)
    dash = HydraulicDamper(series_stiffness_N_m=math.inf, **MPE)
    omega, X = 2 * math.pi * 2.0, 0.004
    dt = 1e-4
    _, _, F1 = _drive(stiff.packed(), X, omega, dt, 2, X * omega)
    _, _, F2 = _drive(dash.packed(), X, omega, dt, 2, X * omega)
    assert np.max(np.abs(F1 - F2)) < 1e-3 * np.max(np.abs(F2))
    # and the law itself: odd, the blow-off knot, the slopes
    p = dash.packed()
    assert law_force(p, 0.005) == pytest.approx((1500.0, 300e3))
    assert law_force(p, -0.02) == pytest.approx((-3200.0, 20e3))
    assert dash.complex_stiffness(10.0) == pytest.approx(300e3 * 10j)


def test_a_flat_blow_off_holds_its_force():
    # Zhai's speed-raised passenger car yaw damper: 25.75 kN from 0.2 m/s, flat beyond;
    # the implicit step stays defined where f has no inverse
    d = HydraulicDamper(velocity_m_s=(0.01, 0.03, 0.2), force_N=(13.2e3, 20.5e3, 25.75e3),
                        end_slope_Ns_m=0.0, series_stiffness_N_m=4e6, axis="x", per_bogie=2,
                        half_span_m=1.3)
    F, dF, ud, w = maxwell_step(d.packed(), 1e-3, 0.05, 0.0, 0.0)
    assert F == pytest.approx(25.75e3) and dF == 0.0 and w > 0.2
    assert ud == pytest.approx(0.05 - F / 4e6)


@pytest.mark.parametrize("bad, match", [
    (dict(velocity_m_s=(0.0,)), "increase"), (dict(force_N=(3000.0, 1.0)), "equal length"),
    (dict(series_stiffness_N_m=0.0), "series_stiffness"), (dict(axis="z"), "axis"),
    (dict(per_bogie=3), "per_bogie"), (dict(end_slope_Ns_m=-1.0), "end_slope"),
])
def test_bad_dampers_are_refused_naming_the_field(bad, match):
    kw = {**MPE, "series_stiffness_N_m": 10e6, **bad}
    with pytest.raises(ValueError, match=match):
        HydraulicDamper(**kw)
