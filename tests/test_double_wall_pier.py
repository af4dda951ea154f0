"""Case E's combined double thin-walled pier (``rigid_frame.main_pier_type =
'double_wall'``): its section constants, the schema's checks, the builder's geometry,
and the frame's longitudinal stiffness growing with the pier-bottom length w."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as sla

from ttb_env.bridge.sections import rectangular_hollow, solid_rectangle
from ttb_env.scenario import ScenarioError, load
from ttb_env.simulation import compile_bridge

CASE_E = "rigid-frame-pier-stiffness"


def test_section_constants():
    # the centre-line (thin-walled) model of a rectangular hollow section against the
    # exact solid-minus-void second moments: they differ by the walls' own terms of
    # order (t / D)^2 (0.5 % here); a solid rectangle is exact, and its torsion constant
    # is Roark's (a square: 0.1406 a^4)
    B, D, t = 8.0, 12.0, 0.8
    c = rectangular_hollow(B, D, t)
    exact_long = (B * D**3 - (B - 2 * t) * (D - 2 * t) ** 3) / 12
    exact_lat = (D * B**3 - (D - 2 * t) * (B - 2 * t) ** 3) / 12
    assert c.A == pytest.approx(B * D - (B - 2 * t) * (D - 2 * t), rel=1e-12)
    assert c.I_vertical == pytest.approx(exact_long, rel=2 * (t / D) ** 2)
    assert c.I_lateral == pytest.approx(exact_lat, rel=2 * (t / B) ** 2)
    w = solid_rectangle(8.0, 1.8)
    assert w.I_vertical == pytest.approx(8.0 * 1.8**3 / 12) and w.A == pytest.approx(14.4)
    assert solid_rectangle(2.0, 2.0).J == pytest.approx(0.1406 * 16, rel=2e-3)
    with pytest.raises(ValueError, match="fills"):
        rectangular_hollow(1.0, 5.0, 1.0)


@pytest.mark.parametrize("sets, match", [
    (["bridge.pier_bottom_length_m=0.0"], "needs its bottom length"),
    (["bridge.pier_bottom_length_m=10.0"], "must stand on the lower part"),
    (["bridge.rigid_frame.double_wall.lower_height_m=80.0"], "leaves no wall"),
    (["sensors[3].z_m=60.0"], "hollow lower part"),
    (["bridge.rigid_frame.main_pier_type='hollow'"], "only for"),
])
def test_bad_double_wall_input_is_refused(sets, match):
    with pytest.raises(ScenarioError, match=match):
        load(CASE_E, sets)


def _girder_compliance(w: float) -> tuple[float, object]:
    """Longitudinal displacement of the girder over pier 7 under a unit longitudinal
    force there (m/N), on the full FE frame."""
    s = load(CASE_E, [f"bridge.pier_bottom_length_m={w}"])
    cb = compile_bridge(s, "full")
    fe = cb.fe
    row = fe.node_matrix(fe.named_nodes["pier7_top"])[0]
    f = np.asarray(row.todense()).ravel()
    u = sla.spsolve(fe.K.tocsc(), f)
    return float((row @ u)[0]), cb


def test_the_walls_meet_the_girder_and_w_stiffens_the_frame():
    c12, cb = _girder_compliance(12.0)
    fe, s = cb.fe, cb.scenario
    xp = s.bridge.support_x_m[7]
    half = 0.5 * s.bridge.rigid_frame.double_wall.wall_spacing_m
    deck_x = {round(float(fe.coords[n][0]), 6) for e in fe.lines["deck"] for n in
              (fe.beams[e].i, fe.beams[e].j)}
    for d in (-half, half):
        assert round(xp + d, 6) in deck_x                 # a girder node over each wall
    for j in (1, 2):
        top = fe.beams[fe.lines[f"pier7_wall{j}"][-1]].j
        assert fe.coords[top][2] == pytest.approx(s.bridge.deck_z_m)
    # a longer pier bottom stiffens the frame longitudinally (the hollow lower part's
    # bending stiffness grows with w^3, the walls stay)
    c16, _ = _girder_compliance(16.0)
    c20, _ = _girder_compliance(20.0)
    assert c12 > c16 > c20 > 0
