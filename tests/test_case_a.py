"""Case A (sea-crossing bridge, vessel impact): ROM vs full order, and the full order
vs an independent OpenSeesPy model of the same published data."""
import numpy as np
import pytest

from conftest import BRIDGE_ONLY

from rom import modal_analysis
from ttb_env.bridge import build_bridge
from ttb_env.scenario import load
from ttb_env.simulation import impact_force, run_bridge

SHAPES = ("barge", "bulb")


@pytest.mark.parametrize("shape", SHAPES)
def test_reduced_matches_full_order_for_40MN_impact(shape):
    s = load("sea-bridge-ship-impact", [*BRIDGE_ONLY, f"event.type='{shape}'", "event.peak_force_MN=40"])
    full = run_bridge(s, "full").result
    red = run_bridge(s, "reduced").result
    for name in ("deck_x240", "impact_point"):
        pf = np.abs(full.sensor(name)["disp"][:, 1]).max()
        pr = np.abs(red.sensor(name)["disp"][:, 1]).max()
        # 2 % (issue): default cutoff plus static correction
        assert pr == pytest.approx(pf, rel=0.02), name
    assert run_bridge(s, "reduced").summary["structure"]["n_modes"] < 0.2 * full.disp.shape[0]


def _opensees():
    pytest.importorskip("openseespy.opensees", reason="OpenSeesPy is in the dev extra")
    import opensees_bridge
    return opensees_bridge


def test_first_ten_frequencies_match_opensees():
    osb = _opensees()
    # lumped mass on both sides: OpenSees' consistent beam mass uses rho*J for the
    # torsional inertia where the toolkit uses rho*(Iy+Iz); lumped translational mass
    # plus explicit nodal torsional inertia is the same discrete model in both codes
    s = load("sea-bridge-ship-impact", [*BRIDGE_ONLY, "bridge.mass='lumped'"])
    osb.build(s, impact_height=13.0)
    f_os = osb.frequencies(10)
    f = modal_analysis(build_bridge(s.bridge, {3: [13.0]}), n_modes=10).frequencies_hz
    np.testing.assert_allclose(f, f_os, rtol=1e-2)          # the 1 %
    # same discretisation, so what remains is eigen-solver round-off
    np.testing.assert_allclose(f, f_os, rtol=1e-6)


@pytest.mark.parametrize("shape", SHAPES)
def test_full_order_transient_matches_opensees(shape):
    osb = _opensees()
    s = load("sea-bridge-ship-impact", [*BRIDGE_ONLY, "bridge.mass='lumped'", f"event.type='{shape}'",
                                        "solver.duration_s=4.0"])
    tags = osb.build(s, impact_height=13.0)
    deck, imp = tags["deck"][240.0], tags["pier"][3][13.0]
    t, h = osb.transient(s, impact_force(s), s.solver.dt_s, s.solver.duration_s, imp, [deck, imp])
    res = run_bridge(s, "full").result
    for name, node in (("deck_x240", deck), ("impact_point", imp)):
        ours, ref = res.sensor(name)["disp"][:, 1], h[node]
        assert np.abs(ours).max() == pytest.approx(np.abs(ref).max(), rel=0.03)   # issue: 3 %
        # identical model and integrator: the whole history agrees to round-off
        assert np.abs(ours - ref).max() < 1e-6 * np.abs(ref).max()
