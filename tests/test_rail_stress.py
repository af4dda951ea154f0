"""The rail stress check (``ttb_env.safety.rail_stress``): its constants against case E's
published values and its Winkler rail moment against a finite-difference rail."""
from __future__ import annotations

import numpy as np
import pytest

from ttb_env.safety.rail_stress import (RAILS, allowable_MPa, rail_deflection_under_wheels,
                                        rail_moment_under_wheels,
                                        rail_stress_check, rail_temperature_change,
                                        winkler_beta)
from ttb_env.track.interaction import braking_from_train
from ttb_env.vehicle import build_train


def test_case_e_constants():
    # case E: E = 2.1e11 Pa, alpha = 1.18e-5 1/degC -> 2.478 MPa per degC; U75V's
    # allowable 472 / 1.3 = 363 MPa; rail 63 / -1.8 degC about a locking 31 degC
    assert RAILS["CHN60"].thermal_MPa_per_degC == pytest.approx(2.478, abs=5e-4)
    assert allowable_MPa("U75V") == pytest.approx(363.1, abs=0.05)
    assert allowable_MPa("U71Mn") == pytest.approx(457 / 1.3)
    assert rail_temperature_change(63.0, -1.8, 31.0) == pytest.approx(32.8)
    with pytest.raises(ValueError, match="rail grade"):
        allowable_MPa("S355")
    with pytest.raises(ValueError, match="locking temperature"):
        rail_temperature_change(63.0, -1.8, 70.0)


def _fd_rail_moments(x_loads, P, EI, k, L=60.0, h=0.002):
    """A finite-difference rail (EI w'''' + k w = loads) on a long free span: the moment
    -EI w'' at each load (three-point second difference, symmetric about the load, so
    the jump of w''' there cancels; the rest is O((beta h)^2) ~ 1e-5)."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as sla
    x = np.arange(-L / 2, L / 2 + h / 2, h)
    n = x.size
    D4 = sp.diags([1.0, -4.0, 6.0, -4.0, 1.0], [-2, -1, 0, 1, 2], shape=(n, n)) / h**4
    A = (EI * D4 + k * sp.identity(n)).tocsc()
    f = np.zeros(n)
    for xl, p in zip(x_loads, P):
        f[int(round((xl + L / 2) / h))] += p / h
    w = sla.spsolve(A, f)
    i = np.array([int(round((xl + L / 2) / h)) for xl in x_loads])
    return -EI * (w[i + 1] - 2 * w[i] + w[i - 1]) / h**2, x, w


def test_winkler_moment_matches_a_finite_difference_rail():
    # CHN60 (EI = 6.76e6 N m2) on fasteners of 50 MN/m at 0.595 m: beta = 1.33 1/m.
    # One wheel: M = P / (4 beta); a bogie's two wheels 2.5 m apart change it by their
    # eta(3.3). Against the finite-difference rail (h = 2 mm): 1e-4 (measured 1.3e-6)
    EI = RAILS["CHN60"].E_Pa * RAILS["CHN60"].I_m4
    k = 50e6 / 0.595
    beta = winkler_beta(EI, k)
    assert beta == pytest.approx(1.328, abs=1e-3)
    P = 80e3
    (M1,) = rail_moment_under_wheels(np.array([0.0]), np.array([P]), EI, k)
    assert M1 == pytest.approx(P / (4 * beta), rel=1e-12)
    xs, Ps = np.array([-1.25, 1.25]), np.array([80e3, 95e3])
    M2 = rail_moment_under_wheels(xs, Ps, EI, k)
    M_fd, x_fd, w_fd = _fd_rail_moments(xs, Ps, EI, k)
    np.testing.assert_allclose(M2, M_fd, rtol=1e-4)
    np.testing.assert_allclose(M1, _fd_rail_moments([0.0], [P], EI, k)[0], rtol=1e-4)
    # the deflection, and the uplift between and beyond the wheels (where a fastener is
    # pulled): against the same rail to 1e-4 of the largest deflection
    pts = np.linspace(-6.0, 6.0, 49)
    w = rail_deflection_under_wheels(pts, xs, Ps, EI, k)
    np.testing.assert_allclose(w, np.interp(pts, x_fd, w_fd), rtol=0, atol=1e-4 * w.max())
    assert w.min() < 0 and w.max() > 0


def test_the_check_adds_its_components():
    rail = RAILS["CHN60"]
    c = rail_stress_check(rail=rail, grade="U75V", moment_Nm=30e3, rail_dT_degC=32.8,
                          interaction_force_N=-200e3, braking_force_N=100e3,
                          additional_MPa=5.0)
    assert c.dynamic == pytest.approx(30e3 / rail.W_foot_m3 / 1e6)
    assert c.thermal == pytest.approx(2.478 * 32.8, rel=1e-3)
    assert c.interaction == pytest.approx(200e3 / rail.area_m2 / 1e6)
    assert c.total == pytest.approx(c.dynamic + c.thermal + c.interaction + c.braking + 5.0)
    d = c.to_dict()
    assert d["ok"] is (d["total"] <= d["allowable"]) and d["grade"] == "U75V"
    with pytest.raises(ValueError, match="moment_Nm"):
        rail_stress_check(rail=rail, grade="U75V", moment_Nm=float("nan"), rail_dT_degC=0,
                          interaction_force_N=0, braking_force_N=0)


def test_braking_from_the_train_model():
    # 0.25 of the train's weight over its length: for the 6-car A-type metro, about
    # 0.25 * 9.81 * its mass per metre
    tr = build_train("metro-a", None)
    q, L = braking_from_train(tr, 0.25)
    weight = 2 * tr.static_wheel_loads.sum()
    assert q * L == pytest.approx(0.25 * weight)
    assert L == pytest.approx(tr.length)
    assert 5e3 < q < 30e3                      # N/m: EN 1991-2's 20 kN/m is the same order
    with pytest.raises(ValueError, match="adhesion"):
        braking_from_train(tr, 1.5)
