"""The compiled engine reproduces the case-A indices recorded before it existed.

``tests/data/case_a_reference.json`` holds the indices of the bundled case A (8 coaches,
150 km/h, 40 MN, barge and bulb, new and worn profiles, no random irregularity)
computed by the solver of the commit it names (the Python coupled step, before the
engine), written by ``scripts/record_case_a_reference.py --extra
"track.irregularity='none'"``.

Both solvers stop a step's iteration once the wheel-rail forces change by less than
``tol * Q0``, so two correct solvers that iterate along different paths (the engine
re-linearises per coach and keeps the tangents from step to step) differ by up to that
much per step. Where a run's maxima are flange impacts on rigid rails (1-2 ms, not
resolved at dt = 1 ms) such differences are amplified: with the published random
irregularity the old solver itself moved its processed Y/Q from 0.708 to 0.555 (bulb,
worn) when only the tolerance went from 1e-4 to 1e-7, hence no irregularity here. Even
so the worn pair under the impacts lifts wheels and meets its flanges: the record's
``sensitivity`` block reruns the old solver at other tolerances (5e-5 for both worn
runs; 2e-4 and 2.5e-5 too for the bulb), and under the bulb its Y/Q spans 0.427-0.473,
its axle force 55.4-56.6 kN and its car-body lateral peak 5.69-5.86 m/s^2.

The engine also added physics the record does not have: the deck now carries the
longitudinal wheel-rail forces; the comparison switches that off
(``solver.deck_longitudinal_loads = false``), and ``test_..._with_deck_longitudinal_loads``
shows what it changes where the response is reproducible.

So: an index the old solver reproduces within 0.5 % across its tolerances (or one with
no such record: the new pair lifts no wheel) must agree within 0.5 %. One it does not
reproduce is a sample of a random variable that no single run pins down (the engine's
values land inside or near the old spread: bulb/worn car-body lateral 6.04 against
5.69-5.86 m/s^2), and is not compared. Every step must converge.
"""
import json
from pathlib import Path

import pytest

from ttb_env.scenario import load
from ttb_env.simulation import run_train

REF = json.loads((Path(__file__).parent / "data" / "case_a_reference.json").read_text())
INDICES = ("max_derailment_coefficient", "max_unloading_ratio", "max_lateral_axle_force_N",
           "max_carbody_acc_lateral", "max_carbody_acc_vertical")
REL = 5e-3


def _old_range(name: str, key: str) -> tuple[float, float]:
    values = [REF["runs"][name]["indices"][key]]
    values += [v["indices"][key] for v in REF["sensitivity"]["runs"].get(name, [])]
    return min(values), max(values)


def _reproducible(name: str, key: str) -> bool:
    lo, hi = _old_range(name, key)
    return hi / lo - 1 <= REL


def test_only_flange_decided_maxima_of_the_worn_runs_are_left_out():
    # what the comparison leaves out, from the record itself: nothing of the new pair;
    # of the worn pair the car-body lateral peaks (barge and bulb) and, under the bulb,
    # Y/Q and H; dQ/Q0 and the car-body vertical peak always stay in
    out = {(n, k) for n in REF["runs"] for k in INDICES if not _reproducible(n, k)}
    assert out == {("barge-worn", "max_carbody_acc_lateral"), ("bulb-worn", "max_carbody_acc_lateral"),
                   ("bulb-worn", "max_derailment_coefficient"),
                   ("bulb-worn", "max_lateral_axle_force_N")}


@pytest.mark.parametrize("name", sorted(REF["runs"]))
def test_engine_reproduces_the_recorded_case_a_indices(name):
    rec = REF["runs"][name]
    # the record's physics: before the engine the deck did not carry the longitudinal forces
    s = load(REF["scenario"], REF["common"] + rec["overrides"]
             + ["solver.deck_longitudinal_loads=false"])
    train = run_train(s).summary["train"]
    assert train["coupling"]["unconverged_steps"] == 0
    got = {k: train[k] for k in INDICES[:3]}
    got["max_carbody_acc_lateral"] = train["max_carbody_acc_m_s2"]["lateral"]
    got["max_carbody_acc_vertical"] = train["max_carbody_acc_m_s2"]["vertical"]
    for k in INDICES:
        if _reproducible(name, k):
            assert got[k] == pytest.approx(rec["indices"][k], rel=REL), (k, REF["commit"])


@pytest.mark.parametrize("name", ["barge-new"])
def test_deck_longitudinal_loads_change_little_where_the_response_is_reproducible(name):
    # the steady longitudinal creep forces on the deck (on by default) against the
    # record without them: within 0.5 % for the new pair, where no wheel lifts
    rec = REF["runs"][name]
    train = run_train(load(REF["scenario"], REF["common"] + rec["overrides"])).summary["train"]
    for k in INDICES[:3]:
        assert train[k] == pytest.approx(rec["indices"][k], rel=REL), k
