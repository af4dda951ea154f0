"""Case A on rigid and on elastic rails: convergence, seed scatter and dt sensitivity.

    python scripts/elastic_rail_matrix.py [--coaches 2] [--seeds 8] [--out out/elastic-rails]

The run matrix of docs/case-a.md (barge / bulb, new / worn, 150 km/h, 40 MN; and the
barge on the new pair at 200 km/h), each on both rail supports:

- ``seeds``: the published irregularity with seeds 0 .. seeds-1 at the default dt;
  per case and support the mean, standard deviation and coefficient of variation of
  the processed max Y/Q and dQ/Q0 over the seeds;
- ``dt``: seed 0 at dt = 1, 0.5 and 0.25 ms; the largest relative change from 1 ms;
- per run the coupling diagnostics (unconverged and halved steps) and whether a
  wheelset left its contact table.

Every finished run is appended to ``runs.jsonl`` in ``--out`` as it ends (a rerun skips
the runs already there), and ``summary.json`` is written at the end.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

CASES = {"barge-new": ["event.type='barge'", "contact.profile='new'"],
         "barge-worn": ["event.type='barge'", "contact.profile='worn'"],
         "bulb-new": ["event.type='bulb'", "contact.profile='new'"],
         "bulb-worn": ["event.type='bulb'", "contact.profile='worn'"],
         "barge-new-200": ["event.type='barge'", "contact.profile='new'", "train.speed_kmh=200.0"]}
SUPPORTS = ("rigid", "elastic")
DTS = (0.001, 0.0005, 0.00025)
INDICES = ("max_derailment_coefficient", "max_unloading_ratio")


def _one(case: str, support: str, seed: int, dt: float, coaches: int) -> dict:
    from threadpoolctl import threadpool_limits

    from ttb_env.simulation import run

    sets = [*CASES[case], "event.peak_force_MN=40.0", f"track.support.model='{support}'",
            f"seed={seed}", f"solver.dt_s={dt!r}", f"train.n_coaches={coaches}"]
    t0 = time.perf_counter()
    try:
        with threadpool_limits(limits=1):
            tr = run("sea-bridge-ship-impact", sets)["train"]
    except Exception as exc:                      # noqa: BLE001 - recorded, not lost
        return {"error": f"{type(exc).__name__}: {exc}", "wall_s": time.perf_counter() - t0}
    c = tr["coupling"]
    return {**{k: tr[k] for k in INDICES}, "unconverged_steps": c["unconverged_steps"],
            "halved_steps": c["halved_steps"], "derailed": tr["derailment"] is not None,
            "wall_s": time.perf_counter() - t0}


def _summary(rows: list[dict]) -> dict:
    out: dict = {}
    for case in CASES:
        for sup in SUPPORTS:
            key = f"{case}/{sup}"
            seeds = [r for r in rows if r["case"] == case and r["support"] == sup
                     and r["dt"] == DTS[0] and "error" not in r]
            entry: dict = {"runs": len(seeds),
                           "failed": sum(1 for r in rows if r["case"] == case
                                         and r["support"] == sup and "error" in r),
                           "unconverged_steps": sum(r["unconverged_steps"] for r in seeds),
                           "halved_steps": sum(r["halved_steps"] for r in seeds),
                           "derailed": sum(r["derailed"] for r in seeds)}
            for k in INDICES:
                v = np.array([r[k] for r in seeds if r[k] is not None], float)
                if v.size:
                    entry[k] = {"mean": float(v.mean()), "std": float(v.std(ddof=1)) if v.size > 1
                                else 0.0, "cv": float(v.std(ddof=1) / v.mean()) if v.size > 1
                                else 0.0}
            by_dt = {r["dt"]: r for r in rows if r["case"] == case and r["support"] == sup
                     and r["seed"] == 0 and "error" not in r}
            if DTS[0] in by_dt:
                ref = by_dt[DTS[0]]
                entry["dt_sensitivity"] = {
                    k: max((abs(by_dt[d][k] / ref[k] - 1.0) for d in DTS[1:] if d in by_dt),
                           default=None) for k in INDICES}
                entry["dt_values"] = {k: {f"{d * 1e3:g}ms": by_dt[d][k] for d in DTS if d in by_dt}
                                      for k in INDICES}
            out[key] = entry
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--coaches", type=int, default=2)
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--cases", nargs="*", default=list(CASES), choices=list(CASES))
    ap.add_argument("--out", type=Path, default=Path("out/elastic-rails"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    log = args.out / "runs.jsonl"
    rows = [json.loads(x) for x in log.read_text().splitlines()] if log.exists() else []
    done = {(r["case"], r["support"], r["seed"], r["dt"]) for r in rows}
    todo = [(c, s, k, DTS[0]) for c in args.cases for s in SUPPORTS for k in range(args.seeds)]
    todo += [(c, s, 0, d) for c in args.cases for s in SUPPORTS for d in DTS[1:]]
    from tqdm import tqdm

    for case, sup, seed, dt in tqdm([t for t in todo if t not in done], desc="runs"):
        r = {"case": case, "support": sup, "seed": seed, "dt": dt,
             **_one(case, sup, seed, dt, args.coaches)}
        rows.append(r)
        with open(log, "a") as fh:
            fh.write(json.dumps(r) + "\n")
    summary = {"coaches": args.coaches, "seeds": args.seeds, "cases": _summary(rows)}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
