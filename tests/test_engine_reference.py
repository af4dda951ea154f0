"""The compiled engine reproduces the recorded case-A indices.

``tests/data/case_a_reference.json`` holds the indices of the bundled case A (8 coaches,
150 km/h, 40 MN, barge and bulb, its new and worn pairs, no random irregularity)
computed by the solver of the commit it names, written by
``scripts/record_case_a_reference.py --extra "track.irregularity='none'"
"solver.deck_longitudinal_loads=false" --sensitivity 5e-5 2e-4``. Until issue 31 the
record was the Python coupled step's, before the engine; issue 31 (yaw dampers as
components, case A on one track: SOLVER_VERSION 2026.12.2) re-recorded it with the
engine, so it now guards against results that move without a version bump.

A step's iteration stops once the wheel-rail forces change by less than ``tol * Q0``,
so two iteration paths differ by up to that much per step; where a run's maxima are
flange impacts on rigid rails (1-2 ms, not resolved at dt = 1 ms) such differences are
amplified (with the random irregularity the Python solver moved its processed Y/Q from
0.708 to 0.555, bulb on the former worn pair, when only the tolerance went from 1e-4 to
1e-7), hence no irregularity here. The record's ``sensitivity`` block reruns every run at
5e-5 and 2e-4: an index that moves by more than 0.5 % between them is decided by flange
contact, a sample of a random variable that no single run pins down, and is not
compared (since issue 31 none does).

The record is made without the deck's longitudinal wheel-rail forces (the physics of
the first record); ``test_..._with_deck_longitudinal_loads`` shows what they change.
So: every index reproducible across the tolerances must agree within 0.5 %, and every
step must converge.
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


def test_only_flange_decided_maxima_are_left_out():
    # what the comparison leaves out, from the record itself: before issue 31 the worn
    # pair's car-body lateral peaks and, under the bulb, Y/Q and H, decided by flange
    # impacts of hunting coaches; with the coaches' yaw dampers no wheel reaches its
    # flange in these runs (raw Y/Q at most 0.355) and every index reproduces across the
    # tolerances within 0.5 %: nothing is left out
    out = {(n, k) for n in REF["runs"] for k in INDICES if not _reproducible(n, k)}
    assert out == set()
    assert max(r["indices"]["raw_max_derailment_coefficient"] for r in REF["runs"].values()) < 0.5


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
