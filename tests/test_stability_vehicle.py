"""The linear stability analysis of a whole bogie vehicle against an independent textbook
model written here.

The textbook model is the classical 17-dof lateral model of a bogie passenger car
(Garg & Dukkipati, Dynamics of Railway Vehicle Systems, 1984, ch. 8; Wickens,
Fundamentals of Rail Vehicle Dynamics, 2003, ch. 4): car body and both bogies in
lateral, roll and yaw, four wheelsets in lateral and yaw, the wheelsets' vertical and
roll motion held by the rails. Every suspension element is written out as the relative
displacement it sees (small rotations), independently of the toolkit's 3D assembly.
The wheel-rail forces are Wickens' linear wheelset with textbook contact coefficients:

    F_y   = -2 f22 (y'/V - psi) - k_g y
    M_z   = -2 f11 b (lambda y / r0 + b psi'/V)

with ``lambda`` the conicity, ``k_g = 2 Q0 eps`` the gravitational stiffness of contact
angles ``delta = +-eps y``, and ``f11 = f22 = G a b C11`` from Hertz at the static wheel
load ``Q0``. The toolkit runs its own 35-dof coach on a contact table of exactly that
wheelset (radii ``r0 +- lambda y``, contact angles ``+-eps y``, one Hertz patch per wheel),
through its kernel and quasi-linear geometry. Neither model has the car body's
gravitational roll terms (``m g h``), the toolkit's suspension being springs only.
"""
import numpy as np
import pytest

from ttb_env.contact import Materials
from ttb_env.vehicle import COACHES, build_coach
from ttb_env.vehicle.stability import LinearStability

from textbook_wheelset import A_COEF, B, C11, R0, textbook_table


# the 17 dofs: car body (y, roll, yaw), bogie 1, bogie 2, then wheelsets 1-4 (y, yaw)
def _i_body(b: int) -> tuple[int, int, int]:
    return 3 * b, 3 * b + 1, 3 * b + 2


def _i_wheelset(w: int) -> tuple[int, int]:
    return 9 + 2 * w, 9 + 2 * w + 1


def textbook_matrices(p, f11: float, f22: float, lam: float, k_g: float, V: float):
    """``M``, ``C``, ``K`` of the 17-dof model of coach parameters ``p`` at speed ``V``,
    and its Maxwell dampers: (rows, series stiffness, low-velocity slope)."""
    n = 17
    M, C, K = (np.zeros((n, n)) for _ in range(3))
    maxwell = []
    lc, lt = p.half_bogie_distance, p.half_wheelbase
    x_bogie = (lc, -lc)
    for b, (m, inertia) in enumerate([(p.m_c, p.I_c)] + [(p.m_b, p.I_b)] * 2):
        iy, ir, ipsi = _i_body(b)
        M[iy, iy], M[ir, ir], M[ipsi, ipsi] = m, inertia[0], inertia[2]
    for w in range(4):
        iy, ipsi = _i_wheelset(w)
        M[iy, iy], M[ipsi, ipsi] = p.m_w, p.I_w[2]

    def element(row: dict, k: float, c: float) -> None:
        g = np.zeros(n)
        for i, v in row.items():
            g[i] += v
        K[:] += k * np.outer(g, g)
        C[:] += c * np.outer(g, g)

    def damper(row: dict, count: int, d) -> None:
        """``count`` hydraulic dampers on one elongation: a dashpot at the law's
        low-velocity slope, in series with its stiffness (a Maxwell element)."""
        c0 = count * d.force_N[0] / d.velocity_m_s[0]
        if np.isinf(d.series_stiffness_N_m):
            element(row, 0.0, c0)
            return
        g = np.zeros(n)
        for i, v in row.items():
            g[i] += v
        maxwell.append((g, count * d.series_stiffness_N_m, c0))

    kx, ky, kz = p.k_s
    cx, cy, cz = p.c_s
    yc, rc, pc = _i_body(0)
    for b in (1, 2):
        yb, rb, pb = _i_body(b)
        xb = x_bogie[b - 1]
        for s in (1.0, -1.0):
            d = s * p.secondary_half_span
            # secondary, per side: lateral at the air spring's height, longitudinal and
            # vertical at its lateral offset
            element({yc: 1.0, rc: -(p.h_s - p.h_c), pc: xb, yb: -1.0, rb: p.h_s - p.h_b},
                    ky, cy)
            element({pc: -d, pb: d}, kx, cx)
            element({rc: d, rb: -d}, kz, cz)
        element({pb: 1.0, pc: -1.0}, 0.0, p.yaw_damping)
        element({rb: 1.0, rc: -1.0}, p.anti_roll, 0.0)
        for d in p.dampers:
            if d.axis == "x":          # a yaw damper each side: stroke -s a (psi_c - psi_b)
                for s in (1.0, -1.0):
                    a = s * d.half_span_m
                    damper({pc: -a, pb: a}, d.per_bogie // 2, d)
            else:                      # a lateral damper at its height, bogie centre
                damper({yc: 1.0, rc: -(d.height_m - p.h_c), pc: xb, yb: -1.0,
                        rb: d.height_m - p.h_b}, d.per_bogie, d)
        for w in ((0, 1) if b == 1 else (2, 3)):
            yw, pw = _i_wheelset(w)
            xw = xb + (lt if w % 2 == 0 else -lt)
            for s in (1.0, -1.0):
                d = s * p.primary_half_span
                # primary, per axle box at axle height; the wheelset's roll and height
                # are the rails'
                element({yb: 1.0, rb: -(p.wheel_radius - p.h_b), pb: xw - xb, yw: -1.0},
                        p.k_p[1], p.c_p[1])
                element({pb: -d, pw: d}, p.k_p[0], p.c_p[0])
                element({rb: d}, p.k_p[2], p.c_p[2])
    for w in range(4):
        yw, pw = _i_wheelset(w)
        # F_y = -2 f22 (y'/V - psi) - k_g y ; M_z = -2 f11 b (lam y / r0 + b psi'/V)
        C[yw, yw] += 2 * f22 / V
        K[yw, pw] += -2 * f22
        K[yw, yw] += k_g
        K[pw, yw] += 2 * f11 * B * lam / R0
        C[pw, pw] += 2 * f11 * B**2 / V
    return M, C, K, maxwell


def textbook_least_damped(p, f11, f22, lam, k_g, V, band=(0.0, 30.0)):
    """(damping ratio, frequency Hz, body 0 car body / 1 a bogie / 3 a wheelset) of
    the least damped mode of the textbook model (the body of its most energetic dof, as
    the toolkit labels a mode) at ``V`` with its frequency in ``band``."""
    M, C, K, maxwell = textbook_matrices(p, f11, f22, lam, k_g, V)
    n, m = M.shape[0], len(maxwell)
    Minv = np.linalg.inv(M)
    # states: q, q', the Maxwell dampers' forces F (F' = k (g q' - F / c0); bodies: -g F)
    A = np.zeros((2 * n + m, 2 * n + m))
    A[:n, n:2 * n] = np.eye(n)
    A[n:2 * n, :n] = -Minv @ K
    A[n:2 * n, n:2 * n] = -Minv @ C
    for j, (g, k, c0) in enumerate(maxwell):
        A[n:2 * n, 2 * n + j] = -Minv @ g
        A[2 * n + j, n:2 * n] = k * g
        A[2 * n + j, 2 * n + j] = -k / c0
    s, X = np.linalg.eig(A)
    f = np.abs(s.imag) / (2 * np.pi)
    sel = (s.imag >= 0) & (np.abs(s) > 1e-6) & (f >= band[0]) & (f <= band[1])
    s, X, f = s[sel], X[:, sel], f[sel]
    zeta = -s.real / np.abs(s)
    i = int(np.argmin(zeta))
    v = X[n:2 * n, i]
    e = np.real(np.conj(v) * (M @ v))
    owner = [0] * 3 + [1] * 6 + [3] * 8        # the body of the dof with most kinetic energy
    return float(zeta[i]), float(f[i]), owner[int(np.argmax(e))]


def textbook_critical_speed(p, f11, f22, lam, k_g, lo, hi, band):
    from scipy.optimize import brentq

    speeds = np.linspace(lo, hi, 40)
    z = [textbook_least_damped(p, f11, f22, lam, k_g, V, band)[0] for V in speeds]
    i = int(np.flatnonzero(np.array(z) < 0)[0])
    assert i > 0, "unstable from the first speed"
    return brentq(lambda V: textbook_least_damped(p, f11, f22, lam, k_g, V, band)[0],
                  speeds[i - 1], speeds[i], xtol=1e-4)


_BODY = {"car": 0, "bogie": 1, "wheelset": 3}


@pytest.mark.parametrize("coach, lam, eps, band", [
    # bogie hunting of the benchmark vehicle (no yaw damper; its car-body yaw, with no
    # secondary damping at all, is unstable from 20 m/s in both models)
    ("manchester-benchmark", 0.15, 8.0, (2.0, 30.0)),
    # the case-A coach with Table A1's yaw damping as a rotational dashpot
    ("case-a-motor-table-a1", 0.15, 8.0, (0.0, 30.0)),
    # the case-A coach with its Maxwell yaw dampers (series 4 MN/m, Zhai's set)
    ("case-a-motor", 0.15, 8.0, (0.0, 30.0)),
    # the MPE 2019 Maxwell yaw dampers (blow-off set): car-body roll at low conicity
    ("high-speed-mpe2019", 0.02, 2.0, (0.3, 30.0)),
    # CRH2's Maxwell secondary lateral dampers at their height, its yaw dampers left out
    ("crh2-motor without yaw dampers", 0.15, 8.0, (0.0, 30.0)),
])
def test_vehicle_critical_speed_matches_the_textbook_17_dof_model(coach, lam, eps, band):
    lo, hi = 10.0, 140.0
    p = COACHES[coach.split()[0]]
    if coach.endswith("without yaw dampers"):
        p = p.with_(dampers=tuple(d for d in p.dampers if d.axis == "y"))
    Q0 = p.static_wheel_load()
    table = textbook_table(lam, eps)
    ls = LinearStability(build_coach(p), table, amplitude_m=3e-3)
    # the textbook coefficients, from the static load alone
    ab = (A_COEF * np.cbrt(Q0)) ** 2
    f11 = f22 = Materials().G * ab * C11
    k_g = 2 * Q0 * eps
    info = ls.contact(30.0).info
    assert info["f11_N"] == pytest.approx(f11, rel=1e-9)
    assert info["conicity"] == pytest.approx(lam, rel=1e-7)
    # the kernel's lateral stiffness with z and roll condensed out is the normal
    # forces' lateral components: 2 Q0 eps (the Hertz springs' compliance: 1e-6)
    assert info["gravitational_stiffness_N_m"] == pytest.approx(k_g, rel=1e-4)
    want = textbook_critical_speed(p, f11, f22, lam, k_g, lo, hi, band)
    got = ls.critical_speed(np.linspace(lo, hi, 40), band_hz=band)
    # 2 % (the tolerance): the two models differ only by what the textbook holds
    # fixed, the wheelsets' height and roll on their (1e11 N/m^1.5) Hertz springs and
    # the vertical and pitch motions the symmetric coach decouples
    assert got["critical_speed_m_s"] == pytest.approx(want, rel=0.02)
    _, f_want, body = textbook_least_damped(p, f11, f22, lam, k_g, want * (1 + 1e-6), band)
    assert got["frequency_hz"] == pytest.approx(f_want, rel=0.02)
    assert _BODY[got["mode"].split()[0]] == body, got["mode"]
