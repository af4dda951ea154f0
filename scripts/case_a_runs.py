"""The case-A run matrix of docs/case-a.md: the bundled scenario (8 coaches, defaults)
at the speeds, forces, impact types and profiles the document tabulates.

    python scripts/case_a_runs.py [--out out/case-a-runs] [--coaches N] [--elastic]

Each run's summary is written to ``<out>/<name>.json`` as soon as it finishes (a rerun
skips the runs already there, so an interrupted matrix loses nothing); at the end the
Markdown table of docs/case-a.md is printed. ``--elastic`` adds the 150 km/h / 40 MN
barge run on elastic rails (the flange-impact comparison). The ``-new`` runs take the
scenario's new pair (``new-0.05``, the study's 0.05, since issue 31), the ``-worn`` runs
its worn pair on the same track; ``--pair NAME`` runs the ``-new`` runs on another pair
(``new``: S1002 / 60E1 1:20, case A's default before issue 31).
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from ttb_env.scenario import load
from ttb_env.simulation import run_train
from ttb_env.solver.newmark import DivergenceError

# name: overrides of the bundled scenario
RUNS = {
    "barge-40MN-150-new": [],
    "bulb-40MN-150-new": ["event.type='bulb'"],
    "barge-40MN-150-worn": ["contact.profile='worn'"],
    "bulb-40MN-150-worn": ["event.type='bulb'", "contact.profile='worn'"],
    "none-150-new": ["event.type='none'"],
    "none-150-worn": ["event.type='none'", "contact.profile='worn'"],
    "barge-40MN-90-new": ["train.speed_kmh=90"],
    "barge-40MN-200-new": ["train.speed_kmh=200"],
    "barge-10MN-150-new": ["event.peak_force_MN=10"],
    "barge-25MN-150-new": ["event.peak_force_MN=25"],
}
_ELASTIC = ["track.support.model='elastic'", "contact.normal_damping_Ns_m=0"]
ELASTIC = {"barge-40MN-150-new-elastic": _ELASTIC,
           "barge-40MN-150-worn-elastic": _ELASTIC + ["contact.profile='worn'"],
           "none-150-new-elastic": _ELASTIC + ["event.type='none'"]}


def row(name: str, s: dict) -> str:
    if "error" in s:
        return f"| {name} | {s['error']} |" + " |" * 10
    t = s["train"]
    raw = t["raw"]
    cb = t["max_carbody_acc_m_s2"]
    c = t["coupling"]
    deck = s["bridge"]["sensors"].get("deck_x240", {}).get("peak_disp_m", {}).get("y", float("nan"))
    return (f"| {name} | {t['max_derailment_coefficient']:.3f} | {raw['max_derailment_coefficient']:.2f} "
            f"| {t['max_unloading_ratio']:.3f} | {raw['max_unloading_ratio']:.2f} "
            f"| {t['max_lateral_axle_force_N'] / 1e3:.1f} | {cb['lateral']:.2f} | {cb['vertical']:.2f} "
            f"| {max(t['sperling'].values()):.2f} | {deck * 1e3:.1f} | {c['unconverged_steps']} "
            f"| {s['wall_time_s']:.0f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/case-a-runs", help="folder of the run summaries")
    ap.add_argument("--coaches", type=int, default=0, help="train length (0: all 8)")
    ap.add_argument("--elastic", action="store_true", help="add the elastic-rail comparison")
    ap.add_argument("--pair", default="", help="the pair of the '-new' runs, under its name "
                    "(default: the scenario's new pair, new-0.05; 'new': the 1:20 pair)")
    ap.add_argument("--only", nargs="*", help="run only these names")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    runs = dict(RUNS, **(ELASTIC if args.elastic else {}))
    if args.pair:                 # the '-new' runs on another pair, under its name
        runs = {k.replace("-new", f"-{args.pair}"): [*v, f"contact.profile='{args.pair}'"]
                for k, v in runs.items() if "-new" in k}
    if args.only:
        runs = {k: v for k, v in runs.items() if k in args.only}
    summaries = {}
    for name, overrides in runs.items():
        path = out / f"{name}.json"
        if path.exists():
            summaries[name] = json.loads(path.read_text())
            continue
        extra = [f"train.n_coaches={args.coaches}"] if args.coaches else []
        t0 = time.perf_counter()
        try:
            s = run_train(load("sea-bridge-ship-impact", overrides + extra)).summary
        except DivergenceError as exc:          # a result too: recorded, the matrix goes on
            s = {"error": str(exc), "overrides": overrides + extra}
        path.write_text(json.dumps(s, indent=2))
        summaries[name] = s
        print(f"{name}: {time.perf_counter() - t0:.0f} s", flush=True)
    print("| run | Y/Q | raw Y/Q | dQ/Q0 | raw dQ/Q0 | H [kN] | car body lat [m/s2] "
          "| car body vert [m/s2] | Sperling | deck y at pier 3 [mm] | unconverged steps | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, s in summaries.items():
        print(row(name, s))


if __name__ == "__main__":
    main()
