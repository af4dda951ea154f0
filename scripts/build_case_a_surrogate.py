"""Rebuild the bundled case-A surrogate from scratch, with its checks and figures.

    python scripts/build_case_a_surrogate.py [--root out/case-a-surrogate] [--workers 2]

Every step is a resumable campaign (rerunning the script skips finished runs):

1. training campaign: 320-point Latin hypercube over train speed 72-216 km/h and impact
   peak force 5-40 MN, crossed with barge/bulb and new/worn (80 points each), one
   irregularity seed drawn per point (design seed 1);
2. held-out campaign: 120 points drawn the same way with design seed 2;
3. replicates: 8 points x 5 irregularity seeds (design seed 3), the seed scatter that
   bounds any model's R2 against single runs; one point in the flange-contact corner
   (210 km/h, 37.5 MN, bulb, worn) x 8 seeds; and a replicated held-out campaign,
   24 points x 4 seeds (design seed 6), to score the mean against seed averages;
4. active learning (AK-MCS) adding up to 32 runs to the training store where the limit
   contour is uncertain (seed 4);
5. the ensemble's beta-NLL weight chosen by 5-fold cross-validation on the training
   store alone (beta in 0, 0.5, 1; the best mean NLL of max Y/Q and max dQ/Q0), the
   final ensemble fitted, checked on the held-out stores, with a Gaussian-process
   baseline on the same data;
6. the four published combinations (barge/bulb x new/worn) mapped by the surrogate
   (100 x 100) and by direct runs (7 x 6, the scenario's own irregularity seed), with
   the difference and the limit contour's error in km/h, into docs/surrogates/.

Writes surrogates/bundled/case-a/ (model.pt, metadata.json, campaign.json, runs.csv)
and docs/surrogates/*.png|json. About an hour on 2 cores.
"""
from __future__ import annotations

import argparse
import csv
import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from surrogates import (CampaignStore, grid, parse_grid, parse_range, run_campaign,  # noqa: E402
                        sample, scenario_spec)
from surrogates.active import active_learning  # noqa: E402
from surrogates.maps import compare, direct_map, plot_map, surrogate_map, write_map  # noqa: E402
from surrogates.surrogate import OUTPUTS, Surrogate, cross_validate, evaluate  # noqa: E402

SCENARIO = "sea-bridge-ship-impact"
VARY = ["train.speed_kmh=72:216", "event.peak_force_MN=5:40", "event.type=barge,bulb",
        "contact.profile=new,worn"]
ENSEMBLE = {"n_members": 5, "hidden": (64, 64), "max_epochs": 3000, "random_state": 0}
BETAS = (0.0, 0.5, 1.0)
COMBOS = [(t, p) for t in ("barge", "bulb") for p in ("new", "worn")]


def sweep_command(n, seed, store, seeds="per-point"):
    vary = " ".join(f"--vary {v}" for v in VARY)
    return (f"ttb sweep {SCENARIO} --lhs {n} {vary} --seeds {seeds} --design-seed {seed} "
            f"--store {store}")


def seed_scatter(store: CampaignStore) -> dict:
    """Pooled within-point std of each index over the replicate seeds."""
    rows = store.table().to_pylist()
    groups: dict = {}
    for r in rows:
        key = tuple(r[f"in.{p.split('=')[0]}"] for p in VARY)
        groups.setdefault(key, []).append(r)
    out = {}
    for col, name, _, _ in OUTPUTS:
        var = [np.var([r[col] for r in g], ddof=1) for g in groups.values() if len(g) > 1]
        out[name] = float(np.sqrt(np.mean(var)))
    return {"n_points": len(groups), "seeds_per_point": max(len(g) for g in groups.values()),
            "std": out}


def seed_mean_scores(sur: Surrogate, store: CampaignStore) -> dict:
    """R2 of the surrogate's mean against the seed average of replicated points."""
    groups: dict = {}
    for r in store.table().to_pylist():
        groups.setdefault(tuple(r[f"in.{k}"] for k in sur.keys), []).append(r)
    pts = [dict(zip(sur.keys, k)) for k in groups]
    pred = sur.predict(pts)
    out = {"n_points": len(groups), "seeds_per_point": min(len(g) for g in groups.values())}
    for col, name, _, _ in OUTPUTS:
        ybar = np.array([np.mean([r[col] for r in g]) for g in groups.values()])
        m = pred[name]["mean"]
        out[name] = {"r2": float(1 - np.sum((ybar - m) ** 2) / np.sum((ybar - ybar.mean()) ** 2)),
                     "rmse": float(np.sqrt(np.mean((ybar - m) ** 2)))}
    return out


def add_ceilings(log: dict, ev: dict, held: CampaignStore, hrep: CampaignStore) -> None:
    """The R2 the true mean would reach against the held-out runs, 1 - s^2 / var(y), with
    s the pooled seed std of the replicated held-out points (a random design, model-free;
    the 8-point replicate set missed the flange-contact corner and reads low)."""
    log["seed_scatter_heldout_replicated"] = seed_scatter(hrep)
    for col, name, _, _ in OUTPUTS:
        s = log["seed_scatter_heldout_replicated"]["std"][name]
        ev["outputs"][name]["r2_ceiling_from_seed_scatter"] = float(
            1.0 - s**2 / np.var(held.column(col)))


def corner_scatter(sur: Surrogate, store: CampaignStore) -> dict:
    rows = store.table().to_pylist()
    p = {k: rows[0][f"in.{k}"] for k in sur.keys}
    pred = sur.predict([p])
    out = {"point": p, "n_seeds": len(rows)}
    for col, name in (("train.max_derailment_coefficient", "max_derailment_coefficient"),
                      ("train.max_unloading_ratio", "max_unloading_ratio")):
        v = np.array([r[col] for r in rows])
        out[name] = {"runs": v.tolist(), "mean": float(v.mean()), "std": float(v.std(ddof=1)),
                     "surrogate_mean": float(pred[name]["mean"][0]),
                     "surrogate_std": float(pred[name]["std"][0])}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default="out/case-a-surrogate", help="campaign stores")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--model", default=str(ROOT / "surrogates" / "bundled" / "case-a"))
    ap.add_argument("--docs", default=str(ROOT / "docs" / "surrogates"))
    args = ap.parse_args()
    root = Path(args.root)
    params = [parse_range(v) for v in VARY]
    spec = scenario_spec(SCENARIO)
    log: dict = {"scenario": SCENARIO, "scenario_hash": spec["hash"], "campaigns": {}}
    t_all = time.perf_counter()

    def campaign(name, n, seed, seeds="per-point"):
        d = sample("lhs", params, n, seed=seed, seeds=seeds)
        rep = run_campaign(spec, d, root / name, workers=args.workers)
        log["campaigns"][name] = {"command": sweep_command(n, seed, root / name, seeds),
                                  "design": d.to_dict(), "n_runs": len(d),
                                  "run_now": rep.n_run, "failed_now": rep.n_failed}
        return CampaignStore(root / name)

    train = campaign("train", 320, 1)
    held = campaign("heldout", 120, 2)
    repl = campaign("replicates", 8, 3, seeds=5)
    log["seed_scatter"] = seed_scatter(repl)
    hrep = campaign("heldout-replicated", 24, 6, seeds=4)
    corner = grid([parse_grid("train.speed_kmh=210:210:1"),
                   parse_grid("event.peak_force_MN=37.5:37.5:1")],
                  {"event.type": "bulb", "contact.profile": "worn"}, seeds=8, seed=5)
    run_campaign(spec, corner, root / "corner", workers=args.workers)
    log["campaigns"]["corner"] = {
        "command": f"ttb sweep {SCENARIO} --grid train.speed_kmh=210:210:1 --grid "
                   "event.peak_force_MN=37.5:37.5:1 --fix event.type=bulb --fix "
                   f"contact.profile=worn --seeds 8 --design-seed 5 --store {root / 'corner'}",
        "n_runs": len(corner)}

    before = Surrogate.from_store(train, "ensemble", **ENSEMBLE)
    log["before_active_learning"] = evaluate(before, held)
    al = active_learning(spec, train, params, estimator_params=ENSEMBLE, batch=8, max_runs=32,
                         seed=4, workers=args.workers)
    log["active_learning"] = al.to_dict()
    print(json.dumps(log["active_learning"], indent=1), file=sys.stderr)
    log["campaigns"]["train"]["active_learning_command"] = (
        f"ttb surrogate active {SCENARIO} --store {root / 'train'} --batch 8 --max-runs 32 "
        f"--seed 4 --params '{json.dumps({**ENSEMBLE, 'hidden': list(ENSEMBLE['hidden'])})}'")

    cv = {str(b): cross_validate(train, "ensemble", folds=5, seed=0, **{**ENSEMBLE, "beta": b})
          for b in BETAS}
    best = min(BETAS, key=lambda b: np.mean([cv[str(b)]["outputs"][n]["nll"]
                                             for n in ("max_derailment_coefficient",
                                                       "max_unloading_ratio")]))
    log["model_selection"] = {"rule": "5-fold CV on the training store, lowest mean NLL of "
                                      "max Y/Q and max dQ/Q0", "cv": cv, "beta": best}
    sur = Surrogate.from_store(train, "ensemble", **{**ENSEMBLE, "beta": best})
    ev = evaluate(sur, held)
    add_ceilings(log, ev, held, hrep)
    log["heldout"] = ev
    log["heldout_seed_means"] = seed_mean_scores(sur, hrep)
    log["corner"] = corner_scatter(sur, CampaignStore(root / "corner"))
    t0 = time.perf_counter()
    gp = Surrogate.from_store(train, "gp")
    log["gp_baseline"] = {"heldout": evaluate(gp, held), "fit_s": time.perf_counter() - t0,
                          "heldout_seed_means": seed_mean_scores(gp, hrep)}
    sur.meta["validation"] = {"store": "heldout (see campaign.json)", **ev}
    sur.meta["training_data"]["store"] = "train (see campaign.json)"

    # maps: surrogate and direct, the four combinations
    docs = Path(args.docs)
    docs.mkdir(parents=True, exist_ok=True)
    log["maps"] = {}
    for t, p in COMBOS:
        fixed = {"event.type": t, "contact.profile": p}
        m = surrogate_map(sur, "train.speed_kmh=72:216:100", "event.peak_force_MN=5:40:100", fixed)
        dm = direct_map(spec, "train.speed_kmh=72:216:7", "event.peak_force_MN=5:40:6", fixed,
                        root / "direct", workers=args.workers)
        cmp = compare(m, dm)
        stem = f"case-a-{t}-{p}"
        plot_map(m, docs / f"{stem}.png", f"case A, {t}, {p} profiles", dm)
        (docs / f"{stem}.json").write_text(json.dumps(
            {"surrogate_limit_contours": m.to_dict()["limit_contours"], "comparison": cmp},
            indent=1))
        write_map(dm, docs, f"{stem}-direct")
        log["maps"][stem] = {k: {kk: vv for kk, vv in v.items() if kk != "difference"}
                             for k, v in cmp.items()}
    log["campaigns"]["direct"] = {
        "command": "ttb map case-a --x train.speed_kmh=72:216:100 --y "
                   "event.peak_force_MN=5:40:100 --fix event.type=T --fix contact.profile=P "
                   "--direct --direct-n 7x6", "n_runs": 7 * 6 * len(COMBOS)}
    log["build_time_s"] = time.perf_counter() - t_all

    # the bundled folder: model, campaign description, every run's inputs and indices
    out = Path(args.model)
    if out.exists():
        shutil.rmtree(out)
    sur.save(out)
    (out / "campaign.json").write_text(json.dumps(log, indent=1, default=str))
    cols = ["campaign", "hash", "solver_version"] + [f"in.{v.split('=')[0]}" for v in VARY] + \
        ["in.seed"] + [c for c, *_ in OUTPUTS] + ["train.coupling.unconverged_steps", "run_time_s"]
    with open(out / "runs.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for name in ("train", "heldout", "replicates", "heldout-replicated", "corner"):
            for r in CampaignStore(root / name).table().to_pylist():
                w.writerow([name] + [r.get(c) for c in cols[1:]])
    print(json.dumps({"heldout": {k: {kk: v[kk] for kk in ("r2", "within_2_std")}
                                  for k, v in ev["outputs"].items()},
                      "misclassified": ev["misclassified"], "model": str(out)}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
