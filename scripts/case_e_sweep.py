"""Case E: the rail check and the pier-top displacement against the pier-bottom length w.

    python scripts/case_e_sweep.py [--w 12 13 14 16 18 20] [--out out/case-e] [--json]

Runs the bundled `rigid-frame-pier-stiffness` scenario once per w (a full train run with
its `rail_check` block). It writes `sweep.json` (each w: the stress components, the
total, the allowable, the pier-top displacement, and the run time) and
`rail_check_vs_w.png` (both against w, with their limits). It prints the smallest w for
which both limits hold.

The additional stress is the rail force the train's weight adds through the FE frame
(the girder's bending and the double-wall piers' deformation; docs/case-e.md). The
fastener uplift is not computed (`rail_check.not_included`).
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

COMPONENTS = ("dynamic", "thermal", "interaction", "braking", "additional")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--w", type=float, nargs="+", default=[12.0, 13.0, 14.0, 16.0, 18.0, 20.0],
                    help="pier-bottom lengths (m)")
    ap.add_argument("--out", type=Path, default=Path("out/case-e"))
    ap.add_argument("--set", action="append", default=[], help="extra scenario overrides")
    ap.add_argument("--json", action="store_true", help="print the results as JSON")
    args = ap.parse_args()
    from tqdm import tqdm

    from ttb_env.simulation import run

    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    t_all = time.perf_counter()
    for w in tqdm(sorted(args.w), desc="w"):
        t0 = time.perf_counter()
        s = run("rigid-frame-pier-stiffness", [f"bridge.pier_bottom_length_m={w!r}", *args.set])
        rc = s["rail_check"]
        st, d = rc["stress_MPa"], rc["pier_top_displacement_mm"]
        rows.append({"w_m": w, **{k: st[k] for k in COMPONENTS}, "total_MPa": st["total"],
                     "allowable_MPa": st["allowable"], "stress_ok": st["ok"],
                     "pier_top_mm": d["max"], "pier_top_limit_mm": d["limit"],
                     "pier_top_ok": d["ok"], "pier": d["pier"],
                     "pier_top_thermal_mm": d["thermal_per_pier"][str(d["pier"])],
                     "pier_top_train_mm": d["train_per_pier"][str(d["pier"])],
                     "run_time_s": time.perf_counter() - t0})
    wall = time.perf_counter() - t_all
    ok = [r["w_m"] for r in rows if r["stress_ok"] and r["pier_top_ok"]]
    out = {"rows": rows, "smallest_w_m": min(ok) if ok else None, "sweep_time_s": wall}
    (args.out / "sweep.json").write_text(json.dumps(out, indent=2))
    _figure(rows, args.out / "rail_check_vs_w.png")
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(f"{'w (m)':>6} " + " ".join(f"{k:>11}" for k in COMPONENTS)
          + f" {'total':>8} {'pier top (mm)':>14} {'of it thermal':>14} {'train':>6}")
    for r in rows:
        print(f"{r['w_m']:>6.1f} " + " ".join(f"{r[k]:>11.1f}" for k in COMPONENTS)
              + f" {r['total_MPa']:>8.1f} {r['pier_top_mm']:>14.1f} "
              f"{r['pier_top_thermal_mm']:>14.1f} {r['pier_top_train_mm']:>6.2f}")
    print(f"limits: {rows[0]['allowable_MPa']:.1f} MPa, {rows[0]['pier_top_limit_mm']:g} mm; "
          f"smallest w meeting both: {out['smallest_w_m']} m; "
          f"sweep {wall:.0f} s; {args.out}")


def _figure(rows: list[dict], path: Path) -> None:
    import matplotlib.pyplot as plt

    w = [r["w_m"] for r in rows]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    bottom = [0.0] * len(rows)
    for k in COMPONENTS:
        v = [r[k] for r in rows]
        a1.bar(w, v, bottom=bottom, width=0.6, label=k)
        bottom = [b + x for b, x in zip(bottom, v)]
    a1.axhline(rows[0]["allowable_MPa"], color="k", ls="--", label="[sigma] (U75V)")
    a1.set(xlabel="pier-bottom length w (m)", ylabel="rail stress (MPa)",
           title="rail stress components")
    a1.legend(fontsize=7)
    a2.plot(w, [r["pier_top_mm"] for r in rows], "o-", label="thermal + train")
    a2.plot(w, [r["pier_top_thermal_mm"] for r in rows], "s--", label="thermal")
    a2.plot(w, [r["pier_top_train_mm"] for r in rows], "^:", label="train (braking, load)")
    a2.axhline(rows[0]["pier_top_limit_mm"], color="k", ls="--", label="limit")
    a2.set(xlabel="pier-bottom length w (m)", ylabel="pier-top longitudinal displacement (mm)",
           title="pier top, thermal + train + braking")
    a2.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=150)


if __name__ == "__main__":
    main()
