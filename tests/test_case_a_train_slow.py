"""Case A with its train (``-m slow``): reduced vs full order, convergence in dt.

Full size: the 8-coach train at 150 km/h over the whole bridge. CI runs them once with
``TTB_SLOW_REDUCED=1``: the first 2 coaches only.
"""
import pytest

from conftest import SLOW_REDUCED
from ttb_env.scenario import load
from ttb_env.simulation import run_train

pytestmark = pytest.mark.slow
SIZE = ["train.n_coaches=2"] if SLOW_REDUCED else []


def _run(overrides):
    s = run_train(load("sea-bridge-ship-impact", [*SIZE, *overrides])).summary
    assert s["train"]["derailment"] is None
    return s


def _train(overrides):
    return _run(overrides)["train"]


@pytest.mark.parametrize("shape", ["barge", "bulb"])
def test_reduced_reproduces_full_order_with_train(shape):
    ev = [f"event.type='{shape}'", "event.peak_force_MN=20"]
    full, red = (_run([*ev, f"solver.kind='{k}'"]) for k in ("full", "reduced"))
    # 5 % (issue) on the bridge and train-level responses. The wheel-level maxima (Y/Q,
    # dQ/Q0) scatter by ~10 % between runs that differ at round-off or tolerance level
    # (flange contacts on rigid rails, not converged at dt = 1 ms), so ROM and full
    # order cannot yet be compared on them: see issue 3.
    for sensor in ("deck_x240", "impact_point"):
        assert red["bridge"]["sensors"][sensor]["peak_disp_m"]["y"] == pytest.approx(
            full["bridge"]["sensors"][sensor]["peak_disp_m"]["y"], rel=0.02)
    fa, ra = full["train"]["max_carbody_acc_m_s2"], red["train"]["max_carbody_acc_m_s2"]
    assert ra["lateral"] == pytest.approx(fa["lateral"], rel=0.05)
    assert red["train"]["max_lateral_axle_force_N"] == pytest.approx(
        full["train"]["max_lateral_axle_force_N"], rel=0.05)


def test_impact_response_converges_in_dt():
    # without random irregularity, so the response is the impact's alone
    ev = ["event.type='barge'", "event.peak_force_MN=20", "track.irregularity='none'"]
    coarse = _train([*ev, "solver.dt_s=0.001"])
    fine = _train([*ev, "solver.dt_s=0.0005"])
    # 2 % (issue) on the train-level quantities. The wheel-level maxima (Y/Q, dQ/Q0) pass
    # through flange contacts on rigid rails and do NOT converge at this step yet
    # (measured, 8 coaches: Y/Q 0.134 -> 0.095, dQ/Q0 0.229 -> 0.202): see issue 3.
    assert fine["max_lateral_axle_force_N"] == pytest.approx(coarse["max_lateral_axle_force_N"], rel=0.02)
    assert fine["max_carbody_acc_m_s2"]["lateral"] == pytest.approx(
        coarse["max_carbody_acc_m_s2"]["lateral"], rel=0.02)
