"""Safety maps from the surrogate against direct runs, and campaign throughput on this
machine: process pool against Dask, side by side in one run.

    python benchmarks/bench_surrogates.py [--runs 12] [--workers 2] [--repeat 7]

Prints a table (and ``--json``):

- a 10,000-point map (100 x 100, speed x force) from the bundled case-A surrogate on one
  core (torch on one thread): median of ``--repeat`` evaluations;
- the same map by direct runs: the median single-run time of the bundled campaign (one
  core each, recorded in its runs.csv) x 10,000, and the ratio;
- campaign throughput (runs per minute, worker start-up and model builds included) of
  ``--runs`` case-A crossings on ``--workers`` processes, on the default process pool and
  on a Dask LocalCluster, into fresh stores.
"""
from __future__ import annotations

import argparse
import csv
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def map_timing(repeat: int) -> dict:
    import torch

    from surrogates.bundled import resolve
    from surrogates.maps import surrogate_map
    from surrogates.surrogate import Surrogate

    torch.set_num_threads(1)
    sur = Surrogate.load(resolve("case-a"))
    fixed = {"event.type": "bulb", "contact.profile": "new"}
    times = []
    for _ in range(repeat + 1):                      # the first call warms torch up
        t0 = time.perf_counter()
        m = surrogate_map(sur, "train.speed_kmh=72:216:100", "event.peak_force_MN=5:40:100", fixed)
        times.append(time.perf_counter() - t0)
    assert m.mean["max_unloading_ratio"].size == 10_000
    with open(resolve("case-a") / "runs.csv") as fh:
        run_s = [float(r["run_time_s"]) for r in csv.DictReader(fh)]
    return {"map_10k_s": statistics.median(times[1:]), "median_run_s": statistics.median(run_s),
            "direct_10k_core_h": statistics.median(run_s) * 10_000 / 3600.0,
            "ratio": statistics.median(run_s) * 10_000 / statistics.median(times[1:])}


def throughput(n_runs: int, workers: int) -> dict:
    from surrogates import dask_executor, parse_range, run_campaign, sample

    d = sample("lhs", [parse_range("train.speed_kmh=72:216"),
                       parse_range("event.peak_force_MN=5:40"),
                       parse_range("event.type=barge,bulb")], n_runs, seed=11, seeds="per-point")
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        run_campaign("sea-bridge-ship-impact", d, Path(tmp) / "pool", workers=workers,
                     progress=False)
        out["process_pool"] = 60.0 * n_runs / (time.perf_counter() - t0)
        t0 = time.perf_counter()
        with dask_executor(workers=workers) as ex:
            run_campaign("sea-bridge-ship-impact", d, Path(tmp) / "dask", ex, progress=False)
        out["dask_local_cluster"] = 60.0 * n_runs / (time.perf_counter() - t0)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=12)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    mt = map_timing(args.repeat)
    tp = throughput(args.runs, args.workers)
    res = {"map": mt, "campaign_runs_per_minute": tp, "runs": args.runs, "workers": args.workers}
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    print(f"{'measure':<58} {'value':>14}")
    print(f"{'10,000-point map from the surrogate (1 core, median)':<58} {mt['map_10k_s']:>12.3f} s")
    print(f"{'one direct case-A run (1 core, median of the campaign)':<58} {mt['median_run_s']:>12.2f} s")
    print(f"{'the same map by direct runs (1 core)':<58} {mt['direct_10k_core_h']:>12.1f} h")
    print(f"{'ratio direct / surrogate':<58} {mt['ratio']:>12.3g} x")
    print(f"{f'campaign, {args.runs} runs, {args.workers} workers: process pool':<58} "
          f"{tp['process_pool']:>8.1f} runs/min")
    print(f"{f'campaign, {args.runs} runs, {args.workers} workers: Dask LocalCluster':<58} "
          f"{tp['dask_local_cluster']:>8.1f} runs/min")
    return 0


if __name__ == "__main__":
    sys.exit(main())
