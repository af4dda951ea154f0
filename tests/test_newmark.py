"""Newmark integrator against the analytic damped oscillator; divergence handling."""
import numpy as np
import pytest
import scipy.sparse as sp

from ttb_env.solver import DivergenceError, Newmark, NewmarkState


def _sdof(m=2.0, k=800.0, zeta=0.05):
    c = 2 * zeta * np.sqrt(k * m)
    return np.array([[m]]), np.array([[c]]), np.array([[k]])


def test_free_vibration_matches_analytic_and_converges_second_order():
    M, C, K = _sdof()
    wn = np.sqrt(K[0, 0] / M[0, 0]); zeta = 0.05; wd = wn * np.sqrt(1 - zeta**2)
    errs = []
    for dt in (0.004, 0.002, 0.001):
        integ = Newmark(M, C, K, dt)
        st = NewmarkState(0.0, np.array([0.01]), np.array([0.0]), np.array([0.0]))
        integ.initial_acceleration(st, np.zeros(1))
        n = int(round(1.0 / dt))
        for _ in range(n):
            integ.step(st, np.zeros(1))
        t = st.t
        exact = 0.01 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
        errs.append(abs(st.u[0] - exact))
    # average acceleration is second-order accurate: halving dt divides the error by ~4
    assert errs[0] / errs[1] == pytest.approx(4.0, rel=0.15)
    assert errs[1] / errs[2] == pytest.approx(4.0, rel=0.15)
    assert errs[2] < 1e-4 * 0.01 * 10


def test_sparse_and_dense_paths_agree():
    M, C, K = _sdof()
    a, b = Newmark(M, C, K, 0.01), Newmark(sp.csc_matrix(M), sp.csc_matrix(C), sp.csc_matrix(K), 0.01)
    sa, sb = NewmarkState.at_rest(1), NewmarkState.at_rest(1)
    for i in range(50):
        f = np.array([np.sin(0.3 * i)])
        a.step(sa, f); b.step(sb, f)
    np.testing.assert_allclose(sa.u, sb.u, rtol=1e-12)


def test_non_finite_response_raises_with_time_and_hint():
    M, C, K = _sdof()
    integ = Newmark(M, C, K, 0.01)
    st = NewmarkState.at_rest(1)
    integ.step(st, np.zeros(1))
    with pytest.raises(DivergenceError, match=r"t = 0\.02 s.*dt"):
        integ.step(st, np.array([np.inf]))
