"""Record the case-A train indices that the engine must keep reproducing.

    python scripts/record_case_a_reference.py [--out tests/data/case_a_reference.json]

Runs the bundled case-A scenario (8 coaches, 150 km/h, 40 MN, defaults) for barge and
bulb impacts on the new and worn profiles and writes, per run, the safety indices
(processed and raw) and the coupling counters, with the commit of the code that
computed them. The test record is made without the random irregularity
(``--extra "track.irregularity='none'" "solver.deck_longitudinal_loads=false"``): see
``tests/test_engine_reference.py``, which compares the current step with it.
``--sensitivity TOL ...`` reruns every run at those coupling tolerances into the record's
``sensitivity`` block: an index that moves by more than the test's 0.5 % between them is
decided by flange contact, not reproducible by any single run, and is not compared.
"""
from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path

from ttb_env.scenario import load
from ttb_env.simulation import run_train

RUNS = {
    "barge-new": ["event.type='barge'"],
    "bulb-new": ["event.type='bulb'"],
    "barge-worn": ["event.type='barge'", "contact.profile='worn'"],
    "bulb-worn": ["event.type='bulb'", "contact.profile='worn'"],
}
COMMON = ["event.peak_force_MN=40", "train.speed_kmh=150"]


def indices(train: dict) -> dict:
    raw = train["raw"]
    cb = train["max_carbody_acc_m_s2"]
    return {"max_derailment_coefficient": train["max_derailment_coefficient"],
            "max_unloading_ratio": train["max_unloading_ratio"],
            "max_lateral_axle_force_N": train["max_lateral_axle_force_N"],
            "max_carbody_acc_lateral": cb["lateral"], "max_carbody_acc_vertical": cb["vertical"],
            "raw_max_derailment_coefficient": raw["max_derailment_coefficient"],
            "raw_max_unloading_ratio": raw["max_unloading_ratio"]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="tests/data/case_a_reference.json")
    ap.add_argument("--extra", nargs="*", default=[], help="overrides added to every run")
    ap.add_argument("--only", nargs="*", default=None, help="run only these (names of RUNS)")
    ap.add_argument("--sensitivity", nargs="*", type=float, default=[],
                    help="coupling tolerances to rerun every run at (the sensitivity block)")
    args = ap.parse_args()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                            text=True, check=True).stdout.strip()
    out = {"commit": commit, "scenario": "sea-bridge-ship-impact", "common": COMMON + args.extra,
           "runs": {}}
    for name, ov in RUNS.items():
        if args.only is not None and name not in args.only:
            continue
        summary = run_train(load("sea-bridge-ship-impact", COMMON + args.extra + ov)).summary
        t = summary["train"]
        out["runs"][name] = {"overrides": ov, "indices": indices(t),
                             "coupling": t["coupling"], "wall_time_s": summary["wall_time_s"]}
        print(name, json.dumps(out["runs"][name]["indices"]), flush=True)
    if args.sensitivity:
        out["sensitivity"] = {"note": "the same runs at other coupling tolerances "
                                      f"({', '.join(f'{t:g}' for t in args.sensitivity)}), "
                                      "by this solver", "runs": {}}
        for name in out["runs"]:
            for tol in args.sensitivity:
                ov = RUNS[name] + [f"solver.coupling_tol={tol!r}"]
                s = load("sea-bridge-ship-impact", COMMON + args.extra + ov)
                t = run_train(s).summary["train"]
                out["sensitivity"]["runs"].setdefault(name, []).append(
                    {"coupling_tol": tol, "indices": indices(t)})
                print(name, tol, json.dumps(indices(t)), flush=True)
    Path(args.out).write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
