"""Case A with its train (``-m slow``): reduced vs full order, convergence in dt.

Full size: the bundled scenario (8 coaches at 150 km/h over the whole bridge, 20 MN
impact) without the random irregularity; CI runs them once with ``TTB_SLOW_REDUCED=1``:
the first 2 coaches only. Why without irregularity: with the calibrated case-A coaches
and the low-conicity new pair the wheelsets meet their flanges often on the rough
published irregularity, and the run maxima are then single flange impacts on rigid
rails, which any perturbation of the numerics moves by 5-20 % (dt 1 / 0.5 / 0.25 ms:
H 30.2 / 27.9 / 30.2 kN; ROM against full order at one dt: H 5 %, car body lateral
12 %; measured in docs/verification.md). That scatter is a property of the impact, not
of the operator or the step; without it the same comparison measures the ROM and the
time step themselves (2 coaches: ROM 0.02 % on the train maxima, dt/2 0.2 %).
"""
import pytest

from conftest import SLOW_REDUCED
from ttb_env.scenario import load
from ttb_env.simulation import run_train

pytestmark = pytest.mark.slow
SIZE = ["train.n_coaches=2"] if SLOW_REDUCED else []
MAXIMA = ("max_derailment_coefficient", "max_unloading_ratio", "max_lateral_axle_force_N")


def _run(overrides):
    s = run_train(load("sea-bridge-ship-impact", [*SIZE, "event.peak_force_MN=20",
                                                  "track.irregularity='none'", *overrides])).summary
    tr = s["train"]
    assert tr["derailment"] is None
    # every step met the coupling tolerance: the maxima are those of a converged iteration
    assert tr["coupling"]["unconverged_steps"] == 0
    return s


@pytest.mark.parametrize("shape", ["barge", "bulb"])
def test_reduced_reproduces_full_order_with_train(shape):
    full, red = (_run([f"event.type='{shape}'", f"solver.kind='{k}'"]) for k in ("full", "reduced"))
    # The ROM's truncation error (118 modes below the cutoff), measured this way on
    # 2 coaches / 8 coaches: the train maxima within 0.024 % / 0.011 %, the car-body
    # peaks within 0.21 % / 0.28 % (band-passed peaks carry the truncated modes through
    # the suspension), the bridge within 0.020 % / 0.019 %. Tolerances: 0.2 %, 0.5 % and
    # 0.1 %, about 2-10x what they measure; an operator error (a lost term, a wrong
    # rail offset) is percent-size
    for key in MAXIMA:
        assert red["train"][key] == pytest.approx(full["train"][key], rel=2e-3), key
    fa, ra = full["train"]["max_carbody_acc_m_s2"], red["train"]["max_carbody_acc_m_s2"]
    for d in ("lateral", "vertical"):
        assert ra[d] == pytest.approx(fa[d], rel=5e-3), d
    for sensor in ("deck_x240", "impact_point"):
        assert red["bridge"]["sensors"][sensor]["peak_disp_m"]["y"] == pytest.approx(
            full["bridge"]["sensors"][sensor]["peak_disp_m"]["y"], rel=1e-3)


def test_train_maxima_converge_in_dt():
    coarse = _run(["solver.dt_s=0.001"])["train"]
    fine = _run(["solver.dt_s=0.0005"])["train"]
    # 2 % (issue): halving the default step. Measured, 2 coaches: Y/Q 0.16 %, H 0.1 %,
    # car body 0.1 %
    for key in MAXIMA:
        assert fine[key] == pytest.approx(coarse[key], rel=0.02), key
    for d in ("lateral", "vertical"):
        assert fine["max_carbody_acc_m_s2"][d] == pytest.approx(
            coarse["max_carbody_acc_m_s2"][d], rel=0.02), d
