"""Case A with its train: 8 coaches at 150 km/h, 40 MN barge. Wall time of the reduced
and the full-order coupled run (side by side, one process), simulated/wall time, and the
time per step split into vehicle-contact and structure work.

    python benchmarks/bench_case_a_train.py [--coaches 8] [--json]

"structure" is the bridge trial steps, the deck points under the wheels and the rail
motion; "vehicle-contact" is the kernel, the vehicle Newmark update, bumpstops and the
bookkeeping of the step. Timings are of one run each (a run is ~17 000 steps, so the
per-step numbers are means over those); rerun for a spread.
"""
from __future__ import annotations

import argparse
import json
import time

from ttb_env.scenario import load
from ttb_env.simulation import compile_train
from ttb_env.solver.coupled import simulate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--coaches", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = {}
    for kind in ("reduced", "full"):
        s = load("sea-bridge-ship-impact", [f"solver.kind='{kind}'", "event.type='barge'",
                                            "event.peak_force_MN=40", f"train.n_coaches={args.coaches}"])
        t0 = time.perf_counter()
        cb, model, st, n = compile_train(s)
        t_compile = time.perf_counter() - t0
        t0 = time.perf_counter()
        res = simulate(model, st, n, solver=kind, bridge_length=s.bridge.length_m)
        wall = time.perf_counter() - t0
        tm = st.timing
        rows[kind] = {"compile_s": t_compile, "wall_s": wall, "simulated_s": float(res.time_s[-1]),
                      "realtime_factor": float(res.time_s[-1]) / wall, "steps": tm["steps"],
                      "mean_iterations": tm["iterations"] / tm["steps"],
                      "ms_per_step": 1e3 * wall / tm["steps"],
                      "structure_ms_per_step": 1e3 * tm["structure_s"] / tm["steps"],
                      "vehicle_contact_ms_per_step": 1e3 * tm["vehicle_contact_s"] / tm["steps"],
                      "n_structure_dof": cb.structure.n}
    rows["full_over_reduced"] = rows["full"]["wall_s"] / rows["reduced"]["wall_s"]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"case A, {args.coaches} coaches, 150 km/h, 40 MN barge, dt = {s.solver.dt_s} s")
    cols = ("compile_s", "wall_s", "simulated_s", "realtime_factor", "steps", "mean_iterations",
            "ms_per_step", "structure_ms_per_step", "vehicle_contact_ms_per_step", "n_structure_dof")
    print(f"{'':<30}{'reduced':>12}{'full':>12}")
    for c in cols:
        print(f"{c:<30}{rows['reduced'][c]:>12.4g}{rows['full'][c]:>12.4g}")
    print(f"full / reduced wall time: {rows['full_over_reduced']:.2f}x")


if __name__ == "__main__":
    main()
