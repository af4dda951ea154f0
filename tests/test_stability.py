"""Linear running stability: the elastically restrained wheelset against its closed form
(Routh-Hurwitz, written here), the linearisation against the solver's own nonlinear
run, and the CLI."""
import json
import math

import numpy as np
import pytest

from ttb_env.contact import ContactTable, Materials, cone_wheel, contact_table, rail_60e1
from ttb_env.contact.conicity import equivalent_conicity
from ttb_env.contact.pairs import named_table
from ttb_env.vehicle.model import CoachModel
from ttb_env.vehicle.stability import LinearStability, linearise_contact

M_W, I_W, I_SPIN = 1500.0, 700.0, 100.0          # wheelset mass, yaw and spin inertia
R0, E0, LAM = 0.45, 0.75, 0.15                   # rolling radius, half contact base, cone
Q0 = 60e3                                        # static wheel load, N
PAIRS_USED = ("new", "new-0.05", "worn", "mbench", "lma-60n", "s1002cn-60n")   # every bundled pair


def _ideal_cone_table(lam=LAM, y_max=0.01, dy=2e-5) -> ContactTable:
    """A table of the textbook wheelset: radii r0 +- lam y, contact angle 0 (no
    gravitational stiffness, no spin creep), equal Kalker coefficients C11 = C22 and
    C23 = 0, one circular Hertz patch per wheel at +-e0 from the wheelset centre."""
    y = np.arange(-y_max, y_max + 0.5 * dy, dy)
    n = y.size
    shp = (n, 2, 2)
    nan = np.full(shp, np.nan)
    f = {k: nan.copy() for k in ("delta", "r", "Yc", "A", "B", "C_H", "a_coef", "b_coef",
                                  "C11", "C22", "C23")}
    gap = np.full(shp, np.inf)
    gap[:, :, 0] = 0.0
    f["delta"][:, :, 0] = 0.0
    f["r"][:, 0, 0], f["r"][:, 1, 0] = R0 + lam * y, R0 - lam * y
    f["Yc"][:, 0, 0], f["Yc"][:, 1, 0] = y + E0, y - E0
    for k, v in (("A", 1.0), ("B", 1.0), ("C_H", 1.0e11), ("a_coef", 1.5e-4),
                 ("b_coef", 1.5e-4), ("C11", 4.0), ("C22", 4.0), ("C23", 0.0)):
        f[k][:, :, 0] = v
    return ContactTable(y=y, z0=np.zeros(n), phi0=np.zeros(n), gap=gap, r0=R0,
                        materials=Materials(), name="ideal-cone", **f)


def _restrained_wheelset(k_y: float, k_psi: float) -> CoachModel:
    """One wheelset held to a frame moving with the train by a lateral spring ``k_y``
    (N/m) and a yaw spring ``k_psi`` (N m/rad)."""
    M = np.diag([M_W, M_W, 800.0, I_SPIN, I_W])
    K = np.diag([k_y, 0.0, 0.0, 0.0, k_psi])
    return CoachModel(None, M, K, np.zeros((5, 5)), np.zeros(1), np.array([R0]),
                      np.zeros((0, 5)), (0,), np.array([Q0]), length=1.0, name="restrained")


def _hurwitz_critical_speed(m, I, k_y, k_psi, f11, f22, b, r0, lam) -> float:
    """The elastically restrained wheelset (Wickens 1965, Int. J. Solids Struct. 1, 319;
    Wickens, Fundamentals of Rail Vehicle Dynamics, 2003): with linear creep, no
    gravitational stiffness and no spin,

        m y'' + 2 f22 (y'/V - psi) + k_y y = 0
        I psi'' + 2 f11 (b lam y / r0 + b^2 psi'/V) + k_psi psi = 0,

    characteristic polynomial a4 s^4 + a3 s^3 + a2 s^2 + a1 s + a0; the stability boundary
    is the Hurwitz determinant a1 a2 a3 - a1^2 a4 - a3^2 a0 = 0. Written out in V it is
    V^2 = (r0 b / lam) X Y / (X^2 - r0 b (m k_psi - I k_y)^2 / (4 lam)) with
    X = f22 I + f11 m b^2 and Y = f22 k_psi + f11 b^2 k_y; both are checked here."""
    def hurwitz(V):
        a4 = m * I
        a3 = (2 * f22 * I + 2 * f11 * b**2 * m) / V
        a2 = m * k_psi + I * k_y + 4 * f11 * f22 * b**2 / V**2
        a1 = (2 * f22 * k_psi + 2 * f11 * b**2 * k_y) / V
        a0 = k_y * k_psi + 4 * f11 * f22 * b * lam / r0
        return a1 * a2 * a3 - a1**2 * a4 - a3**2 * a0

    X = f22 * I + f11 * m * b**2
    Y = f22 * k_psi + f11 * b**2 * k_y
    Vc = math.sqrt(r0 * b / lam * X * Y / (X**2 - r0 * b * (m * k_psi - I * k_y) ** 2 / (4 * lam)))
    assert abs(hurwitz(Vc)) < 1e-9 * abs(hurwitz(0.5 * Vc))
    assert hurwitz(0.9 * Vc) * hurwitz(1.1 * Vc) < 0
    return Vc


@pytest.mark.parametrize("k_y, k_psi", [(0.5e6, 8.0e6), (2.0e6, 3.0e6), (1.0e6, 6.0e6)])
def test_restrained_wheelset_critical_speed_matches_closed_form(k_y, k_psi):
    table = _ideal_cone_table()
    lin = linearise_contact(table, Q0, 30.0)
    f11, f22 = lin.info["f11_N"], lin.info["f22_N"]
    assert f11 == pytest.approx(f22)
    # the contact linearisation itself: the textbook coefficients, from the kernel
    # EN 15302's integration on the exact cone: 4e-9 (its Gauss rule on the turning
    # points' square-root singularity), so 1e-7
    assert lin.info["conicity"] == pytest.approx(LAM, rel=1e-7)
    assert lin.info["effective_conicity"] == pytest.approx(LAM, rel=1e-6)
    assert lin.K[0, 4] == pytest.approx(-2 * f22, rel=1e-6)          # 2 f22 psi
    assert lin.K[4, 0] == pytest.approx(2 * f11 * E0 * LAM / R0, rel=1e-6)
    assert lin.C[0, 0] * 30.0 == pytest.approx(2 * f22, rel=1e-6)
    assert lin.C[4, 4] * 30.0 == pytest.approx(2 * f11 * E0**2, rel=1e-6)
    want = _hurwitz_critical_speed(M_W, I_W, k_y, k_psi, f11, f22, E0, R0, LAM)
    ls = LinearStability(_restrained_wheelset(k_y, k_psi), table, amplitude_m=1e-3,
                         max_frequency_hz=200.0)
    got = ls.critical_speed(np.linspace(0.2, 3.0, 15) * want)
    # 1e-3: Brent's xtol (0.01 m/s) and the central differences (1e-6) are far below it;
    # the roll and spin of the wheelset, which the closed form leaves out, couple in only
    # through the Hertz springs (1e-5)
    assert got["critical_speed_m_s"] == pytest.approx(want, rel=1e-3)
    assert got["mode"] in ("wheelset 1 lateral", "wheelset 1 yaw")


@pytest.mark.parametrize("pair", PAIRS_USED)
def test_the_analysis_runs_on_en15302_conicity(pair):
    # the conicity the linear model embodies, read back from its matrices as a textbook
    # wheelset model reads it (yaw moment per y over the yaw-rate damping,
    # 2 f11 b lam / r0 against 2 f11 b^2 / V), equals EN 15302's integration method on
    # the same pair at the same amplitude. 2 %: the tolerance; the earlier
    # harmonic of the forces in y alone was 27-67 % off on these pairs.
    table = named_table(pair)
    want = equivalent_conicity(table.y, table.delta_r, 3e-3)
    i0 = int(np.argmin(np.abs(table.y)))
    b = 0.5 * (table.Yc[i0, 0, 0] - table.Yc[i0, 1, 0])
    for V in (20.0, 70.0):
        lin = linearise_contact(table, 60e3, V, amplitude_m=3e-3)
        got = lin.K[4, 0] * table.r0 * b / (lin.C[4, 4] * V)
        assert got == pytest.approx(want, rel=0.02)
        # the lateral creep per yaw angle and the lateral creep damping: one f22
        assert -lin.K[0, 4] == pytest.approx(lin.C[0, 0] * V, rel=1e-4)
        assert lin.info["gravitational_stiffness_N_m"] > 0      # centring


def test_equivalent_geometry_on_a_real_cone_and_bad_amplitudes():
    # a real cone wheel on a 1:40 rail: the equivalent geometry's conicity is EN 15302's
    # and lies within 3 % of the first harmonic of the table's dr/2 (1-3 % apart on
    # profiles, the two methods' known difference)
    table = contact_table(cone_wheel(0.05), rail_60e1(1 / 40), y_max=0.008, dy=2e-5)
    lin = linearise_contact(table, 60e3, 40.0, amplitude_m=2e-3)
    assert lin.info["conicity"] == pytest.approx(table.conicity(2e-3), rel=1e-6)
    assert lin.info["harmonic_conicity"] == pytest.approx(lin.info["conicity"], rel=0.03)
    with pytest.raises(ValueError, match="amplitude"):
        linearise_contact(table, 60e3, 40.0, amplitude_m=0.02)
    with pytest.raises(ValueError, match="speed"):
        linearise_contact(table, 60e3, 0.0)


def test_linear_analysis_predicts_the_nonlinear_solver_at_small_amplitude():
    # the restrained wheelset on a real 1:20 cone and 1:40 rail: the linear critical
    # speed separates decaying from growing motion of the full nonlinear solver, and the
    # growth rate and frequency above it are the least damped eigenvalue's
    from ttb_env.scenario import load
    from ttb_env.simulation import compile_bridge
    from ttb_env.solver import Excitation, build_model, initial_state, simulate
    from ttb_env.vehicle import train_of

    table = contact_table(cone_wheel(0.05), rail_60e1(1 / 40), y_max=0.008, dy=2e-5)
    veh = _restrained_wheelset(0.3e6, 2.0e6)
    ls = LinearStability(veh, table, amplitude_m=0.5e-3, max_frequency_hz=200.0)
    Vc = ls.critical_speed(np.linspace(5.0, 150.0, 30))["critical_speed_m_s"]
    assert Vc is not None and 10.0 < Vc < 150.0
    s = load("simply-supported-beam", ["event.type='none'"])
    cb = compile_bridge(s)
    rails = np.array([[0.0, 0.7175, 0.0], [0.0, -0.7175, 0.0]])
    model = build_model(train_of([veh]), table, cb.structure, cb.sensors, 5e-4,
                        rail_offsets=rails)
    for factor in (0.9, 1.1):
        V = factor * Vc
        pt = ls.at(V)
        sigma, f = pt.eigenvalues[0].real, pt.frequency_hz()
        st = initial_state(model, V, -(V * 4.0 + 100.0))
        st.q[0, 0] = 0.05e-3
        res = simulate(model, Excitation(), st, int(2.0 / model.dt))
        t, y = res.time_s - res.time_s[0], res.wheelset_lateral[:, 0]
        a1 = np.abs(y[(t > 0.5) & (t <= 1.0)]).max()
        a2 = np.abs(y[(t > 1.5) & (t <= 2.0)]).max()
        assert (a2 > a1) == (factor > 1.0)
        # growth (or decay) over 1 s against exp(sigma): 15 %, the window peaks sample
        # the envelope at the recording step (measured: -1.55 against -1.35, +1.59
        # against +1.54 1/s); the motion stays below 1 mm, on the cone's linear part
        assert np.log(a2 / a1) == pytest.approx(sigma, rel=0.15)
        yy = y[t > 0.5]
        crossings = np.count_nonzero(np.diff(np.sign(yy)) != 0)
        assert crossings / 2 / (t[-1] - 0.5) == pytest.approx(f, rel=0.05)


def test_manchester_vehicle_nonlinear_and_quasi_linear_critical_speeds_agree():
    # subcritical Hopf bifurcation of bogie hunting (S1002 on UIC60 1:40): the limit
    # cycle exists down to V_nl (ramp-down) and a 3 mm perturbation reaches it from
    # V(y0) >= V_nl. The quasi-linear model at amplitude A is the describing-function
    # approximation of a periodic motion of that amplitude (True, VSD 31 (1999) 176;
    # Polach, Proc. IMechE F 220 (2006) 13): at the amplitude of each limit cycle of the
    # ramp-down it goes unstable near that cycle's speed, in the bogie mode, near its
    # frequency.
    from ttb_env.contact import named_table
    from ttb_env.critical_speed import nonlinear_critical_speed, ramp_down
    from ttb_env.vehicle import COACHES, build_coach

    veh = build_coach(COACHES["manchester-benchmark"])
    table = named_table("mbench")
    nl = nonlinear_critical_speed("manchester-benchmark", "mbench", 100 / 3.6, 300 / 3.6,
                                  tol_m_s=1.0)
    v_y0 = nl["critical_speed_m_s"]
    step = 2 / 3.6
    rd = ramp_down("manchester-benchmark", "mbench", v_y0 + 10 / 3.6, step, hold_s=6.0)
    v_nl = rd["critical_speed_m_s"]
    assert v_nl is not None
    cycle = [r for r in rd["runs"] if r.unstable]
    assert cycle and all(2.0 < r.frequency_hz < 30.0 for r in cycle)   # a bogie mode
    # V_nl <= V(y0) within the ramp's step and the bisection's bracket
    assert v_nl <= v_y0 + step + 1.0
    for run in (cycle[0], cycle[-1]):          # the largest and the slowest cycle
        ql = LinearStability(veh, table, amplitude_m=run.amplitude_m).critical_speed(
            np.linspace(20.0, 140.0, 25), band_hz=(2.0, 30.0))
        assert "bogie" in ql["mode"]
        # 10 %: the first harmonic leaves out the creep saturation, the higher harmonics
        # and the second patch the cycles load (measured -4.7 % at 1.29 mm, -8.5 % at
        # 1.05 mm, where the conicity climbs steeply: 0.31 -> 0.36)
        assert ql["critical_speed_m_s"] == pytest.approx(run.speed_m_s, rel=0.10)
        assert ql["frequency_hz"] == pytest.approx(run.frequency_hz, rel=0.10)
