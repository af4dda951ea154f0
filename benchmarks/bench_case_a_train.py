"""Case A with its train: 8 coaches at 150 km/h, 40 MN barge. Wall time of the reduced
and the full-order coupled run, and of the reduced run on elastic rails (side by side,
one process), simulated/wall time, and the time per step split into vehicle-contact and
structure work.

    python benchmarks/bench_case_a_train.py [--coaches 8] [--json]

It also times the two calls every coupling iteration needs, one at a time (medians of
500): the wheel-rail kernel for the whole train and one bridge trial step. Their sum
times the mean iteration count is the floor of a step with the Python overhead gone.

"structure" is the bridge trial steps, the deck points under the wheels and the rail
motion; "vehicle-contact" is the kernel, the vehicle Newmark update, bumpstops and the
bookkeeping of the step. Timings are of one run each (a run is ~17 000 steps, so the
per-step numbers are means over those); rerun for a spread.
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from ttb_env.scenario import load
from ttb_env.simulation import compile_train
from ttb_env.solver.coupled import _kernel, simulate

RUNS = {"reduced": ("reduced", "rigid"), "full": ("full", "rigid"),
        "reduced_elastic": ("reduced", "elastic")}


def _median_call_s(fn, n: int = 500) -> float:
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return float(np.median(out))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--coaches", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    rows = {}
    for name, (kind, support) in RUNS.items():
        s = load("sea-bridge-ship-impact", [f"solver.kind='{kind}'", "event.type='barge'",
                                            "event.peak_force_MN=40", f"train.n_coaches={args.coaches}",
                                            f"track.support.model='{support}'"])
        t0 = time.perf_counter()
        cb, model, st, n = compile_train(s)
        t_compile = time.perf_counter() - t0
        t0 = time.perf_counter()
        res = simulate(model, st, n, solver=kind, bridge_length=s.bridge.length_m)
        wall = time.perf_counter() - t0
        tm = st.timing
        z5 = np.zeros((model.n_ws, 5))
        z22 = np.zeros((model.n_ws, 2, 2))
        t_kernel = _median_call_s(lambda: _kernel(model, z5, z5, z22, z22, z5[:, 0], st.V))
        f = np.zeros(model.structure.n)
        integ = model.bridge_integrator
        hist = integ.history(st.bridge)
        t_trial = _median_call_s(lambda: integ.trial(st.bridge, f, hist))
        it = tm["iterations"] / tm["steps"]
        rows[name] = {"compile_s": t_compile, "wall_s": wall, "simulated_s": float(res.time_s[-1]),
                      "realtime_factor": float(res.time_s[-1]) / wall, "steps": tm["steps"],
                      "mean_iterations": it,
                      "ms_per_step": 1e3 * wall / tm["steps"],
                      "structure_ms_per_step": 1e3 * tm["structure_s"] / tm["steps"],
                      "vehicle_contact_ms_per_step": 1e3 * tm["vehicle_contact_s"] / tm["steps"],
                      "kernel_call_us": 1e6 * t_kernel, "bridge_trial_us": 1e6 * t_trial,
                      "floor_ms_per_step": 1e3 * it * (t_kernel + t_trial),
                      "n_structure_dof": cb.structure.n, "n_vehicle_dof": int(model.M.shape[1])}
    rows["full_over_reduced"] = rows["full"]["wall_s"] / rows["reduced"]["wall_s"]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"case A, {args.coaches} coaches, 150 km/h, 40 MN barge, dt = {s.solver.dt_s} s")
    cols = ("compile_s", "wall_s", "simulated_s", "realtime_factor", "steps", "mean_iterations",
            "ms_per_step", "structure_ms_per_step", "vehicle_contact_ms_per_step",
            "kernel_call_us", "bridge_trial_us", "floor_ms_per_step", "n_structure_dof",
            "n_vehicle_dof")
    print(f"{'':<30}" + "".join(f"{k:>17}" for k in RUNS))
    for c in cols:
        print(f"{c:<30}" + "".join(f"{rows[k][c]:>17.4g}" for k in RUNS))
    print(f"full / reduced wall time: {rows['full_over_reduced']:.2f}x")


if __name__ == "__main__":
    main()
