"""Case E: the rail check and the pier-top displacement against the pier-bottom length w.

    python scripts/case_e_sweep.py [--w 12 13 14 16 18 20] [--out out/case-e] [--json]

Runs the bundled `rigid-frame-pier-stiffness` scenario once per w (a full train run with
its `rail_check` block). It writes `sweep.json` (each w: the stress components, the
total, the allowable, the pier-top displacement with its thermal and train parts, and
the run time) and `rail_check_vs_w.png`. It prints the table and the smallest w meeting
both limits. `ttb sweep rigid-frame-pier-stiffness --grid
bridge.pier_bottom_length_m=12:20:5 --store DIR` does the same as a resumable campaign.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

KEY = "bridge.pier_bottom_length_m"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--w", type=float, nargs="+", default=[12.0, 13.0, 14.0, 16.0, 18.0, 20.0],
                    help="pier-bottom lengths (m)")
    ap.add_argument("--out", type=Path, default=Path("out/case-e"))
    ap.add_argument("--set", action="append", default=[], help="extra scenario overrides")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    args = ap.parse_args()
    from tqdm import tqdm

    from ttb_env.safety.rail_check import smallest_passing, sweep_figure, sweep_rows, sweep_table
    from ttb_env.simulation import run

    args.out.mkdir(parents=True, exist_ok=True)
    done, times = [], []
    t_all = time.perf_counter()
    for w in tqdm(sorted(args.w), desc="w"):
        t0 = time.perf_counter()
        done.append((w, run("rigid-frame-pier-stiffness", [f"{KEY}={w!r}", *args.set])))
        times.append(time.perf_counter() - t0)
    rows = [{**r, "run_time_s": t} for r, t in zip(sweep_rows(done), times)]
    out = {"key": KEY, "rows": rows, "smallest_w_m": smallest_passing(rows),
           "sweep_time_s": time.perf_counter() - t_all}
    (args.out / "sweep.json").write_text(json.dumps(out, indent=2))
    sweep_figure(rows, KEY, args.out / "rail_check_vs_w.png")
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(sweep_table(rows, KEY))
    print(f"sweep {out['sweep_time_s']:.0f} s; {args.out}")


if __name__ == "__main__":
    main()
