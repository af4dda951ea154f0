"""Long verification runs (``-m slow``): mesh and time-step convergence of case A.

CI runs them once with ``TTB_SLOW_REDUCED=1`` (shorter record, one mesh refinement).
"""
import numpy as np
import pytest

from conftest import BRIDGE_ONLY

from conftest import SLOW_REDUCED
from rom import modal_analysis
from ttb_env.bridge import build_bridge
from ttb_env.scenario import load
from ttb_env.simulation import run_bridge

pytestmark = pytest.mark.slow


def test_case_a_frequencies_converge_with_mesh():
    sizes = (4.0, 2.0) if SLOW_REDUCED else (4.0, 2.0, 1.0)
    freqs = []
    for h in sizes:
        s = load("sea-bridge-ship-impact", [*BRIDGE_ONLY, f"bridge.deck.element_length_m={h}",
                                            f"bridge.pier.element_length_m={h / 2}"])
        freqs.append(modal_analysis(build_bridge(s.bridge, {3: [13.0]}), n_modes=30).frequencies_hz)
    # the default mesh (first entry) is within 0.5 % of the finest for the first 30 modes
    np.testing.assert_allclose(freqs[0], freqs[-1], rtol=5e-3)


@pytest.mark.parametrize("shape", ["barge", "bulb"])
def test_case_a_impact_converges_in_dt(shape):
    dur = 3.0 if SLOW_REDUCED else 10.0
    peaks = []
    for dt in (0.005, 0.0025):
        s = load("sea-bridge-ship-impact", [*BRIDGE_ONLY, f"event.type='{shape}'", f"solver.dt_s={dt}",
                                            f"solver.duration_s={dur}"])
        r = run_bridge(s, "full").result
        peaks.append([np.abs(r.sensor(n)["disp"][:, 1]).max() for n in ("deck_x240", "impact_point")])
    # halving the default step changes the peak lateral displacements by < 1 %
    np.testing.assert_allclose(peaks[0], peaks[1], rtol=1e-2)
