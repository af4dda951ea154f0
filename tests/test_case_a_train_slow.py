"""Case A with its train (``-m slow``): reduced vs full order, convergence in dt.

Full size: the bundled scenario (8 coaches at 150 km/h over the whole bridge, published
irregularity, 20 MN impact). CI runs them once with ``TTB_SLOW_REDUCED=1``: the first 2
coaches only, and the dt study without the random irregularity (with it, the 2-coach
maximum is the leading wheelset's flange hit, whose impulse is not resolved at 1 ms:
docs/verification.md). Measured values are in docs/verification.md.
"""
import pytest

from conftest import SLOW_REDUCED
from ttb_env.scenario import load
from ttb_env.simulation import run_train

pytestmark = pytest.mark.slow
SIZE = ["train.n_coaches=2"] if SLOW_REDUCED else []
MAXIMA = ("max_derailment_coefficient", "max_unloading_ratio", "max_lateral_axle_force_N")


def _run(overrides):
    s = run_train(load("sea-bridge-ship-impact", [*SIZE, "event.peak_force_MN=20", *overrides])).summary
    tr = s["train"]
    assert tr["derailment"] is None
    # every step met the coupling tolerance: the maxima are those of a converged iteration
    assert tr["coupling"]["unconverged_steps"] == 0
    return s


@pytest.mark.parametrize("shape", ["barge", "bulb"])
def test_reduced_reproduces_full_order_with_train(shape):
    full, red = (_run([f"event.type='{shape}'", f"solver.kind='{k}'"]) for k in ("full", "reduced"))
    # 5 % (issue) on the wheel- and train-level maxima; 2 % on the bridge (the ROM's own
    # criterion). Measured, 8 coaches: Y/Q within 0.5 %, dQ/Q0 within 0.2 %.
    for key in MAXIMA:
        assert red["train"][key] == pytest.approx(full["train"][key], rel=0.05), key
    fa, ra = full["train"]["max_carbody_acc_m_s2"], red["train"]["max_carbody_acc_m_s2"]
    for d in ("lateral", "vertical"):
        assert ra[d] == pytest.approx(fa[d], rel=0.05), d
    for sensor in ("deck_x240", "impact_point"):
        assert red["bridge"]["sensors"][sensor]["peak_disp_m"]["y"] == pytest.approx(
            full["bridge"]["sensors"][sensor]["peak_disp_m"]["y"], rel=0.02)


def test_train_maxima_converge_in_dt():
    irr = ["track.irregularity='none'"] if SLOW_REDUCED else []
    coarse = _run([*irr, "solver.dt_s=0.001"])["train"]
    fine = _run([*irr, "solver.dt_s=0.0005"])["train"]
    # 2 % (issue): halving the default step. Measured, 8 coaches: Y/Q 1.2 %, dQ/Q0 0.05 %,
    # H 0.06 %, car body 0.3 %; 0.5 -> 0.25 ms: 0.03 %
    for key in MAXIMA:
        assert fine[key] == pytest.approx(coarse[key], rel=0.02), key
    for d in ("lateral", "vertical"):
        assert fine["max_carbody_acc_m_s2"][d] == pytest.approx(
            coarse["max_carbody_acc_m_s2"][d], rel=0.02), d
