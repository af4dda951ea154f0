"""Active learning of the limit contour (AK-MCS, Echard, Gayton & Lemaire 2011, "AK-MCS:
an active learning reliability method combining Kriging and Monte Carlo simulation").

Each round fits the surrogate to the store, evaluates it on a Sobol population of the
input space, and scores every candidate by the U function ``U = |mean - limit| / std``
of each safety index: the number of standard deviations between the prediction and the
limit. The candidates with the lowest U (the sign of ``mean - limit`` least certain) are
run, through the same executor and store as any campaign, and the surrogate refitted.

The std in U is the model's own (epistemic) part only. The scatter between irregularity
seeds is irreducible: with it, points on the contour would keep U near 0 however many
runs are added, and the loop would never stop.

Stopping rule (stated, checked every round; Schoebi, Sudret & Marelli 2017, "Rare event
estimation using polynomial-chaos kriging", the stability of the failure-probability
bounds): with ``Pf0`` the share of the population predicted unsafe by the mean and
``Pf+`` / ``Pf-`` the shares unsafe at mean + 2 std / mean - 2 std (epistemic std, any
safety index), stop when

    (Pf+ - Pf-) / Pf0 <= tolerance        (default 0.1)

that is, when the population whose class flips within two standard deviations is a
small part of the unsafe region; also when no point is unsafe even at mean + 2 std (no
contour in the space), or when ``max_runs`` runs have been added. Echard et al. stop at
``min U >= 2``; a population of thousands always holds some point on the contour, so
that rule alone never holds for a model with an irreducible spread.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.stats import norm

from .campaign import run_campaign, scenario_spec
from .space import Design, Parameter, _with_seeds, sample
from .store import CampaignStore
from .surrogate import SAFETY_OUTPUTS, Surrogate, store_parameters


@dataclass
class ActiveLearningResult:
    surrogate: Surrogate
    history: list[dict] = field(default_factory=list)
    stopped: str = ""

    def to_dict(self) -> dict:
        return {"stopped": self.stopped, "rounds": self.history}


def u_function(sur: Surrogate, points) -> np.ndarray:
    """The smallest U over the safety indices with a limit, per point (epistemic std)."""
    comps = sur.predict_components(points)
    U = None
    for name in SAFETY_OUTPUTS:
        lim = sur.limits.get(name)
        if lim is None or name not in comps:
            continue
        mean, _, epi = comps[name]
        u = np.abs(mean - lim) / np.maximum(epi, 1e-12)
        U = u if U is None else np.minimum(U, u)
    if U is None:
        raise ValueError("active learning needs a safety index with a limit "
                         f"({', '.join(SAFETY_OUTPUTS)})")
    return U


def failure_bounds(sur: Surrogate, points, k: float = 2.0) -> tuple[float, float, float]:
    """Shares of ``points`` unsafe by the mean, at mean + k std and at mean - k std
    (epistemic std; unsafe when any safety index reaches its limit)."""
    comps = sur.predict_components(points)
    n = len(points) if not isinstance(points, dict) else len(next(iter(points.values())))
    f0, fp, fm = (np.zeros(n, bool) for _ in range(3))
    for name in SAFETY_OUTPUTS:
        lim = sur.limits.get(name)
        if lim is None or name not in comps:
            continue
        mean, _, epi = comps[name]
        f0 |= mean >= lim
        fp |= mean + k * epi >= lim
        fm |= mean - k * epi >= lim
    return float(f0.mean()), float(fp.mean()), float(fm.mean())


def _pick(sur: Surrogate, pool: list[dict], U: np.ndarray, k: int, min_dist: float) -> list[int]:
    """The k lowest-U candidates, each at least ``min_dist`` (in encoded units) from the
    ones picked before it."""
    X, _ = sur.encode(pool)
    chosen: list[int] = []
    for i in np.argsort(U):
        if all(np.linalg.norm(X[i] - X[j]) >= min_dist for j in chosen):
            chosen.append(int(i))
        if len(chosen) == k:
            break
    return chosen


def active_learning(scenario, store, parameters: list[Parameter] | None = None, *,
                    estimator: str = "ensemble", estimator_params: dict | None = None,
                    batch: int = 8, max_runs: int = 64, population: int = 4096,
                    tolerance: float = 0.1, seed: int = 0, executor=None,
                    workers: int | None = None, fixed: dict | None = None,
                    base_overrides=(), min_dist: float = 0.05,
                    progress: bool = True) -> ActiveLearningResult:
    """Add runs to ``store`` where the limit contour is uncertain until the stopping rule
    holds (see the module docstring); returns the final surrogate and each round's
    population size, expected misclassification, min U and runs added."""
    st = store if isinstance(store, CampaignStore) else CampaignStore(store)
    spec = scenario if isinstance(scenario, dict) else scenario_spec(scenario, base_overrides)
    params = parameters or store_parameters(st)
    ep = estimator_params or {}
    added, rnd = 0, 0
    res = ActiveLearningResult(None)
    while True:
        sur = Surrogate.from_store(st, estimator, **ep)
        if fixed is None:                 # the store's fixed inputs (its --fix values)
            fixed = dict(sur.meta.get("fixed_inputs") or {})
        pool = list(sample("sobol", params, population, seed * 7919 + rnd, fixed).points)
        U = u_function(sur, pool)
        pf0, pf_hi, pf_lo = failure_bounds(sur, pool)
        width = (pf_hi - pf_lo) / pf0 if pf0 > 0 else (0.0 if pf_hi == 0 else np.inf)
        rec = {"round": rnd, "n_train": sur.meta["training_data"]["n_runs"],
               "pf0": pf0, "pf_plus": pf_hi, "pf_minus": pf_lo, "relative_bound_width": width,
               "expected_misclassification": float(np.mean(norm.cdf(-U))),
               "min_U": float(U.min()), "runs_added": added}
        res.history.append(rec)
        res.surrogate = sur
        if width <= tolerance:
            res.stopped = (f"(Pf+ - Pf-) / Pf0 = {width:.3f} <= {tolerance:g}" if pf0 > 0 else
                           "no unsafe point even at mean + 2 std")
            return res
        if added >= max_runs:
            res.stopped = f"budget: {added} runs added (max_runs {max_runs})"
            return res
        k = min(batch, max_runs - added)
        idx = _pick(sur, pool, U, k, min_dist)
        pts = _with_seeds([pool[i] for i in idx], "per-point",
                          np.random.default_rng([seed, 3, rnd]))
        design = Design(tuple(params), tuple(pts), f"active-ak-mcs-round-{rnd}", seed)
        run_campaign(spec, design, st, executor, workers=workers, progress=progress)
        added += len(pts)
        rnd += 1
