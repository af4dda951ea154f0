"""Profiles and contact geometry against the Manchester contact benchmark (CONTACT) and
closed forms; Hertz and creep against their analytic limits."""
import math

import numpy as np
import pytest

from conftest import reference_data
from mbench import read_ref_out
from ttb_env.contact import (cone_wheel, contact_table, effective_modulus, fastsim, hertz,
                             kalker_coefficients, named_table, rail_60e1, read_profile_csv,
                             read_simpack_profile, s1002_wheel, she_saturation)


@pytest.fixture(scope="module")
def mbench_table():
    return contact_table(s1002_wheel(), rail_60e1(1 / 40), y_max=0.0105, dy=5e-5)


def _common(a, b, n=3000):
    s = np.linspace(max(a.s[0], b.s[0]), min(a.s[-1], b.s[-1]), n)
    return s, np.interp(s, a.s, a.value), np.interp(s, b.s, b.value)


def test_analytic_s1002_matches_benchmark_wheel_file():
    ref = read_simpack_profile(reference_data("mbench", "MBench_S1002_v3.prw"))
    s, ours, theirs = _common(s1002_wheel(), ref)
    y = (s - 0.75) * 1e3
    tread = (y > -26) & (y < 60)
    # tread: the same analytic curve (file points are 0.3 mm apart, linear between)
    assert np.abs(ours - theirs)[tread].max() < 1e-6
    # flange: steep faces, where linear interpolation between file points differs most
    flange = (y > -62) & (y <= -26)
    assert np.abs(ours - theirs)[flange].max() < 5e-5
    # the flange back (y < -62 mm) is nearly vertical: a radius difference there is a
    # tiny lateral one, and no wheel ever touches it
    assert np.abs(ours - theirs).max() < 1e-4


def test_bundled_60e1_matches_benchmark_rail_file():
    ref = read_simpack_profile(reference_data("mbench", "MBench_UIC60_v3.prr"))
    s, ours, theirs = _common(rail_60e1(1 / 40), ref)
    head = theirs > -0.014
    # our arcs were fitted to these points (RMS 1e-5 mm); what remains is the placement
    # of the gauge point on the steep gauge face (a vertical 0.04 mm there is a lateral
    # 0.02 mm) and interpolation between the file's points
    assert np.abs(ours - theirs)[head].max() < 5e-5
    assert np.abs(ours - theirs)[theirs > -0.005].max() < 2e-6


def test_manchester_benchmark_contact_positions_angles_and_flange_onset(mbench_table):
    t = mbench_table
    for side_file, ours in (("right", 0), ("left", 1)):
        for c in read_ref_out(reference_data("mbench", f"mbench_a22_{side_file}.ref_out")):
            y = c["y_ws"]
            k = int(np.argmin(np.abs(t.y - y * 1e-3)))
            ref = max(c["patches"], key=lambda p: p["fn"])
            ycp, dlt = abs(t.Yc[k, ours, 0]) * 1e3, t.delta[k, ours, 0]
            if y in (0.0, 0.5) or (side_file == "right" and y == 5.0):
                # contact jumps: at y = 0-0.5 mm S1002 on a 1:40 rail is almost conformal
                # (two points within 0.01 mm), at 5 mm the contact jumps to the gauge
                # corner; CONTACT's elastic, yawed solution sits between our two points
                assert abs(ycp - abs(ref["ycp"])) < 2.6, (side_file, y)
                continue
            # CONTACT solves elastic contact with the benchmark's yaw (1.2 mrad per 0.5
            # mm); the rigid 2D table neglects both: 0.35 mm and 5 % (+1 mrad) cover that
            assert ycp == pytest.approx(abs(ref["ycp"]), abs=0.35), (side_file, y)
            assert dlt == pytest.approx(abs(ref["delta"]), rel=0.05, abs=1e-3), (side_file, y)
    # flange contact: CONTACT has 0.418 rad at 6.0 mm and 1.159 rad at 6.5 mm
    onset = t.flange_contact_onset(angle=1.0) * 1e3
    assert 6.0 < onset <= 6.5
    # rolling-circle distance at y = 0 (the benchmark's 2 e0 = 1503.7 mm, one of the two
    # near-contacts): within 1.5 mm
    assert 2 * t.e0 * 1e3 == pytest.approx(1503.7, abs=3.0)


def test_cone_rolling_radius_difference():
    t = contact_table(cone_wheel(0.05), rail_60e1(1 / 40), y_max=0.01, dy=1e-4)
    m = np.abs(t.y) <= 5e-3
    slope = np.polyfit(t.y[m], t.delta_r[m], 1)[0]
    # 2 gamma, plus the roll of the wheelset moving the contact (r phi ~ 3 % for a
    # 0.05 cone at e0 = 0.75 m) and along the R300 crown
    assert slope == pytest.approx(2 * 0.05, rel=0.06)
    assert t.flange_contact_onset() > 5e-3


def test_60e1_head_matches_the_en13674_drawing_construction():
    # EN 13674-1 60E1 head as drawn: R300 crown to the 20.456 mm chord, R80 to the
    # 52.053 mm chord, R13 to the 72.0 mm head width, then the 1:20 flank, each arc
    # tangent to the previous one (the construction GENSYS documents for UIC60)
    from ttb_env.contact.profiles import rail_head_60e1_mm
    r1, r2, r3 = 300.0, 80.0, 13.0
    x1, x2, x3 = 20.456 / 2, 52.053 / 2, 72.0 / 2
    f1 = math.asin(x1 / r1)
    c2 = ((r1 - r2) * math.sin(f1), r1 - (r1 - r2) * math.cos(f1))
    f2 = math.asin((x2 - c2[0]) / r2)
    c3 = (c2[0] + (r2 - r3) * math.sin(f2), c2[1] - (r2 - r3) * math.cos(f2))

    def drawn(y):
        if y <= x1:
            return r1 - math.sqrt(r1**2 - y**2)
        if y <= x2:
            return c2[1] - math.sqrt(r2**2 - (y - c2[0]) ** 2)
        return c3[1] - math.sqrt(r3**2 - (y - c3[0]) ** 2)

    y = np.linspace(0.0, x3 - 0.05, 1500)
    ours = rail_head_60e1_mm(y)
    assert np.abs(ours - [drawn(v) for v in y]).max() < 0.05          # mm
    assert np.array_equal(ours, rail_head_60e1_mm(-y))                   # symmetric head
    # 72 mm head: the flank starts at +-36.0 mm about 14.3 mm below the crown and falls
    # 1:20 from the vertical; the surface slope is continuous (tangent arcs)
    yf = np.array([36.0, 37.0, 38.0])
    np.testing.assert_allclose(np.diff(rail_head_60e1_mm(yf)), 20.0, rtol=1e-9)
    assert rail_head_60e1_mm(36.0) == pytest.approx(14.3, abs=0.05)
    from ttb_env.contact.profiles import _A2, _head_geometry
    y1, _, y2, _, y3, _ = _head_geometry(_A2)
    e = 1e-6
    for yb in (y1, y2, y3):
        left = (rail_head_60e1_mm(yb) - rail_head_60e1_mm(yb - e)) / e
        right = (rail_head_60e1_mm(yb + e) - rail_head_60e1_mm(yb)) / e
        assert right == pytest.approx(left, rel=2e-3, abs=1e-5), yb      # no kink


def test_named_pairs_conicity():
    new, worn = named_table("new"), named_table("worn")
    # new S1002 on 60E1 1:20 (1435 / 1360 mm): the canted crown puts the contact of the
    # centred wheelset 13.5 mm outside the tape circle (750 mm), on the flattest part of
    # S1002 (slope 0.009), so the conicity is that slope at every amplitude; the case
    # study's "about 0.05" is not reachable (see the pairs module and the next test)
    i0 = int(np.argmin(np.abs(new.y)))
    assert new.Yc[i0, 0, 0] * 1e3 == pytest.approx(763.5, abs=0.5)
    for amp_mm, ref in ((1, 0.0090), (2, 0.0091), (3, 0.0094), (4, 0.0097)):
        assert new.conicity(amp_mm * 1e-3) == pytest.approx(ref, abs=0.001), amp_mm
    # case A's worn pair on case A's track (new-0.05's): its band slope is calibrated to
    # 0.150 at 3 mm (scripts/calibrate_worn_pair.py); the straight band holds it from 1
    # to 5 mm (a cone on a convex head), and the flange comes 0.4 mm earlier than new
    for amp_mm in (1, 2, 3, 4, 5):
        assert worn.conicity(amp_mm * 1e-3) == pytest.approx(0.150, abs=0.001), amp_mm
    assert worn.flange_contact_onset() * 1e3 == pytest.approx(8.48, abs=0.03)
    assert named_table("new-0.05").flange_contact_onset() * 1e3 == pytest.approx(8.90, abs=0.03)
    # S1002 / UIC60 1:40 at 1435 / 1360 mm: 0.15 to 0.25 in the literature
    assert named_table("mbench").conicity(3e-3) == pytest.approx(0.18, abs=0.02)


def test_new_pair_conicity_stays_low_over_the_standard_gauge_and_back_to_back():
    # the assumed values a calibration could change: gauge as new track is laid and
    # measured (1435-1437 mm) and the EN 13260 back-to-back range (1357-1363 mm); at the
    # corners that move the contact most, the conicity stays far below 0.05 - 0.01
    for gauge, fb, ref in ((1.437, 1.357, 0.0092), (1.435, 1.363, 0.0105)):
        t = contact_table(s1002_wheel(0.46, fb), rail_60e1(1 / 20, gauge), y_max=0.008, dy=5e-5)
        assert t.conicity(3e-3) == pytest.approx(ref, abs=0.001), (gauge, fb)
        assert t.conicity(3e-3) < 0.015


def test_hertz_sphere_on_plane_and_ellipse_orientation():
    Es = effective_modulus(2.1e11, 0.28)
    R, N = 0.05, 1e4
    h = hertz(1 / (2 * R), 1 / (2 * R), Es)
    a, b = h.semi_axes(N)
    assert a == pytest.approx((3 * N * R / (4 * Es)) ** (1 / 3), rel=1e-10) and b == pytest.approx(a)
    delta = (N / h.C_H) ** (2 / 3)
    assert delta == pytest.approx(a**2 / R, rel=1e-10)
    from ttb_env.contact.hertz import max_pressure
    assert max_pressure(N, a, b) == pytest.approx((6 * N * Es**2 / (math.pi**3 * R**2)) ** (1 / 3),
                                                  rel=1e-10)
    # the longer semi-axis lies along the smaller curvature: a 0.46 m wheel on a R300
    # crown (A < B) has its long axis a in the rolling direction
    h2 = hertz(1 / (2 * 0.46), 1 / (2 * 0.3), Es)
    a2, b2 = h2.semi_axes(1e5)
    assert a2 > b2
    # classic m, n coefficients at cos(theta) = |B-A|/(A+B) = 0.5 (theta = 60 deg):
    # m = 1.486, n = 0.717 (tabulated to 3 digits)
    A, B = 1.0, 3.0
    h3 = hertz(A, B, Es)
    a3, b3 = h3.semi_axes(N)
    k = (1 - 0.28**2) / (math.pi * 2.1e11)
    base = (3 * math.pi * N * 2 * k / (4 * (A + B))) ** (1 / 3)
    assert a3 / base == pytest.approx(1.486, rel=3e-3) and b3 / base == pytest.approx(0.717, rel=3e-3)
    with pytest.raises(ValueError):
        hertz(-1.0, 1.0, Es)


def test_kalker_table_and_fastsim_limits():
    assert kalker_coefficients(1.0, 0.25) == pytest.approx((4.12, 3.67, 1.47))
    assert kalker_coefficients(2.0, 0.25) == pytest.approx((5.10, 4.90, 2.62))
    G, a, b, N = 8.2e10, 6e-3, 5e-3, 1e5
    c11, c22, _ = kalker_coefficients(a / b, 0.25)
    fx = fastsim(1e-5, 0.0, 0.0, a, b, N, 0.3, G, 0.25, n=40)[0]
    fy = fastsim(0.0, 1e-5, 0.0, a, b, N, 0.3, G, 0.25, n=40)[1]
    # small creep: FASTSIM reproduces linear theory (second-order convergence in n)
    assert fx == pytest.approx(-G * a * b * c11 * 1e-5, rel=5e-4)
    assert fy == pytest.approx(-G * a * b * c22 * 1e-5, rel=5e-4)
    # full slip: mu N
    assert abs(fastsim(0.01, 0.0, 0.0, a, b, N, 0.3, G, 0.25)[0]) == pytest.approx(0.3 * N, rel=3e-3)
    # SHE: linear for small forces, mu N at and beyond beta = 3
    assert she_saturation(1.0, 0.0, 1e6) == pytest.approx(1.0, rel=1e-5)
    assert she_saturation(3e4, 4e4, 1e4) * 5e4 == pytest.approx(1e4)


def test_user_profile_file(tmp_path):
    p = tmp_path / "w.csv"
    s = np.linspace(680, 810, 200)
    rows = "\n".join(f"{a},{460 - 0.05 * (a - 750)}" for a in s)
    p.write_text(f"# kind = wheel\ns_mm,value_mm\n{rows}\n")
    prof = read_profile_csv(p)
    assert prof.kind == "wheel" and prof.value[0] == pytest.approx(0.46 + 0.05 * 0.07)
    bad = tmp_path / "bad.csv"
    bad.write_text("s_mm,value_mm\n1,2\n")
    with pytest.raises(ValueError, match="kind"):
        read_profile_csv(bad)


@pytest.mark.parametrize("c_n", [0.0, 7.5e4])
def test_kernel_forces_are_continuous_in_y_with_contact_damping(c_n):
    # the coupling iteration needs forces continuous in the wheelset's lateral position;
    # with a lateral velocity and contact damping, across every table point from the
    # tread to deep flange contact (the contact-point jumps included)
    import math

    from ttb_env.contact import named_table
    from ttb_env.contact.kernel import (ContactForces, WheelsetMotion, contact_law,
                                        static_approach, wheel_rail_forces)

    t = named_table("new")
    law = contact_law(t, mu=0.3, v_min=0.1, damping=c_n)
    Q0 = np.array([70e3])
    a0 = static_approach(t, Q0)
    dy = float(t.y[1] - t.y[0])
    z22 = np.zeros((1, 2, 2))

    def forces(y, yd=0.2):
        qw = np.array([[y, 0.0, 0.0, 0.0, 0.0]])
        vw = np.array([[yd, 0.0, 0.0, -40.0 / t.r0, 0.0]])
        out = ContactForces(np.zeros((1, 5)), np.zeros((1, 2, 4)), np.zeros((1, 2, 2)),
                            np.zeros(1, np.int64))
        wheel_rail_forces(law, a0, WheelsetMotion(qw, vw, z22, z22, np.zeros(1)), 40.0, out)
        return out.gen[0]

    eps = 1e-10
    worst = 0.0
    for k in range(int(round((0.0 - t.y[0]) / dy)), int(round((0.0085 - t.y[0]) / dy))):
        yk = float(t.y[0] + k * dy)
        f = [forces(yk + m * eps) for m in (-3, -1, 1, 3)]
        jump = np.abs(f[2] - f[1]).max()
        local = max(np.abs(f[1] - f[0]).max(), np.abs(f[3] - f[2]).max())
        worst = max(worst, jump - local)
    # continuous: across a table point the forces change as they do over the same
    # distance inside an interval (on the flange, 1e10 N/m x 2e-10 m ~ 10 N); a jump of
    # the damping force would be c_n * 0.2 m/s * (change of slope), ~1e5 N
    assert worst < 1e-3 * 70e3 * 1e-3, worst
    assert math.isfinite(worst)


@pytest.mark.xfail(strict=True, reason=(
    "Kalker's table (3 digits) and the asymptotic formulas do not join: at a/b = 0.1 "
    "C11, C22, C23 jump by 0.6, 2.1 and 5.2 %, at a/b = 10 by 3.7, 2.4 and 0.1 %; "
    "26 % of the case-A table's patches (a/b up to 24) use the a >> b asymptote, so the "
    "creep coefficients jump along y where a/b crosses 10. Joining them moves every "
    "run's numbers (a SOLVER_VERSION bump and a rebuild of the bundled surrogates): "
    "issue 20's closing note"))
@pytest.mark.parametrize("edge", [0.1, 10.0])
def test_kalker_coefficients_are_continuous_where_the_asymptotes_take_over(edge):
    # either side of the switch, 1e-6 apart in a/b: the coefficients' own change over
    # that step is ~1e-6 relative, so a joint within 1e-4 is continuous
    inside = kalker_coefficients(edge, 0.25)
    outside = kalker_coefficients(edge * (1 - 1e-6) if edge < 1 else edge * (1 + 1e-6), 0.25)
    np.testing.assert_allclose(inside, outside, rtol=1e-4)
