"""Safety maps: the safety indices over two inputs (train speed x impact peak force, ...)
with the other inputs fixed, from a surrogate in milliseconds or by direct runs.

A map is drawn as the published case-A figures are: filled contours with iso-lines of
max Y/Q and max dQ/Q0 side by side, the limit contour in bold; a second row gives the
surrogate's predicted std. A direct map (a grid campaign of coupled runs, coarser) is
drawn beside it with the surrogate-minus-direct difference, and the limit contour's
error in km/h (the x input's unit) at each fixed y of the direct grid.
"""
from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .space import Parameter, parse_grid
from .surrogate import SAFETY_OUTPUTS, Surrogate


@dataclass
class SafetyMap:
    """Values of the indices on an (ny, nx) grid of two inputs."""

    x_key: str
    y_key: str
    x: np.ndarray
    y: np.ndarray
    fixed: dict
    mean: dict                      # name -> (ny, nx)
    std: dict = field(default_factory=dict)
    limits: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    in_range: np.ndarray | None = None
    source: str = "surrogate"

    def to_dict(self) -> dict:
        return {"source": self.source, "x": {"key": self.x_key, "values": self.x.tolist()},
                "y": {"key": self.y_key, "values": self.y.tolist()}, "fixed": self.fixed,
                "limits": self.limits,
                "mean": {k: v.tolist() for k, v in self.mean.items()},
                "std": {k: v.tolist() for k, v in self.std.items()},
                "in_range": None if self.in_range is None else bool(self.in_range.all()),
                "limit_contours": {k: limit_contour(self, k) for k in self.mean
                                   if k in self.limits}}


def axis(spec: str) -> tuple[Parameter, np.ndarray]:
    """``key=a:b:n`` -> (parameter, values)."""
    p, vals = parse_grid(spec)
    if p.categorical:
        raise ValueError(f"map axis {spec!r}: needs a continuous input key=a:b:n")
    return p, vals.astype(float)


def surrogate_map(sur: Surrogate, x: str, y: str, fixed: dict,
                  allow_extrapolation: bool = False) -> SafetyMap:
    """Evaluate ``sur`` on the grid of axes ``x`` and ``y`` (``key=a:b:n``) with the other
    inputs ``fixed``; out-of-range axes raise unless ``allow_extrapolation``."""
    px, xs = axis(x)
    py, ys = axis(y)
    for key in (px.key, py.key):
        if key not in sur.keys:
            raise ValueError(f"map axis {key}: not an input of the surrogate "
                             f"({', '.join(sur.keys)})")
    missing = [k for k in sur.keys if k not in (px.key, py.key) and k not in fixed]
    if missing:
        raise ValueError(f"map: fix the other inputs with --fix: {', '.join(missing)}")
    extra = [k for k in fixed if k not in sur.keys]
    if extra:
        raise ValueError(f"map: {', '.join(extra)} not an input of the surrogate "
                         f"({', '.join(sur.keys)})")
    X, Y = np.meshgrid(xs, ys)
    cols = {px.key: X.ravel(), py.key: Y.ravel(),
            **{k: np.full(X.size, v, dtype=object if isinstance(v, str) else float)
               for k, v in fixed.items()}}
    pred = sur.predict(cols)
    inr = pred["in_range"].reshape(X.shape)
    if not inr.all() and not allow_extrapolation:
        bounds = ", ".join(f"{p.key} {p.low:g}..{p.high:g}" for p in sur.parameters
                           if not p.categorical)
        raise ValueError(f"map: {int((~inr).sum())} of {inr.size} grid points lie outside "
                         f"the surrogate's training ranges ({bounds}); narrow the axes or "
                         "pass --allow-extrapolation (flagged in the outputs)")
    units = {o["name"]: o["unit"] for o in sur.outputs}
    return SafetyMap(px.key, py.key, xs, ys, dict(fixed),
                     {k: pred[k]["mean"].reshape(X.shape) for k in sur.output_names},
                     {k: pred[k]["std"].reshape(X.shape) for k in sur.output_names},
                     sur.limits, units, inr)


def direct_map(scenario, x: str, y: str, fixed: dict, store, executor=None,
               workers: int | None = None, base_overrides=(), outputs=None,
               progress: bool = True) -> SafetyMap:
    """The same map by coupled runs on the grid (a campaign into ``store``; resumable);
    ``scenario`` is a name, a path or a :func:`~surrogates.campaign.scenario_spec`."""
    from .campaign import run_campaign, scenario_spec
    from .space import grid
    from .store import CampaignStore
    from .surrogate import OUTPUTS

    px, xs = axis(x)
    py, ys = axis(y)
    design = grid([(px, xs), (py, ys)], fixed)
    spec = scenario if isinstance(scenario, dict) else scenario_spec(scenario, base_overrides)
    run_campaign(spec, design, store, executor, workers=workers, progress=progress)
    from .campaign import point_hash
    latest = CampaignStore(store).latest()
    names = [o for o in OUTPUTS if outputs is None or o[1] in outputs]
    mean = {o[1]: np.full((ys.size, xs.size), np.nan) for o in names}
    limits = {}
    for p in design.points:
        r = latest.get(point_hash(spec, p))
        if r is None or r["status"] != "ok":
            continue
        i = int(np.argmin(np.abs(ys - p[py.key])))
        j = int(np.argmin(np.abs(xs - p[px.key])))
        for col, name, _, ex in names:
            mean[name][i, j] = r.get(col, np.nan)
            if ex and r.get(f"train.exceedances.{ex}.limit") is not None:
                limits[name] = r[f"train.exceedances.{ex}.limit"]
    return SafetyMap(px.key, py.key, xs, ys, dict(fixed), mean, {}, limits,
                     {o[1]: o[2] for o in names}, None, "direct")


def limit_contour(m: SafetyMap, name: str) -> list[float | None]:
    """For each y of the map, the smallest x at which ``name`` reaches its limit (linear
    interpolation between finite grid points; None where it stays below)."""
    lim = m.limits.get(name)
    v = m.mean[name]
    out = []
    for row in v:
        xs = None
        ok = np.nonzero(np.isfinite(row))[0]        # a failed direct run is a gap
        if lim is not None and ok.size:
            r, x = row[ok], m.x[ok]
            idx = np.nonzero(r >= lim)[0]
            if idx.size:
                j = idx[0]
                if j == 0:
                    xs = float(x[0])
                else:
                    f = (lim - r[j - 1]) / (r[j] - r[j - 1])
                    xs = float(x[j - 1] + f * (x[j] - x[j - 1]))
        out.append(xs)
    return out


def compare(sur_map: SafetyMap, direct: SafetyMap) -> dict:
    """Surrogate against direct runs on the direct grid: the differences per index and
    the limit contour's error in x units at each direct y."""
    from scipy.interpolate import RegularGridInterpolator

    out: dict = {}
    for name in SAFETY_OUTPUTS:
        if name not in sur_map.mean or name not in direct.mean:
            continue
        f = RegularGridInterpolator((sur_map.y, sur_map.x), sur_map.mean[name])
        Yg, Xg = np.meshgrid(direct.y, direct.x, indexing="ij")
        s = f(np.column_stack([Yg.ravel(), Xg.ravel()])).reshape(Yg.shape)
        diff = s - direct.mean[name]
        ok = np.isfinite(diff)
        if not ok.any():
            continue
        sur_c = limit_contour(SafetyMap(sur_map.x_key, sur_map.y_key, direct.x, direct.y, {},
                                        {name: s}, limits=direct.limits), name)
        dir_c = limit_contour(direct, name)
        err = [None if a is None or b is None else a - b for a, b in zip(sur_c, dir_c)]
        agree = [(a is None) == (b is None) for a, b in zip(sur_c, dir_c)]
        out[name] = {"difference": diff.tolist(), "max_abs_difference": float(np.abs(diff[ok]).max()),
                     "rms_difference": float(np.sqrt(np.mean(diff[ok] ** 2))),
                     "limit_contour_x": {"surrogate": sur_c, "direct": dir_c, "error": err,
                                         "rows_agreeing_on_a_crossing": int(sum(agree)),
                                         "rows": len(agree)}}
    return out


# ---------------------------------------------------------------------- output
LABELS = {"max_derailment_coefficient": "max Y/Q", "max_unloading_ratio": "max dQ/Q0",
          "train.speed_kmh": "train speed [km/h]", "event.peak_force_MN": "impact peak force [MN]"}


def _label(key: str, unit: str = "") -> str:
    return LABELS.get(key, f"{key} [{unit}]" if unit else key)


def _panel(ax, m: SafetyMap, vals, name, title, cmap="viridis", limit=True):
    cf = ax.contourf(m.x, m.y, vals, levels=14, cmap=cmap)
    cs = ax.contour(m.x, m.y, vals, levels=7, colors="k", linewidths=0.5)
    ax.clabel(cs, fontsize=7, fmt="%.2f")
    lim = m.limits.get(name)
    if limit and lim is not None and np.nanmin(vals) < lim < np.nanmax(vals):
        ax.contour(m.x, m.y, vals, levels=[lim], colors="r", linewidths=2.2)
        ax.plot([], [], "r", lw=2.2, label=f"limit {lim:g}")
        ax.legend(loc="upper right", fontsize=7)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel(_label(m.x_key))
    ax.set_ylabel(_label(m.y_key))
    return cf


def plot_map(m: SafetyMap, path: Path, title: str = "", direct: SafetyMap | None = None) -> Path:
    """PNG: mean (top) and std (bottom) of Y/Q and dQ/Q0; with ``direct``, a third column
    pair: the direct map and surrogate minus direct."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n in SAFETY_OUTPUTS if n in m.mean]
    ncol = len(names) * (2 if direct is not None else 1)
    fig, axes = plt.subplots(2, ncol, figsize=(4.6 * ncol, 7.6), squeeze=False)
    for j, name in enumerate(names):
        ax = axes[0, j]
        fig.colorbar(_panel(ax, m, m.mean[name], name, f"{_label(name)}: {m.source} mean"), ax=ax)
        if name in m.std and m.std[name].size:
            ax = axes[1, j]
            fig.colorbar(_panel(ax, m, m.std[name], name, f"{_label(name)}: predicted std",
                                cmap="magma", limit=False), ax=ax)
        else:
            axes[1, j].axis("off")
        if direct is not None and name in direct.mean:
            ax = axes[0, len(names) + j]
            fig.colorbar(_panel(ax, direct, direct.mean[name], name,
                                f"{_label(name)}: direct runs ({direct.x.size}x{direct.y.size})"),
                         ax=ax)
            ax.plot(*np.meshgrid(direct.x, direct.y), "k.", ms=3)
            cmp = compare(m, direct)[name]
            ax = axes[1, len(names) + j]
            d = np.array(cmp["difference"])
            v = np.nanmax(np.abs(d)) or 1.0
            pc = ax.pcolormesh(direct.x, direct.y, d, cmap="RdBu_r", vmin=-v, vmax=v,
                               shading="nearest")
            fig.colorbar(pc, ax=ax)
            ax.set_title(f"{_label(name)}: surrogate - direct (rms {cmp['rms_difference']:.3f})",
                         fontsize=9)
            ax.set_xlabel(_label(m.x_key))
            ax.set_ylabel(_label(m.y_key))
    fixed = ", ".join(f"{k}={v}" for k, v in m.fixed.items())
    fig.suptitle(f"{title}  ({fixed})" if title else fixed, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_map(m: SafetyMap, out: Path, stem: str = "map") -> dict:
    """``stem.csv`` (one row per grid point) and ``stem.json``; returns the paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = list(m.mean)
    with open(out / f"{stem}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow([m.x_key, m.y_key] + [f"{n}.mean" for n in names]
                   + [f"{n}.std" for n in names if n in m.std])
        for i, yv in enumerate(m.y):
            for j, xv in enumerate(m.x):
                w.writerow([f"{xv:.6g}", f"{yv:.6g}"] + [f"{m.mean[n][i, j]:.6g}" for n in names]
                           + [f"{m.std[n][i, j]:.6g}" for n in names if n in m.std])
    (out / f"{stem}.json").write_text(json.dumps(m.to_dict(), indent=1))
    return {"csv": str(out / f"{stem}.csv"), "json": str(out / f"{stem}.json")}
