"""Case A with its train, side by side in one process: the engine's speed.

    python benchmarks/bench_case_a_train.py [--quick] [--json] [--set KEY=VALUE ...]

Rows (defaults of the bundled scenario: 150 km/h, 40 MN barge, dt = 1 ms, BLAS on one
thread):

- ``reduced``: 8 coaches, modal bridge (the default), a whole crossing;
- ``reduced_2c``: 2 coaches; ``reduced_elastic``: 8 coaches on elastic rails;
- ``full``: 8 coaches, full-order bridge (point compliance by sparse solves);
- ``refined_reduced`` / ``refined_full``: the bridge meshed finer (deck 0.3 m, piers
  0.5 m: 10k+ dof), the first 3 s of the crossing (the head 125 m onto the deck), for
  the ROM / full-order speed ratio on a large model.

For each: real-time factor (simulated / wall time of the stepping), microseconds per
step, iterations per step, contact re-linearisations. For ``reduced`` the step is also
split into its parts, each timed in a compiled loop (median of 5 x 400 calls) on the
state half-way through the crossing: the bridge's per-step preparation (deck points,
Newmark history, free response), and per iteration the structure's point response,
the contact kernel and the vehicle update. The linear algebra of a step is set against
what this machine's BLAS reaches, measured in the same run: a matrix-vector product on
a cache-resident 1 MB matrix (the working set of a step is ~0.5 MB) for the bandwidth,
a matrix product for the flop rate; the larger of the two bounds is the floor.

Startup: a fresh process building the model (imports, bridge, contact table, modal
basis, numba code) with empty caches (``cold``) and again with them filled (``warm``),
and on a built model a new excitation (seed, force, onset) in milliseconds.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from numba import njit
from threadpoolctl import threadpool_limits

from ttb_env.scenario import load
from ttb_env.simulation import compile_train, excitation_for
from rom.step import modal_prepare
from ttb_env.solver import compiled as cc
from ttb_env.solver import initial_state, simulate, step

BASE = ["event.type='barge'", "event.peak_force_MN=40"]
REFINE = ["bridge.deck.element_length_m=0.3", "bridge.pier.element_length_m=0.5"]
RUNS = {"reduced": [], "reduced_2c": ["train.n_coaches=2"],
        "reduced_elastic": ["track.support.model='elastic'"], "full": ["solver.kind='full'"],
        "refined_reduced": REFINE,
        "refined_full": REFINE + ["solver.kind='full'"]}
REFINED_S = 3.0


@njit
def _loop_prepare(k, veh, mb, ex, st, wk):
    s0 = st.scal.copy()
    for _ in range(k):
        st.scal[:] = s0
        modal_prepare(veh, mb, ex, st, wk, 0, 0.0)
    st.scal[:] = s0


@njit
def _loop_point(k, mb, wk, n_pts):
    for _ in range(k):
        cc._point_response(cc.MODAL, mb, 0, n_pts, wk)


@njit
def _loop_contact(k, veh, wk, V):
    for _ in range(k):
        cc.contact_forces(veh, wk.q1, wk.v1, wk.d_rail, wk.v_rail, wk.psi, V, wk, wk.F)


@njit
def _loop_vehicle(k, veh, wk):
    n_c = veh.M.shape[0]
    for _ in range(k):
        for c in range(n_c):
            wk.gz[c] = wk.z[c] - wk.za[c] - np.dot(veh.S[0, c], wk.fz[c])
            wk.dz[c] = np.dot(wk.Kinv[0, c], wk.gz[c])


def _median_us(fn, *args, k: int = 400) -> float:
    fn(1, *args)
    out = []
    for _ in range(5):
        t0 = time.perf_counter()
        fn(k, *args)
        out.append((time.perf_counter() - t0) / k)
    return 1e6 * float(np.median(out))


@njit
def _loop_gemv(k, A, x, y):
    for _ in range(k):
        y[:] = np.dot(A, x)


def _machine_floor() -> dict:
    """Achieved bandwidth on a cache-resident gemv and flop rate (gemm), one thread."""
    A = np.random.default_rng(0).random((360, 360))               # 1 MB
    x, y = np.ones(360), np.zeros(360)
    B = np.random.default_rng(1).random((600, 600))
    bw = A.nbytes / (_median_us(_loop_gemv, A, x, y, k=2000) * 1e-6)
    t = []
    t = []
    for _ in range(5):
        t0 = time.perf_counter()
        B @ B
        t.append(time.perf_counter() - t0)
    return {"gemv_GB_s": bw / 1e9, "gemm_GFlop_s": 2 * 600**3 / np.median(t) / 1e9}


def _split(model, ex, st, n_half: int, floor: dict) -> dict:
    step(model, ex, st, n_half)
    veh, mb, wk, exa, sa = model.veh, model.bridge.arrays, st.work, ex.arrays(model), st.arrays
    n_on = modal_prepare(veh, mb, exa, sa, wk, 0, 0.0)[0]
    n_pts, n = 4 * n_on, mb.M.shape[0]
    cc.contact_forces(veh, wk.q1, wk.v1, wk.d_rail, wk.v_rail, wk.psi, st.V, wk, wk.F)
    prep = _median_us(_loop_prepare, veh, mb, exa, sa, wk)
    point = _median_us(_loop_point, mb, wk, n_pts)
    contact = _median_us(_loop_contact, veh, wk, st.V)
    vehicle = _median_us(_loop_vehicle, veh, wk)
    mz, n_c = veh.S.shape[3], veh.M.shape[0]
    # linear algebra per iteration (flops, bytes): four products with the point
    # operators and one with the modal inverse; two per coach with its condensed
    # (m x m) blocks
    it_flops = 2 * (4 * n_pts * n + n * n) + 2 * 2 * n_c * mz * mz
    it_bytes = 8 * (2 * n_pts * n + n * n + 2 * n_c * mz * mz)
    prep_flops = 2 * (3 * n * n + 3 * n_pts * n) + 14 * n_pts * n
    prep_bytes = 8 * (3 * n * n + 4 * n_pts * n + 16 * n_on * n)
    return {"n_points": n_pts, "n_modes": n, "prepare_us": prep, "point_response_us": point,
            "contact_us": contact, "vehicle_us": vehicle,
            "floor_iteration_us": 1e6 * max(it_flops / (floor["gemm_GFlop_s"] * 1e9),
                                            it_bytes / (floor["gemv_GB_s"] * 1e9)),
            "floor_prepare_us": 1e6 * max(prep_flops / (floor["gemm_GFlop_s"] * 1e9),
                                          prep_bytes / (floor["gemv_GB_s"] * 1e9))}


def _startup() -> dict:
    code = ("import time; t0 = time.perf_counter()\n"
            "from ttb_env.scenario import load\nfrom ttb_env.simulation import compile_train\n"
            "from ttb_env.solver import step\n"
            "cb, m, ex, st, n = compile_train(load('sea-bridge-ship-impact'))\n"
            "step(m, ex, st, 1)\nprint(time.perf_counter() - t0)")
    out = {}
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as nb:
        env = dict(os.environ, TTB_CACHE_DIR=cache, NUMBA_CACHE_DIR=nb)
        for name in ("cold", "warm"):
            t0 = time.perf_counter()
            r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                               check=True)
            out[f"startup_{name}_s"] = time.perf_counter() - t0
            out[f"startup_{name}_in_process_s"] = float(r.stdout.strip().splitlines()[-1])
    return out


def _new_excitation_ms(s, model) -> float:
    from dataclasses import replace

    from ttb_env.events.impact import default_impact
    from ttb_env.solver.excitation import Impact

    t = []
    for seed in range(5):
        t0 = time.perf_counter()
        s2 = replace(s, seed=seed + 100)
        ex = excitation_for(s2, model)
        ex = replace(ex, impact=Impact(default_impact("bulb", 20e6 + seed * 1e6), 3, "time",
                                       0.5 + 0.1 * seed))
        ex.arrays(model)
        t.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(t))


def _structure_over_floor(sp: dict, it: float) -> float:
    """Measured structure time of a step over its linear-algebra floor."""
    return ((sp["prepare_us"] + it * sp["point_response_us"])
            / (sp["floor_prepare_us"] + it * sp["floor_iteration_us"]))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the refined model and startup")
    ap.add_argument("--no-startup", action="store_true", help="skip the startup timing")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a scenario override added to every row (e.g. contact.profile='new' "
                    "to compare with a commit whose default pair it was)")
    args = ap.parse_args()
    rows: dict = {}
    extra: dict = {}
    with threadpool_limits(limits=1):
        floor = _machine_floor()
        extra.update(floor)
        for name, ov in RUNS.items():
            if args.quick and name.startswith("refined"):
                continue
            s = load("sea-bridge-ship-impact", BASE + ov + args.set)
            t0 = time.perf_counter()
            cb, model, ex, st, n = compile_train(s)
            build = time.perf_counter() - t0
            if name.startswith("refined"):
                n = int(REFINED_S / s.solver.dt_s)
            step(model, ex, st.copy(), 1)                            # numba code loaded
            res = simulate(model, ex, st, n)
            d = st.diagnostics
            rows[name] = {"n_structure_dof": cb.structure.n, "build_s": build,
                          "simulated_s": float(res.time_s[-1] - res.time_s[0] + s.solver.dt_s),
                          "wall_s": res.wall_time_s,
                          "real_time_factor": n * s.solver.dt_s / res.wall_time_s,
                          "us_per_step": 1e6 * res.wall_time_s / n,
                          "iterations_per_step": d.mean_iterations,
                          "relinearisations": d.tangent_updates, "halved_steps": d.halved_steps,
                          "unconverged_steps": d.unconverged_steps,
                          "derailed": int(res.derailment is not None)}
            if name == "reduced":
                split = _split(model, ex, initial_state(model, s.train.speed_m_s,
                                                        s.train.start_x_m), n // 2, floor)
                extra["split"] = split
                extra["new_excitation_ms"] = _new_excitation_ms(s, model)
    extra["full_over_reduced"] = rows["full"]["wall_s"] / rows["reduced"]["wall_s"]
    if "refined_full" in rows:
        extra["refined_full_over_reduced"] = (rows["refined_full"]["us_per_step"]
                                              / rows["refined_reduced"]["us_per_step"])
    if not (args.quick or args.no_startup):
        extra.update(_startup())
    if args.json:
        print(json.dumps({"runs": rows, **extra}, indent=2))
        return
    print("case A, 150 km/h, 40 MN barge, dt = 1 ms, one BLAS thread")
    cols = list(next(iter(rows.values())))
    print(f"{'':<24}" + "".join(f"{k:>17}" for k in rows))
    for c in cols:
        print(f"{c:<24}" + "".join(f"{rows[k][c]:>17.4g}" for k in rows))
    sp = extra["split"]
    it = rows["reduced"]["iterations_per_step"]
    per_it = sp["point_response_us"] + sp["contact_us"] + sp["vehicle_us"]
    print(f"\nreduced, 8 coaches, one step split (us, {sp['n_points']} rail points, "
          f"{sp['n_modes']} modes, {it:.2f} iterations):")
    print(f"  structure: preparation {sp['prepare_us']:.1f} + point response "
          f"{sp['point_response_us']:.1f}/iteration")
    print(f"  contact kernel {sp['contact_us']:.1f}/iteration; vehicle update "
          f"{sp['vehicle_us']:.1f}/iteration")
    print(f"  sum {sp['prepare_us'] + it * per_it:.0f} of {rows['reduced']['us_per_step']:.0f} "
          f"measured (the rest: re-linearisations, bumpstops, bookkeeping)")
    print(f"  linear-algebra floor at this machine's BLAS ({floor['gemv_GB_s']:.1f} GB/s, "
          f"{floor['gemm_GFlop_s']:.1f} GFlop/s): {sp['floor_prepare_us']:.1f} + "
          f"{sp['floor_iteration_us']:.1f}/iteration; structure at "
          f"{_structure_over_floor(sp, it):.1f}x it")
    print(f"full / reduced wall time: {extra['full_over_reduced']:.2f}x")
    if "refined_full_over_reduced" in extra:
        print(f"refined ({rows['refined_full']['n_structure_dof']} dof) full / reduced per step: "
              f"{extra['refined_full_over_reduced']:.1f}x")
    print(f"new excitation (seed, force, onset) on a built model: {extra['new_excitation_ms']:.1f} ms")
    if "startup_cold_s" in extra:
        print(f"startup, fresh process to the first step: cold caches {extra['startup_cold_s']:.1f} s, "
              f"warm {extra['startup_warm_s']:.1f} s")


if __name__ == "__main__":
    main()
