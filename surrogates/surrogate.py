"""The surrogate of a campaign: encoded inputs, one regression model of the safety
indices, their limits, and the metadata that ties it to its data and code.

>>> sur = Surrogate.from_store("runs/case-a/train")                     # doctest: +SKIP
>>> sur.predict([{"train.speed_kmh": 150, "event.peak_force_MN": 30,
...               "event.type": "bulb", "contact.profile": "new"}])     # doctest: +SKIP

Inputs are the parameters of the store's designs (the irregularity seed excepted: it is
scatter, which the model's std covers). Continuous inputs are scaled to [0, 1] over the
training range, categorical ones one-hot encoded. A point outside the training range is
predicted but flagged (``in_range`` False); an unknown categorical level is an error.

Saved as a folder: ``model.pt`` (tensors only, read with ``torch.load(...,
weights_only=True)``) and ``metadata.json`` (inputs with ranges, levels and units,
outputs with their run-JSON names, units and limits, the estimator and its
hyper-parameters, the training data's SHA-256 and size, package and solver versions).
"""
from __future__ import annotations

import hashlib
import io
import json
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from ttb_env import __version__ as PACKAGE_VERSION
from ttb_env.checks import warn_solver_version
from ttb_env.solver import SOLVER_VERSION

from .models import ESTIMATORS
from .space import SEED_KEY, Parameter
from .store import INPUT_PREFIX, CampaignStore, atomic_write

#: the indices a surrogate predicts by default: (store column, run-JSON name, unit,
#: exceedance entry giving the limit)
OUTPUTS = (
    ("train.max_derailment_coefficient", "max_derailment_coefficient", "-",
     "derailment_coefficient"),
    ("train.max_unloading_ratio", "max_unloading_ratio", "-", "unloading_ratio"),
    ("train.max_lateral_axle_force_N", "max_lateral_axle_force_N", "N", None),
    ("train.max_carbody_acc_m_s2.lateral", "max_carbody_acc_m_s2.lateral", "m/s2",
     "carbody_lateral_m_s2"),
    ("train.max_carbody_acc_m_s2.vertical", "max_carbody_acc_m_s2.vertical", "m/s2",
     "carbody_vertical_m_s2"),
)
#: the indices that decide safe / unsafe (with the scenario's limits)
SAFETY_OUTPUTS = ("max_derailment_coefficient", "max_unloading_ratio")


def store_parameters(store: CampaignStore) -> list[Parameter]:
    """The inputs of a store's designs (ranges widened over every design, levels
    united), the irregularity seed left out."""
    meta = store.metadata()
    if meta is None:
        raise FileNotFoundError(f"{store.path}: not a campaign store (no campaign.json)")
    by: dict[str, Parameter] = {}
    for d in meta.get("designs", []):
        for pd in d["parameters"]:
            p = Parameter.from_dict(pd)
            if p.key == SEED_KEY:
                continue
            q = by.get(p.key)
            if q is None:
                by[p.key] = p
            elif p.categorical:
                by[p.key] = Parameter(p.key, levels=tuple(dict.fromkeys(q.levels + p.levels)),
                                      unit=p.unit)
            else:
                by[p.key] = Parameter(p.key, min(p.low, q.low), max(p.high, q.high),
                                      integer=p.integer, unit=p.unit)
    if not by:
        raise ValueError(f"{store.path}: no design recorded; nothing to learn from")
    return list(by.values())


def _same(values: np.ndarray, level) -> np.ndarray:
    """Which values are the level (numbers compared as numbers: 100 is 100.0)."""
    if isinstance(level, (int, float)) and not isinstance(level, bool):
        out = np.zeros(len(values), bool)
        for i, x in enumerate(values):
            try:
                out[i] = float(x) == float(level)
            except (TypeError, ValueError):
                pass
        return out
    return np.array([str(x) == str(level) for x in values], bool)


def _limits_from(table) -> dict:
    out = {}
    for col, name, _, ex in OUTPUTS:
        c = f"train.exceedances.{ex}.limit" if ex else None
        if c and c in table.column_names:
            vals = {v for v in table.column(c).to_pylist() if v is not None}
            if len(vals) == 1:
                out[name] = float(vals.pop())
    return out


class Surrogate:
    """Inputs, outputs, limits and a fitted estimator (see the module docstring)."""

    def __init__(self, parameters: list[Parameter], outputs: list[dict], estimator,
                 meta: dict | None = None):
        self.parameters = list(parameters)
        self.outputs = list(outputs)
        self.estimator = estimator
        self.meta = dict(meta or {})

    # ------------------------------------------------------------------ encoding
    @property
    def keys(self) -> list[str]:
        return [p.key for p in self.parameters]

    @property
    def output_names(self) -> list[str]:
        return [o["name"] for o in self.outputs]

    @property
    def limits(self) -> dict:
        return {o["name"]: o["limit"] for o in self.outputs if o.get("limit") is not None}

    def _columns(self, points) -> dict[str, np.ndarray]:
        if isinstance(points, dict) and all(np.ndim(v) >= 1 for v in points.values()):
            cols = {k: np.asarray(v) for k, v in points.items()}
        else:
            pts = [points] if isinstance(points, dict) else list(points)
            cols = {k: np.array([p[k] for p in pts if k in p]) for k in self.keys}
            missing = [k for k in self.keys if len(cols[k]) != len(pts)]
            if missing:
                raise ValueError(f"surrogate inputs missing: {', '.join(missing)} (needs "
                                 f"{', '.join(self.keys)})")
        for k in self.keys:
            if k not in cols:
                raise ValueError(f"surrogate input {k!r} missing (needs {', '.join(self.keys)})")
        n = {len(v) for v in cols.values()}
        if len(n) != 1:
            raise ValueError("surrogate inputs of different lengths")
        return cols

    def check_inputs(self, cols: dict[str, np.ndarray]) -> None:
        """Refuse what the scenario schema refuses (a speed of -10 km/h, an unknown
        vessel type, a force beyond the largest published impact), with the schema's
        message: each numeric input's extremes and non-finite values, each categorical
        input's distinct values."""
        from ttb_env.scenario import ScenarioError, check_value

        for p in self.parameters:
            v = np.asarray(cols[p.key])
            if v.size == 0:
                continue
            if p.categorical or v.dtype.kind in "OUS":
                probe = list(dict.fromkeys(v.tolist()))
            else:
                x = v.astype(float)
                bad = ~np.isfinite(x)
                probe = [x[bad][0]] if bad.any() else [x.min(), x.max()]
            try:
                for value in probe:
                    check_value(p.key, value.item() if hasattr(value, "item") else value)
            except ScenarioError as exc:
                if str(exc).startswith("unknown scenario key"):
                    continue                     # an input that is not a scenario value
                raise

    def out_of_range(self, points) -> list[str]:
        """The inputs of ``points`` outside the training ranges, each as ``key = value
        (trained low to high unit)`` (its first such value)."""
        cols = self._columns(points)
        out = []
        for p in self.parameters:
            if p.categorical:
                continue
            x = np.asarray(cols[p.key], float)
            tol = 1e-9 * max(abs(p.low), abs(p.high), 1.0)
            off = (x < p.low - tol) | (x > p.high + tol)
            if off.any():
                out.append(f"{p.key} = {x[off][0]:g} (trained {p.low:g} to {p.high:g}"
                           f"{' ' + p.unit if p.unit else ''})")
        return out

    def encode(self, points) -> tuple[np.ndarray, np.ndarray]:
        """Features (n, d) and the in-range flag (n,) of points (a list of dicts, one
        dict, or a dict of arrays); inputs the scenario schema refuses raise its
        :class:`~ttb_env.scenario.ScenarioError`."""
        cols = self._columns(points)
        self.check_inputs(cols)
        feats, ok = [], None
        for p in self.parameters:
            v = cols[p.key]
            if p.categorical:
                hits = [_same(v, lv) for lv in p.levels]
                known = np.any(hits, axis=0)
                if not known.all():
                    bad = v[~known][0]
                    raise ValueError(f"{p.key} = {getattr(bad, 'item', lambda: bad)()!r}: the "
                                     f"surrogate knows only {', '.join(map(str, p.levels))}")
                feats += [h.astype(float) for h in hits]
                inr = np.ones(len(v), bool)
            else:
                x = v.astype(float)
                span = (p.high - p.low) or 1.0
                feats.append((x - p.low) / span)
                tol = 1e-9 * max(abs(p.low), abs(p.high), 1.0)
                inr = (x >= p.low - tol) & (x <= p.high + tol)
            ok = inr if ok is None else ok & inr
        return np.column_stack(feats), ok

    # ------------------------------------------------------------------ training
    @classmethod
    def from_store(cls, store, estimator: str = "ensemble", outputs=None, **params) -> "Surrogate":
        """Fit a surrogate to the successful runs of ``store`` (a folder or
        :class:`CampaignStore`); ``outputs`` is a list of run-JSON names (default: the
        indices of :data:`OUTPUTS` present in the store); ``params`` go to the estimator."""
        sur, X, Y, st, rows = cls._prepare(store, outputs)
        if estimator not in ESTIMATORS:
            raise ValueError(f"estimator {estimator!r}: one of {', '.join(ESTIMATORS)}")
        sur.estimator = ESTIMATORS[estimator](**params).fit(X, Y)
        fixed = {c[len(INPUT_PREFIX):]: rows[0][c] for c in rows[0]
                 if c.startswith(INPUT_PREFIX)
                 and c[len(INPUT_PREFIX):] not in sur.keys + [SEED_KEY]}
        meta = st.metadata()
        sur.meta = {
            "estimator": estimator, "scenario": meta["scenario"]["name"],
            "scenario_hash": meta["scenario_hash"], "fixed_inputs": fixed,
            "scenario_train": _scenario_train(meta["scenario"], fixed),
            "training_data": {"store": str(st.path), "n_runs": int(X.shape[0]),
                              "n_dropped_nonfinite": len(rows) - int(X.shape[0]),
                              "sha256": data_hash(X, Y)},
            "campaign_solver_versions": sorted({r["solver_version"] for r in rows}),
            "package_version": PACKAGE_VERSION, "solver_version": SOLVER_VERSION,
            "created": datetime.now(timezone.utc).isoformat(timespec="seconds")}
        return sur

    @classmethod
    def _prepare(cls, store, outputs=None):
        """An unfitted surrogate of ``store`` and its training data ``(sur, X, Y, store,
        rows)`` (rows with a non-finite index are left out of X and Y)."""
        st = store if isinstance(store, CampaignStore) else CampaignStore(store)
        params_ = store_parameters(st)
        table = st.table("ok")
        if table.num_rows == 0:
            raise ValueError(f"{st.path}: no successful runs to learn from")
        wanted = [o for o in OUTPUTS if o[0] in table.column_names
                  and (outputs is None or o[1] in outputs)]
        if outputs is not None:
            unknown = set(outputs) - {o[1] for o in wanted}
            if unknown:
                raise ValueError(f"outputs {sorted(unknown)} are not in the store (have "
                                 f"{', '.join(o[1] for o in OUTPUTS if o[0] in table.column_names)})")
        # an input that varies in the data but is not a feature would be unmodelled
        for c in table.column_names:
            if c.startswith(INPUT_PREFIX) and c[len(INPUT_PREFIX):] not in \
                    [p.key for p in params_] + [SEED_KEY]:
                if len(set(table.column(c).to_pylist())) > 1:
                    raise ValueError(f"{st.path}: input {c[len(INPUT_PREFIX):]} varies "
                                     "between runs but is in no recorded design")
        rows = table.to_pylist()
        versions = {(r["package_version"], r["solver_version"]) for r in rows}
        if len(versions) > 1:
            raise ValueError(f"{st.path}: runs of several code versions {sorted(versions)}; "
                             "a surrogate learns one solver: use a store of one version")
        pts = [{p.key: r[INPUT_PREFIX + p.key] for p in params_} for r in rows]
        Y = np.array([[r[o[0]] for o in wanted] for r in rows], float)
        keep = np.isfinite(Y).all(1)
        limits = _limits_from(table)
        outs = [{"name": o[1], "column": o[0], "unit": o[2], "limit": limits.get(o[1])}
                for o in wanted]
        sur = cls(params_, outs, None)
        X, _ = sur.encode([p for p, k in zip(pts, keep) if k])
        return sur, X, Y[keep], st, rows

    # ------------------------------------------------------------------ prediction
    def predict(self, points, return_std: bool = True) -> dict:
        """``{name: {"mean": (n,), "std": (n,)}, ..., "in_range": (n,)}``."""
        X, ok = self.encode(points)
        mean, std = self.estimator.predict(X, return_std=True)
        mean, std = np.atleast_2d(mean.T).T, np.atleast_2d(std.T).T
        out = {o["name"]: ({"mean": mean[:, j], "std": std[:, j]} if return_std
                           else {"mean": mean[:, j]}) for j, o in enumerate(self.outputs)}
        out["in_range"] = ok
        return out

    def exceedance_probability(self, points, limits: dict | None = None) -> np.ndarray:
        """Probability (n,) that a point's crossing exceeds a safety limit:
        ``1 - prod_i Phi((limit_i - mean_i) / std_i)`` over the safety outputs (max Y/Q,
        max dQ/Q0; taken as independent, the std covering the irregularity scatter).
        ``limits``: ``{output name: limit}``, default the campaign's."""
        return self.exceedance_from(self.predict(points), limits)

    def exceedance_from(self, pred: dict, limits: dict | None = None) -> np.ndarray:
        """:meth:`exceedance_probability` of a :meth:`predict` result already at hand
        (a caller that also wants the means asks the ensemble once)."""
        from scipy.stats import norm

        lim = {**self.limits, **(limits or {})}
        safe = np.ones(len(pred["in_range"]))
        for name in SAFETY_OUTPUTS:
            if name not in pred or name not in lim:
                raise ValueError(f"exceedance_probability: no {name} prediction or limit")
            m, sd = pred[name]["mean"], np.maximum(pred[name]["std"], 1e-12)
            safe *= norm.cdf((lim[name] - m) / sd)
        return 1.0 - safe

    def clip_to_range(self, points):
        """``points`` (a list of dicts, or a dict of columns) with every numeric input
        clipped to the campaign's range: the caller accepts the nearest trained state
        (the speed-control environments and the planner do, and say so)."""
        rng = {p.key: (p.low, p.high) for p in self.parameters if not p.categorical}
        if isinstance(points, dict):
            return {k: (np.clip(np.asarray(v, float), *rng[k]) if k in rng else v)
                    for k, v in points.items()}
        return [{k: (float(min(max(v, rng[k][0]), rng[k][1])) if k in rng else v)
                 for k, v in p.items()} for p in points]

    def predict_components(self, points) -> dict:
        """``{name: (mean, aleatoric std, epistemic std)}`` (active learning uses the
        epistemic part: the data's own scatter cannot be learned away)."""
        X, _ = self.encode(points)
        mean, alea, epi = self.estimator.predict_components(X)
        return {o["name"]: (mean[:, j], alea[:, j], epi[:, j]) for j, o in enumerate(self.outputs)}

    # ------------------------------------------------------------------ persistence
    def save(self, path) -> Path:
        import torch

        path = Path(path)
        path.mkdir(parents=True, exist_ok=True)
        tensors, est_meta = self.estimator.state()
        buf = io.BytesIO()
        torch.save(tensors, buf)
        atomic_write(path / "model.pt", buf.getvalue())
        meta = {**self.meta, "estimator_state": est_meta,
                "inputs": [p.to_dict() for p in self.parameters], "outputs": self.outputs}
        atomic_write(path / "metadata.json", json.dumps(meta, indent=2, default=str).encode())
        return path

    @classmethod
    def load(cls, path) -> "Surrogate":
        import torch

        path = Path(path)
        if not (path / "metadata.json").is_file():
            raise FileNotFoundError(f"{path}: no surrogate (metadata.json missing)")
        meta = json.loads((path / "metadata.json").read_text())
        tensors = torch.load(path / "model.pt", weights_only=True, map_location="cpu")
        est = ESTIMATORS[meta["estimator"]].from_state(tensors, meta["estimator_state"])
        params = [Parameter.from_dict(d) for d in meta["inputs"]]
        rest = {k: v for k, v in meta.items() if k not in ("inputs", "outputs", "estimator_state")}
        warn_solver_version(f"surrogate {path}", meta.get("solver_version"),
                            meta.get("rebuild", "its campaign and 'ttb surrogate train'"))
        return cls(params, meta["outputs"], est, rest)


def _scenario_train(scen: dict, fixed: dict) -> dict | None:
    """The campaign's train (consist, coaches, line speed), for users that must match it."""
    if "data" not in scen:
        return None
    from ttb_env.scenario import apply_overrides, validate
    from ttb_env.registry import TRAINS

    from .space import overrides as as_overrides

    s = validate(apply_overrides(scen["data"], list(scen.get("overrides", []))
                                 + as_overrides(fixed)))
    return {"consist": s.train.consist,
            "n_coaches": len(TRAINS[s.train.consist].coaches[: s.train.n_coaches or None]),
            "event_trigger": s.event.trigger, "event_pier": s.event.pier}


def data_hash(X: np.ndarray, Y: np.ndarray) -> str:
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(X, float).tobytes())
    h.update(np.ascontiguousarray(Y, float).tobytes())
    return h.hexdigest()


# ---------------------------------------------------------------------- held-out checks
def scores(y: np.ndarray, mean: np.ndarray, std: np.ndarray, n_std: float = 2.0) -> dict:
    """R2 and RMSE of the mean, the share within ``n_std`` std, the mean std and the mean
    Gaussian negative log-likelihood (a proper score of mean and std together)."""
    res = y - mean
    ss = float(np.sum((y - y.mean()) ** 2))
    return {"r2": 1.0 - float(np.sum(res**2)) / ss if ss > 0 else float("nan"),
            "rmse": float(np.sqrt(np.mean(res**2))),
            f"within_{n_std:g}_std": float(np.mean(np.abs(res) <= n_std * std)),
            "mean_std": float(np.mean(std)),
            "nll": float(np.mean(0.5 * np.log(2 * np.pi * std**2) + 0.5 * (res / std) ** 2))}


def cross_validate(store, estimator: str = "ensemble", folds: int = 5, seed: int = 0,
                   outputs=None, **params) -> dict:
    """K-fold cross-validation on the training store alone (for choosing
    hyper-parameters without touching a held-out campaign): per output, the
    :func:`scores` of the out-of-fold predictions."""
    sur, X, Y, _, _ = Surrogate._prepare(store, outputs)
    rng = np.random.default_rng(seed)
    fold = rng.permutation(X.shape[0]) % folds
    M, S = np.zeros_like(Y), np.zeros_like(Y)
    for k in range(folds):
        est = ESTIMATORS[estimator](**params).fit(X[fold != k], Y[fold != k])
        m, s = est.predict(X[fold == k], return_std=True)
        M[fold == k], S[fold == k] = m.reshape(-1, Y.shape[1]), s.reshape(-1, Y.shape[1])
    out = {o["name"]: scores(Y[:, j], M[:, j], S[:, j]) for j, o in enumerate(sur.outputs)}
    return {"folds": folds, "n_runs": int(X.shape[0]), "estimator": estimator,
            "params": {k: (list(v) if isinstance(v, tuple) else v) for k, v in params.items()},
            "outputs": out}


def check_heldout(sur: Surrogate, st: CampaignStore, rows: list[dict]) -> None:
    """A held-out store must hold runs of what the surrogate learned: the same scenario
    and base overrides (the campaign's hash: a train of another length differs), the same
    fixed inputs and the same solver version; else ``ValueError`` naming the
    difference."""
    meta = st.metadata() or {}
    want = sur.meta.get("scenario_hash")
    if want is not None and meta.get("scenario_hash") != want:
        raise ValueError(f"held-out store {st.path}: its runs are of scenario "
                         f"{meta.get('scenario', {}).get('name')!r} with other data or base "
                         f"overrides (hash {str(meta.get('scenario_hash'))[:12]}) than the "
                         f"surrogate's training store (hash {want[:12]}): run it with the "
                         "same scenario and --fix values")
    for key, value in (sur.meta.get("fixed_inputs") or {}).items():
        got = {r.get(INPUT_PREFIX + key) for r in rows}
        if got != {value}:
            raise ValueError(f"held-out store {st.path}: {key} = {sorted(map(str, got))}, the "
                             f"surrogate was trained at {key} = {value!r}")
    fixed = sur.meta.get("fixed_inputs") or {}
    extra = sorted(c[len(INPUT_PREFIX):] for c in rows[0] if c.startswith(INPUT_PREFIX)
                   and c[len(INPUT_PREFIX):] not in [*sur.keys, SEED_KEY, *fixed])
    if extra:
        raise ValueError(f"held-out store {st.path}: its runs set {', '.join(extra)}, which the "
                         "surrogate's training runs left at the scenario's value")
    versions = {r["solver_version"] for r in rows}
    trained = set(sur.meta.get("campaign_solver_versions") or [])
    if trained and not versions <= trained:
        raise ValueError(f"held-out store {st.path}: runs of solver version(s) "
                         f"{sorted(versions)}, the surrogate learned {sorted(trained)}")


def evaluate(sur: Surrogate, store, n_std: float = 2.0) -> dict:
    """Accuracy on the runs of another store (held out: drawn by another seed).

    Per output: the :func:`scores` (R2, RMSE, the share of runs within ``n_std``
    predicted std, a Gaussian giving 95.4 % at 2 std, NLL); for the safety outputs, the
    share misclassified safe/unsafe at the scenario's limits by the predicted mean, and
    overall (unsafe when any safety index exceeds its limit).
    """
    st = store if isinstance(store, CampaignStore) else CampaignStore(store)
    rows = st.table("ok").to_pylist()
    if not rows:
        raise ValueError(f"{st.path}: no successful runs")
    check_heldout(sur, st, rows)
    pts = [{k: r[INPUT_PREFIX + k] for k in sur.keys} for r in rows]
    pred = sur.predict(pts)
    out: dict = {"n_runs": len(rows), "in_range": int(pred["in_range"].sum()), "outputs": {}}
    unsafe_obs = np.zeros(len(rows), bool)
    unsafe_pred = np.zeros(len(rows), bool)
    for o in sur.outputs:
        y = np.array([r.get(o["column"]) for r in rows], float)
        m, s = pred[o["name"]]["mean"], pred[o["name"]]["std"]
        ok = np.isfinite(y)
        d = scores(y[ok], m[ok], s[ok], n_std)
        lim = o.get("limit")
        if lim is not None and o["name"] in SAFETY_OUTPUTS:
            yo, yp = y > lim, m > lim
            d.update(limit=lim, unsafe_observed=int(np.sum(yo & ok)),
                     misclassified=float(np.mean((yo != yp)[ok])))
            unsafe_obs |= yo & ok
            unsafe_pred |= yp
        out["outputs"][o["name"]] = d
    out["misclassified"] = float(np.mean(unsafe_obs != unsafe_pred))
    out["unsafe_observed"] = int(unsafe_obs.sum())
    return out
