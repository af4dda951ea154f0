"""The Chinese network's LMA wheel and 60N rail (``ttb_env.contact.chinese_profiles``)
against their arc definitions and published measures, and their pairs ``lma-60n`` and
``s1002cn-60n`` (``ttb_env.contact.pairs``)."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ttb_env.contact.chinese_profiles import (LMA_ELEMENTS, RAIL_60N_ELEMENTS, Arc, element_joints,
                                              lma_wheel, lma_wheel_z_mm, rail_60n,
                                              rail_head_60n_mm)

# End points: the tables give the joints' y to 4 decimals (60N's last to 2) and the arc
# centres to 4, so a joint may sit up to 5e-5 mm off the exact construction; along the
# LMA's 70 deg flank (slope 2.75) that is 1.4e-4 mm of z, plus 5e-5 mm from a rounded
# centre: 2e-4 mm bounds every end-point mismatch (the largest found: 1.0e-4 mm, at
# the flank / R14 joint).
DZ_MM = 2e-4
# Directions: a centre 5e-5 mm off tilts the normal of the smallest arc (R12) by
# 5e-5 / 12 rad = 2.4e-4 deg; 5e-4 deg bounds the joints the definition makes tangent
# (the largest found: 2.1e-4 deg, R14 / R90).
DANGLE_DEG = 5e-4
# the LMA's two corners by definition: 1:40 to 1:15 cone, 1:15 cone to the 45 deg chamfer
LMA_KINKS = {30.0: math.degrees(math.atan(1 / 40) - math.atan(1 / 15)),
             60.0: math.degrees(math.atan(1 / 15) - math.pi / 4)}


def _eval_both_sides(f, y, eps=1e-9):
    return float(f(y - eps)), float(f(y + eps))


@pytest.mark.parametrize("elements, f, kinks", [
    (LMA_ELEMENTS, lma_wheel_z_mm, LMA_KINKS),
    (RAIL_60N_ELEMENTS, rail_head_60n_mm, {}),
], ids=["LMA", "60N"])
def test_every_joint_is_continuous_and_tangent_where_defined(elements, f, kinks):
    joints = element_joints(elements)
    assert len(joints) == len(elements) - 1
    for j in joints:
        y = j["y"]
        assert j["gap_mm"] == 0.0, j                      # the ranges follow each other
        assert abs(j["dz_mm"]) < DZ_MM, j                 # continuity of the elements
        # the evaluated profile jumps by no more across the joint
        left, right = _eval_both_sides(f, y)
        assert abs(right - left) < DZ_MM + 1e-6, j
        if y in kinks:
            assert j["dangle_deg"] == pytest.approx(kinks[y], abs=1e-9), j
        elif j["right"] == "side face 1:20":
            # R8 meets the nearly vertical 1:20 face: its tangent point (slope 20) is
            # 8e-5 mm before the 35.40 given (2 decimals), where R8 turns 2.5 rad/mm
            # (1 / (R cos)), so the direction jumps 0.0117 deg; the tangent point is
            # within the rounding of the joint
            r8 = elements[-2][3]
            y_t = r8.yc + r8.R * 20 / math.sqrt(401)
            assert abs(y_t - y) < 1e-4
            assert abs(j["dangle_deg"]) < 0.02, j
        else:
            assert abs(j["dangle_deg"]) < DANGLE_DEG, j


def test_the_tangent_arcs_have_their_centres_at_the_radius_difference():
    # internally tangent arcs: the centres lie R1 - R2 apart (the 4-digit centres: 1e-4 mm)
    def arcs(elements):
        return [e for *_, e in elements if isinstance(e, Arc)]
    for a, b in zip(arcs(LMA_ELEMENTS)[:3], arcs(LMA_ELEMENTS)[1:3]):      # R25 R12 R15
        assert math.hypot(a.yc - b.yc, a.zc - b.zc) == pytest.approx(abs(a.R - b.R), abs=1e-4)
    for a, b in zip(arcs(LMA_ELEMENTS)[3:], arcs(LMA_ELEMENTS)[4:]):       # R14 R90 R450
        assert math.hypot(a.yc - b.yc, a.zc - b.zc) == pytest.approx(abs(a.R - b.R), abs=1e-4)
    rail = arcs(RAIL_60N_ELEMENTS)
    for a, b in zip(rail, rail[1:]):                                          # R200 R60 R16 R8
        assert math.hypot(a.yc - b.yc, a.zc - b.zc) == pytest.approx(abs(a.R - b.R), abs=1e-4)


def test_lma_flange_height_and_thickness():
    # published: flange height 28 mm; thickness from the back face (y = -70) 32.90 /
    # 31.97 / 31.25 mm at 10 / 12 / 14 mm above the rolling-circle level; a value given
    # to 0.01 mm is met within its rounding, 0.005 mm
    y = np.linspace(-70.0, 65.0, 1_350_001)
    z = lma_wheel_z_mm(y)
    assert z.max() - float(lma_wheel_z_mm(0.0)) == pytest.approx(28.0, abs=0.005)
    assert y[np.argmax(z)] == pytest.approx(-54.0, abs=1e-3)
    for h, ref in ((10.0, 32.90), (12.0, 31.97), (14.0, 31.25)):
        # the flange's field-side face, from its top (-54) to the flange root
        yf = brentq(lambda v: float(lma_wheel_z_mm(v)) - h, -54.0, -28.4709, xtol=1e-12)
        assert yf + 70.0 == pytest.approx(ref, abs=0.005), h
    # tread: 1:40 cone from 4.25 mm, 1:15 from 30 mm, the chamfer from 60 mm
    assert np.diff(lma_wheel_z_mm([10.0, 20.0]))[0] == pytest.approx(-0.25, abs=1e-12)
    assert np.diff(lma_wheel_z_mm([40.0, 55.0]))[0] == pytest.approx(-1.0, abs=1e-12)
    with pytest.raises(ValueError, match="LMA"):
        lma_wheel_z_mm(-71.0)


def test_60n_head_width_and_symmetry():
    half = brentq(lambda v: float(rail_head_60n_mm(v)) - 16.0, 30.0, 36.18, xtol=1e-12)
    assert 2 * half == pytest.approx(70.98, abs=0.005)          # published: 70.98 mm
    y = np.linspace(0.0, 36.18, 5001)
    assert np.array_equal(rail_head_60n_mm(y), rail_head_60n_mm(-y))
    assert float(rail_head_60n_mm(0.0)) == 0.0
    assert float(rail_head_60n_mm(36.18)) == pytest.approx(29.801474, abs=1e-9)
    with pytest.raises(ValueError, match="60N"):
        rail_head_60n_mm(36.5)


def test_lma_is_placed_as_s1002():
    # rolling circle 70 mm outside the flange back: s = flange_back_distance/2 + 0.070
    for r0, fb in ((0.46, 1.353), (0.43, 1.360)):
        w = lma_wheel(r0, fb)
        assert w.kind == "wheel" and w.name == "LMA"
        s_rc = 0.5 * fb + 0.070
        assert w.s[0] == pytest.approx(0.5 * fb, abs=1e-12)                     # flange back
        # the R450's 4-digit centre puts the rolling circle 7.6e-5 mm below r0
        assert np.interp(s_rc, w.s, w.value) == pytest.approx(r0, abs=1e-7)
        i = int(np.argmax(w.value))
        assert w.s[i] == pytest.approx(s_rc - 0.054, abs=2e-5)                   # flange top
        assert w.value[i] == pytest.approx(r0 + 0.028, abs=1e-9)


def _canted_head_offsets(inclination):
    """The top and the head's centre line (y = 0) of the head rotated by
    atan(inclination), from its gauge point (16 mm below the top), from the head function
    alone (mm): (s_top - s_gauge, s_centre - s_gauge)."""
    b = math.atan(inclination)
    y = np.linspace(-36.18, 36.18, 400_001)
    zu = -rail_head_60n_mm(y)
    s, z = math.cos(b) * y - math.sin(b) * zu, math.sin(b) * y + math.cos(b) * zu
    z = z - z.max()
    s_top = s[np.argmax(z)]
    inner = s < s_top
    s_g = np.interp(-16.0, z[inner], s[inner])
    return s_top - s_g, 0.0 - s_g


@pytest.mark.parametrize("inclination", [0.0, 1 / 40, 1 / 20])
def test_60n_is_canted_and_placed_by_its_gauge_point(inclination):
    gauge = 1.435
    rail = rail_60n(inclination, gauge=gauge, gauge_height=0.016)
    assert rail.kind == "rail"
    assert rail.value.max() == pytest.approx(0.0, abs=1e-9)                      # top at 0
    i_top = int(np.argmax(rail.value))
    inner = rail.s < rail.s[i_top]
    # the innermost point 16 mm below the top is at gauge / 2; at 1:20 the cant makes
    # the 1:20 side face vertical, which the sampled profile (2e-5 m steps) crosses in
    # one step, so the point is found within that step there
    tol = 2e-5 if inclination == 1 / 20 else 1e-6
    assert np.interp(-0.016, rail.value[inner], rail.s[inner]) == pytest.approx(gauge / 2,
                                                                                  abs=tol)
    # the top, relative to the gauge point, where the rotated head has it (the crown
    # is flat: 0.05 mm); upright that is the half-width, 35.49 mm
    offset = (rail.s[i_top] - gauge / 2) * 1e3
    top_ref, centre_ref = _canted_head_offsets(inclination)
    assert offset == pytest.approx(top_ref, abs=0.05)
    if inclination == 0.0:
        assert offset == pytest.approx(70.98 / 2, abs=0.05)
    else:
        # canted inward: the crown moves towards the field side (R200 sin(beta): 5.0 mm
        # at 1:40), and the surface at the head's centre line rises towards the field
        # side at the cant, tan(beta) (the R200 crown bends it 1e-4 over a 0.02 mm step)
        assert offset > 70.98 / 2 + 4.0
        s_c = gauge / 2 + centre_ref * 1e-3
        assert np.interp(s_c, rail.s, np.gradient(rail.value, rail.s)) == pytest.approx(
            inclination, abs=2e-4)
    # the default is the Chinese placement
    assert np.array_equal(rail_60n().value, rail_60n(1 / 40, 1.435, 0.016).value)


def test_the_pairs_are_registered_with_the_chinese_geometry():
    from ttb_env.contact.pairs import PAIRS
    from ttb_env.registry import PROFILE_PAIRS
    from ttb_env.scenario import schema_rows

    allowed = {r["key"]: r["allowed"] for r in schema_rows()}["contact.profile"]
    for name, wheel in (("lma-60n", "LMA"), ("s1002cn-60n", "S1002CN")):
        assert name in PROFILE_PAIRS and name in PAIRS and name in allowed
        p = PROFILE_PAIRS[name]
        assert (p.wheel, p.rail, p.inclination, p.gauge_mm, p.back_to_back_mm) == (
            wheel, "60N", "1:40", 1435.0, 1353.0)
        assert "chinese-network.md" in p.note
        w, r = p.profiles()
        # wheel: rolling circle 1353/2 + 70 mm out; rail: gauge 16 mm below the top
        assert w.s[0] == pytest.approx(0.6765, abs=1e-12)
        top = int(np.argmax(r.value))
        assert np.interp(-0.016, r.value[:top], r.s[:top]) == pytest.approx(0.7175, abs=1e-6)
    # S1002CN is the S1002 shape on the 1353 mm wheelset
    from ttb_env.contact.profiles import s1002_wheel
    w, _ = PROFILE_PAIRS["s1002cn-60n"].profiles()
    ref = s1002_wheel(0.46, 1.353)
    assert w.name == "S1002CN"
    assert np.array_equal(w.s, ref.s) and np.array_equal(w.value, ref.value)


@pytest.mark.parametrize("name, conicity_3mm, onset_mm", [
    ("lma-60n", 0.029, 9.62), ("s1002cn-60n", 0.023, 10.08)])
def test_the_pairs_build_tables_with_flange_contact_beyond_3_mm(name, conicity_3mm, onset_mm):
    from ttb_env.contact import LEFT, RIGHT, named_table

    t = named_table(name)
    for side in (LEFT, RIGHT):
        onset = t.flange_contact_onset(side=side)
        assert math.isfinite(onset) and onset > 3e-3
        assert onset * 1e3 == pytest.approx(onset_mm, abs=0.1)       # values of the pairs
    for amp in (1e-3, 2e-3, 3e-3, 4e-3):
        assert math.isfinite(t.conicity(amp)) and 0.0 < t.conicity(amp) < 0.1
    # the low conicity of new wheels on 60N (pairs.py's table)
    assert t.conicity(3e-3) == pytest.approx(conicity_3mm, abs=0.002)


def test_a_bad_back_to_back_distance_is_refused_naming_the_key():
    from ttb_env.contact.pairs import ProfilePair, back_to_back_range_mm
    from ttb_env.scenario import ScenarioError, load

    # Chinese wheelsets: TB/T's 1353 +- 3 mm; EN wheelsets keep EN 13260's 1360 +- 3 mm
    with pytest.raises(ValueError, match=r"contact\.back_to_back_mm = 1360\.0: must be >= 1350 "
                                         r"and <= 1356 \(mm\)"):
        ProfilePair("LMA", "60N", "1:40", 1435.0, 1360.0)
    with pytest.raises(ValueError, match=r"contact\.back_to_back_mm = 1353\.0: must be >= 1357"):
        ProfilePair("S1002", "60N", "1:40", 1435.0, 1353.0)
    assert back_to_back_range_mm(ProfilePair("S1002CN", "60E1", "1:40", 1435.0, 1350.0)) == (
        1350.0, 1356.0)
    with pytest.raises(ScenarioError, match=r"contact\.back_to_back_mm = 1349\.0: must be >= 1350"):
        load("sea-bridge-ship-impact", ["contact.profile='lma-60n'",
                                        "contact.back_to_back_mm=1349"])
    with pytest.raises(ScenarioError, match=r"contact\.back_to_back_mm = 1357\.0: must be >= 1350 "
                                            r"and <= 1356"):
        load("sea-bridge-ship-impact", ["contact.profile='s1002cn-60n'",
                                        "contact.back_to_back_mm=1357"])
    # a change inside TB/T's range is taken
    from ttb_env.contact.pairs import pair_for
    s = load("sea-bridge-ship-impact", ["contact.profile='lma-60n'", "contact.back_to_back_mm=1355",
                                        "contact.gauge_mm=1437"])
    name, pair = pair_for(s.contact)
    assert (pair.wheel, pair.rail, pair.gauge_mm, pair.back_to_back_mm) == (
        "LMA", "60N", 1437.0, 1355.0)
