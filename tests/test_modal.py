"""Modal analysis and the reduced operator."""
import numpy as np
import pytest

from conftest import BRIDGE_ONLY

from rom import ModalReductor, default_cutoff_hz, modal_analysis
from ttb_env.bridge import build_bridge
from ttb_env.scenario import load
from ttb_env.solver import FullOrderStructure


@pytest.fixture(scope="module")
def small_frame():
    # a coarse case-A bridge: few enough dofs to keep *every* mode densely
    s = load("sea-bridge-ship-impact", [*BRIDGE_ONLY, "bridge.deck.element_length_m=40",
                                        "bridge.pier.element_length_m=19"])
    return build_bridge(s.bridge)


def test_modes_are_mass_orthonormal_and_complete(small_frame):
    fe = small_frame
    b = modal_analysis(fe, n_modes=fe.n_dof - 1)
    phi = b.shapes
    np.testing.assert_allclose(phi.T @ (fe.M @ phi), np.eye(b.n_modes), atol=1e-8)
    np.testing.assert_allclose(phi.T @ (fe.K @ phi), np.diag(b.omega**2),
                               atol=1e-8 * b.omega.max()**2)
    # with (almost) every mode kept the effective masses add up to the total mass
    # (one missing mode: the highest, a local rotation mode with no translational mass)
    np.testing.assert_allclose(b.cumulative_fraction[-1], 1.0, rtol=1e-6)


def test_default_cutoff_rule():
    assert default_cutoff_hz(np.array([0.4, 0.5, 0.9])) == 30.0
    assert default_cutoff_hz(np.array([25.0, 28.0, 29.0])) == 37.5
    assert default_cutoff_hz(np.array([10.0, 12.0, 40.0])) == 40.0


def test_case_a_cutoff_and_dominant_directions(case_a):
    fe = build_bridge(case_a.bridge, {3: [13.0]})
    b = modal_analysis(fe)
    assert b.cutoff_hz == 30.0 and b.frequencies_hz.max() <= 30.0
    assert b.n_modes > 50
    # the first lateral deck mode carries most of the lateral mass
    i = int(np.argmax(b.effective_mass_fraction[:, 1]))
    assert b.dominant[i] == "lateral" and b.effective_mass_fraction[i, 1] > 0.5
    assert set(b.dominant) >= {"longitudinal", "lateral", "vertical", "torsional"}
    assert b.cumulative_fraction[-1, 1] > 0.95


def test_mode_shape_evaluation_matches_nodal_values(case_a):
    fe = build_bridge(case_a.bridge)
    b = modal_analysis(fe, n_modes=8)
    node = fe.named_nodes["pier3_top"]
    # deck at x = 240 m is a node: shape functions must return the nodal entries
    deck_node = next(i for i, c in enumerate(fe.coords) if np.allclose(c, [240, 0, 38])
                     and i != node)
    vals = b.evaluate(fe, "deck", 240.0)
    np.testing.assert_allclose(vals, fe.node_matrix(deck_node) @ b.shapes, atol=1e-14)


def test_reduced_damping_is_projected_and_non_proportional(case_a):
    fe = build_bridge(case_a.bridge, {3: [13.0]})
    red = ModalReductor(n_modes=30).reduce(FullOrderStructure(fe))
    C = red.C
    off = C - np.diag(np.diag(C))
    # foundation and bearing dampers couple the modes
    assert np.abs(off).max() > 1e-3 * np.abs(np.diag(C)).max()
    np.testing.assert_allclose(C, red.basis.shapes.T @ (fe.C @ red.basis.shapes))


def test_static_correction_recovers_exact_static_response(case_a):
    fe = build_bridge(case_a.bridge, {3: [13.0]})
    red = ModalReductor(n_modes=20).reduce(FullOrderStructure(fe))
    from ttb_env.events import impact_pattern
    P = impact_pattern(fe, 3, 13.0, "lateral")[:, None]
    exact = np.linalg.solve(fe.K.toarray(), P)
    q = np.linalg.solve(red.K, red.to_generalized(P))
    np.testing.assert_allclose(red.expand(q) + red.static_residual(P), exact,
                               atol=1e-9 * np.abs(exact).max())


def test_bad_mode_count_is_rejected(case_a):
    fe = build_bridge(case_a.bridge)
    with pytest.raises(ValueError, match="n_modes"):
        modal_analysis(fe, n_modes=0)
