"""Coupled solver: equilibrium, the moving sprung mass (Yang & Yau 1997) against a modal
series written here, and Klingel's kinematic wavelength."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ttb_env.contact import cone_wheel, contact_table, named_table, rail_60e1
from ttb_env.scenario import load
from ttb_env.simulation import compile_bridge
from ttb_env.solver import Excitation, build_model, initial_state, simulate, step
from ttb_env.vehicle import build_train, free_wheelset, sprung_mass_vehicle, train_of

RAILS = np.array([[0.0, 0.7175, 0.0], [0.0, -0.7175, 0.0]])


def _model(vehicles_or_train, table, kind="full", dt=1e-3, extra=()):
    s = load("simply-supported-beam", ["event.type='none'", f"solver.kind='{kind}'",
                                       "solver.cutoff_hz=150", *extra])
    cb = compile_bridge(s)
    train = vehicles_or_train if hasattr(vehicles_or_train, "coaches") else train_of(vehicles_or_train)
    return s, cb, build_model(train, table, cb.structure, cb.sensors, dt, rail_offsets=RAILS)


NONE = Excitation()                               # level rigid track, no event


@pytest.mark.parametrize("profile", ["new", "worn"])
def test_standing_train_keeps_static_wheel_loads(profile):
    # "worn" touches with two patches already when centred: both must share Q0
    _, _, m = _model(build_train("case-a-double-deck", 1), named_table(profile))
    st = initial_state(m, 0.0, -200.0)           # on rigid approach track
    Q = step(m, NONE, st, 50).Q[0]
    np.testing.assert_allclose(Q, np.broadcast_to(m.Q0[:, None], Q.shape), rtol=1e-6)
    assert np.abs(st.q).max() < 1e-9


def test_running_on_rigid_straight_track_keeps_every_index_constant():
    _, _, m = _model(build_train("case-a-double-deck", 1), named_table("new"))
    st = initial_state(m, 150 / 3.6, -800.0)     # stays off the bridge for the whole run
    res = simulate(m, NONE, st, 400)
    for arr in (res.Q, res.Y):
        assert np.ptp(arr, axis=0).max() < 1e-6 * m.Q0.max()
    assert np.abs(res.Q / m.Q0[None, :, None] - 1).max() < 1e-3   # spin creep, no load transfer
    assert np.abs(res.carbody_acc).max() < 1e-9


def test_wheelset_spin_angle_is_free_and_never_read_as_divergence():
    # no spring holds the spin angle (it drifts with the mean rolling radius: the worn
    # pair running offset drifts ~1 rad in 11 s); it enters no force, so a spin angle of
    # 3 rad must leave the forces as they are (to round-off) and must not stop the run
    from ttb_env.vehicle.model import PITCH
    _, _, m = _model(build_train("case-a-double-deck", 1), named_table("worn"))
    ref, spun = (initial_state(m, 150 / 3.6, -300.0) for _ in range(2))
    v = m.veh
    spun.q[v.ws_coach, v.ws_dofs[:, PITCH]] = 3.0
    assert not v.bounded[v.ws_coach, v.ws_dofs[:, PITCH]].any() and v.bounded.sum() == 35 - 4
    for _ in range(20):
        a = step(m, NONE, ref)
        wa = (a.Q.copy(), a.Y.copy())
        b = step(m, NONE, spun)
        np.testing.assert_allclose(wa[0], b.Q, rtol=1e-12)           # round-off only
        np.testing.assert_allclose(wa[1], b.Y, rtol=1e-12, atol=1e-12 * m.Q0.max())
    np.testing.assert_allclose(spun.q[v.ws_coach, v.ws_dofs[:, PITCH]] - 3.0,
                               ref.q[v.ws_coach, v.ws_dofs[:, PITCH]], atol=1e-12)


def test_a_step_that_does_not_converge_is_redone_in_halves_from_its_start():
    # with a tolerance no iteration meets, every level fails: one step of dt must then
    # equal four steps of dt/4 taken from the same start (the failed attempts leave no
    # trace in the state), with 1 + 2 halvings and the step counted unconverged once
    from ttb_env.solver.engine import _one
    _, _, m = _model(build_train("case-a-double-deck", 1), named_table("new"), kind="reduced")
    m = m.with_solver(tol=1e-30, max_iter=3)
    st = initial_state(m, 150 / 3.6, 10.0)          # the front bogie on the beam
    step(m, NONE, st, 30)
    ref = st.copy()
    before = st.diagnostics
    out = step(m, NONE, st)
    assert m.veh.dts[2] == pytest.approx(m.dt / 4)
    ns = 3 * len(m.sensors.names)
    sd, sa = np.zeros(ns), np.zeros(ns)
    ex = NONE.arrays(m)
    for _ in range(4):
        assert _one(m, ex, ref, 2, 0.0, sd, sa) == 1              # not converged, committed
    assert st.t == pytest.approx(ref.t, abs=1e-12) and st.head_x_m == pytest.approx(ref.head_x_m)
    np.testing.assert_allclose(st.q, ref.q, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(st.bridge_u, ref.bridge_u, rtol=1e-12, atol=1e-18)
    # the wheel loads the last part left in the reference's workspace
    np.testing.assert_allclose(out.Q[0], ref.work.wheel[:, :, 0], rtol=1e-12)
    after = st.diagnostics
    assert after.halved_steps - before.halved_steps == 3
    assert after.unconverged_steps - before.unconverged_steps == 1


def test_state_copy_is_independent_and_restore_rewinds():
    _, _, m = _model(build_train("case-a-double-deck", 1), named_table("new"), kind="reduced")
    st = initial_state(m, 150 / 3.6, -20.0)
    step(m, NONE, st, 200)
    snap = st.copy()
    assert not any(np.shares_memory(a, b) for a, b in zip(st.arrays, snap.arrays))
    Q1 = step(m, NONE, st, 300).Q[0].copy()
    assert snap.t == pytest.approx(0.2) and st.t == pytest.approx(0.5)   # untouched copy
    st.restore(snap)
    assert st.t == pytest.approx(0.2)
    np.testing.assert_array_equal(step(m, NONE, st, 300).Q[0], Q1)      # same path again


def test_start_from_rest_and_accelerate_rebuilds_the_tangent_when_creep_switches_on():
    # a tangent cached below v_min and reused just above it made this run diverge at
    # t = 0.28 s. The tangent now belongs to a speed bin (0.01 m/s below 2 m/s, where
    # the creep stiffness goes with 1/V) and a creep regime: no halving at all
    _, _, m = _model(build_train("case-a-double-deck", 1), named_table("new"))
    st = initial_state(m, 0.0, -100.0)            # at rest on rigid, level approach track
    out = step(m, NONE, st, 1500, accel=1.0)
    assert st.V == pytest.approx(1.5, rel=1e-9)
    d = st.diagnostics
    assert d.unconverged_steps == 0 and d.halved_steps == 0
    assert st.work.Kinv_key[0, 1] == 1.0    # the standstill tangent was dropped
    # the traction moves load to the rear (tests/test_engine.py checks how much); the
    # coach's weight stays where it is
    Q = out.Q[0].sum(axis=1)
    assert Q.sum() == pytest.approx(2 * m.Q0.sum(), rel=1e-3)
    assert Q[0] < Q[1] and Q[2] < Q[3] and Q[:2].sum() < Q[2:].sum()


def yang_yau_series(L, EI, m, ms, ks, v, n_modes=10, g=9.81):
    """Mid-span deflection and sprung-mass acceleration of a sprung mass crossing a simply
    supported beam (modal series, the vehicle in static equilibrium at entry)."""
    w = np.array([(j * math.pi / L) ** 2 * math.sqrt(EI / m) for j in range(1, n_modes + 1)])
    jj = np.arange(1, n_modes + 1)

    def rhs(t, y):
        q, qd, z, zd = y[:n_modes], y[n_modes:2 * n_modes], y[-2], y[-1]
        phi = np.sin(jj * math.pi * v * t / L)
        wc = phi @ q
        P = -ms * g + ks * (z - wc)           # force on the beam, up positive
        return np.r_[qd, -w**2 * q + 2 / (m * L) * phi * P, zd, -ks / ms * (z - wc)]

    T = L / v
    t = np.linspace(0, T, 4001)
    sol = solve_ivp(rhs, (0, T), np.zeros(2 * n_modes + 2), t_eval=t, rtol=1e-10, atol=1e-13,
                    method="DOP853")
    q = sol.y[:n_modes]
    mid = np.sin(jj * math.pi / 2) @ q
    acc = np.array([rhs(ti, yi)[-1] for ti, yi in zip(sol.t, sol.y.T)])
    return t, mid, acc


@pytest.mark.parametrize("kind", ["full", "reduced"])
def test_moving_sprung_mass_matches_modal_series(kind):
    L, E, I, m = 25.0, 2.87e9, 2.90, 2303.0
    ms, ks, v = 5750.0, 1595e3, 100 / 3.6
    _, mid, acc = yang_yau_series(L, E * I, m, ms, ks, v)
    # the series against the independent values quoted with the benchmark
    assert np.abs(mid).max() == pytest.approx(2.407e-3, rel=5e-3)
    assert np.abs(acc).max() == pytest.approx(0.148, rel=1e-2)
    veh = sprung_mass_vehicle(ms, ks)
    s, cb, model = _model([veh], named_table("new"), kind, dt=5e-4)
    st = initial_state(model, v, 0.5)               # its wheel starts over the support
    res = simulate(model, NONE, st, int(round(L / v / model.dt)))
    sim_mid = np.abs(res.sensor_disp[:, 0, 2]).max()
    sim_acc = np.abs(res.carbody_acc[:, 0, 0, 1]).max()
    # 1 %: the Hertz contact in series with the suspension (0.1 % on the vehicle
    # frequency), the 1 kg wheelset and the time step are far below it
    assert sim_mid == pytest.approx(np.abs(mid).max(), rel=1e-2)
    assert sim_acc == pytest.approx(np.abs(acc).max(), rel=1e-2)


def test_free_conical_wheelset_follows_klingel():
    table = contact_table(cone_wheel(0.02), rail_60e1(1 / 40), y_max=0.008, dy=2e-5)
    m_ = np.abs(table.y) <= 4e-3
    gamma = np.polyfit(table.y[m_], table.delta_r[m_], 1)[0] / 2   # the table's own cone
    roll = np.polyfit(table.y[m_], table.phi0[m_], 1)[0]           # d(phi0)/dy
    lam = 2 * math.pi * math.sqrt(table.r0 * table.e0 / gamma)
    _, _, model = _model([free_wheelset()], table, dt=2e-3)
    V = 3.0
    st = initial_state(model, V, -400.0)
    st.q[0, 0] = 2e-3                              # lateral offset, then let it run
    res = simulate(model, NONE, st, int(3.2 * lam / V / model.dt))
    y = res.wheelset_lateral[:, 0]
    x = res.head_x_m
    up = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    xc = x[up] - y[up] * (x[up + 1] - x[up]) / (y[up + 1] - y[up])
    measured = np.diff(xc).mean()
    # 2 % (issue). Klingel neglects the roll of the wheelset: the contact point, r0 below
    # the axle, moves by r0 dphi/dt, which lengthens the kinematic wave by
    # sqrt(1 + r0 dphi0/dy) (0.6 % here, 1.6 % for a 0.05 cone); with that term the
    # solver reproduces the kinematic wavelength to 0.2 %
    assert measured == pytest.approx(lam, rel=0.02)
    assert measured == pytest.approx(lam * math.sqrt(1 + table.r0 * roll), rel=2e-3)


def test_fastsim_option_matches_linear_creep_at_small_creepage():
    # a free wheelset released 1 mm off centre at low speed: creepages ~1e-4, where FASTSIM
    # converges to Kalker's linear theory (and SHE is linear to 1e-4)
    table = contact_table(cone_wheel(0.02), rail_60e1(1 / 40), y_max=0.006, dy=2e-5)
    out = {}
    for fast in (False, True):
        s = load("simply-supported-beam", ["event.type='none'"])
        cb = compile_bridge(s)
        m = build_model(train_of([free_wheelset()]), table, cb.structure, cb.sensors, 2e-3,
                        rail_offsets=RAILS, fastsim=fast)
        st = initial_state(m, 3.0, -400.0)
        st.q[0, 0] = 1e-3
        out[fast] = simulate(m, NONE, st, 400).wheelset_lateral[:, 0]
    # FASTSIM on its 20 x 20 grid differs from linear theory by ~0.3 % (second order);
    # measured against the motion itself, not the initial offset (0.07 % here)
    motion = np.ptp(out[False])
    assert motion > 1e-4
    assert np.abs(out[True] - out[False]).max() < 0.02 * motion


def test_bumpstop_force_is_the_progressive_law():
    from ttb_env.vehicle.model import bumpstop_force
    gap, travel, k = 0.03, 0.01, 2e6
    d = np.array([0.0, 0.02, 0.03, 0.035, 0.04, 0.05, -0.035, -0.05])
    s = np.abs(d) - gap
    want = np.sign(d) * np.where(s <= 0, 0.0, np.where(s <= travel, k * s**2 / (2 * travel),
                                                       k * (travel / 2 + s - travel)))
    np.testing.assert_allclose(bumpstop_force(d, gap, travel, k), want, rtol=1e-14, atol=1e-9)
    # continuous with a continuous slope where the progressive travel ends
    h = 1e-9
    f = lambda x: float(bumpstop_force(np.array([x]), gap, travel, k)[0])  # noqa: E731
    assert f(gap + travel + h) == pytest.approx(f(gap + travel - h), abs=1e-2)
    assert (f(gap + travel + 2 * h) - f(gap + travel + h)) / h == pytest.approx(k, rel=1e-3)
    assert (f(gap + travel - h) - f(gap + travel - 2 * h)) / h == pytest.approx(k, rel=1e-3)
