"""Parameter spaces of a campaign and the designs drawn from them.

A parameter is a scenario key (``train.speed_kmh``, ``event.peak_force_MN``,
``event.type``, ``contact.profile``, ``seed``, ...) with a range or a list of levels, in
the key's own unit (the unit the scenario schema gives it). Designs are lists of points,
each a ``{key: value}`` dict that becomes ``--set key=value`` overrides of the scenario.

Categorical parameters are never put through a continuous design: their levels are
crossed (every combination of levels gets its share of the continuous design, drawn from
its own seeded stream), so a 400-point Latin hypercube over speed and force with two
impact types and two profiles is four 100-point Latin hypercubes, one per combination.

The irregularity ``seed`` is a nuisance input: a design draws it per point
(``seeds="per-point"``) or gives every point the same ``n`` seeds (``seeds=n``); the
surrogates treat it as scatter, not as a feature.
"""
from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from ttb_env.scenario import ScenarioError, schema_rows

SEED_KEY = "seed"
SEED_HIGH = 2**31 - 1


@dataclass(frozen=True)
class Parameter:
    """One input of a campaign.

    Parameters
    ----------
    key : str
        Dotted scenario key.
    low, high : float, optional
        Range of a continuous (or integer) parameter, in the key's unit.
    levels : tuple, optional
        Levels of a categorical parameter (strings, or numbers taken as categories).
    integer : bool
        Round a continuous parameter to integers (numbers of coaches, piers).
    unit : str
        The key's unit (from the scenario schema).
    """

    key: str
    low: float | None = None
    high: float | None = None
    levels: tuple | None = None
    integer: bool = False
    unit: str = ""

    def __post_init__(self):
        if self.levels is not None:
            if len(self.levels) == 0:
                raise ScenarioError(f"parameter {self.key}: no levels given")
            if len(set(self.levels)) != len(self.levels):
                raise ScenarioError(f"parameter {self.key}: repeated levels {self.levels}")
            return
        if self.low is None or self.high is None:
            raise ScenarioError(f"parameter {self.key}: give low and high, or levels")
        if not (math.isfinite(self.low) and math.isfinite(self.high)) or self.high < self.low:
            raise ScenarioError(f"parameter {self.key}: range {self.low}:{self.high} is empty "
                                "or not finite (need low <= high)")

    @property
    def categorical(self) -> bool:
        return self.levels is not None

    def to_dict(self) -> dict:
        return {"key": self.key, "low": self.low, "high": self.high,
                "levels": list(self.levels) if self.levels is not None else None,
                "integer": self.integer, "unit": self.unit}

    @classmethod
    def from_dict(cls, d: dict) -> "Parameter":
        lv = d.get("levels")
        return cls(d["key"], d.get("low"), d.get("high"), tuple(lv) if lv is not None else None,
                   bool(d.get("integer", False)), d.get("unit", ""))

    def scale(self, u: np.ndarray) -> np.ndarray:
        """Map unit-interval samples onto the range; an integer parameter takes each of
        its values on an equal share of the interval."""
        u = np.asarray(u, float)
        if self.integer:
            return np.minimum(np.floor(self.low + u * (self.high - self.low + 1)), self.high)
        return self.low + u * (self.high - self.low)


def schema_units() -> dict[str, dict]:
    """Scenario keys with their unit, type and allowed range (from the schema)."""
    return {r["key"]: r for r in schema_rows()}


def _number(text: str, spec: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise ScenarioError(f"{spec!r}: {text!r} is not a number") from None


def _key_meta(key: str) -> dict:
    if key == SEED_KEY:
        return {"unit": "", "type": "int"}
    meta = schema_units().get(key)
    if meta is None:
        raise ScenarioError(f"parameter {key!r}: not a scenario key (see 'ttb scenarios --keys')")
    return meta


def parse_range(spec: str) -> Parameter:
    """``key=a:b`` (continuous) or ``key=l1,l2,...`` (levels) -> :class:`Parameter`."""
    key, sep, rest = spec.partition("=")
    key, rest = key.strip(), rest.strip()
    if not sep or not key or not rest:
        raise ScenarioError(f"{spec!r}: expected key=low:high or key=level1,level2,...")
    meta = _key_meta(key)
    integer = meta["type"] == "int"
    if ":" in rest:
        parts = rest.split(":")
        if len(parts) != 2:
            raise ScenarioError(f"{spec!r}: expected key=low:high")
        return Parameter(key, _number(parts[0], spec), _number(parts[1], spec), integer=integer,
                         unit=meta["unit"])
    return Parameter(key, levels=tuple(_level(v.strip(), meta) for v in rest.split(",")),
                     unit=meta["unit"])


def _level(text: str, meta: dict):
    if meta["type"] in ("float", "int"):
        v = _number(text, text)
        return int(v) if meta["type"] == "int" and v == int(v) else v
    if meta["type"] == "bool":
        if text.lower() not in ("true", "false"):
            raise ScenarioError(f"level {text!r}: expected true or false")
        return text.lower() == "true"
    return text


def parse_grid(spec: str) -> tuple[Parameter, np.ndarray]:
    """``key=a:b:n`` -> the parameter and its n evenly spaced values (``key=l1,l2`` gives
    the levels)."""
    key, sep, rest = spec.partition("=")
    if ":" in rest and rest.count(":") == 2:
        a, b, n = rest.split(":")
        try:
            n_i = int(n)
        except ValueError:
            raise ScenarioError(f"{spec!r}: the number of values {n!r} is not an integer") from None
        if n_i < 1:
            raise ScenarioError(f"{spec!r}: the number of values must be >= 1 (got {n_i})")
        p = parse_range(f"{key}={a}:{b}")
        vals = np.linspace(p.low, p.high, n_i)
        return p, (np.round(vals) if p.integer else vals)
    p = parse_range(spec)
    if not p.categorical:
        raise ScenarioError(f"{spec!r}: a grid needs key=low:high:n or key=l1,l2,...")
    return p, np.array(p.levels, dtype=object)


def _py(v):
    """A JSON- and TOML-friendly Python scalar."""
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.floating,)):
        return float(v)
    if isinstance(v, np.bool_):
        return bool(v)
    return v


@dataclass(frozen=True)
class Design:
    """The points of a campaign with the space they were drawn from."""

    parameters: tuple[Parameter, ...]
    points: tuple[dict, ...]
    method: str
    seed: int

    def __len__(self) -> int:
        return len(self.points)

    def to_dict(self) -> dict:
        return {"method": self.method, "seed": self.seed, "n_points": len(self.points),
                "parameters": [p.to_dict() for p in self.parameters]}


def _with_seeds(points: list[dict], seeds, rng: np.random.Generator) -> list[dict]:
    if seeds in (None, 0):
        return points
    if seeds == "per-point":
        draws = rng.integers(0, SEED_HIGH, size=len(points))
        return [{**p, SEED_KEY: int(s)} for p, s in zip(points, draws)]
    n = int(seeds)
    if n < 1:
        raise ScenarioError(f"seeds = {seeds!r}: give 'per-point' or a count >= 1")
    draws = [int(s) for s in rng.integers(0, SEED_HIGH, size=n)]
    return [{**p, SEED_KEY: s} for p in points for s in draws]


def grid(axes: list[tuple[Parameter, np.ndarray]], fixed: dict | None = None,
         seeds=None, seed: int = 0) -> Design:
    """The full factorial of ``axes`` (parameter, values), ``fixed`` added to every point."""
    keys = [p.key for p, _ in axes]
    pts = [{**(fixed or {}), **{k: _py(v) for k, v in zip(keys, combo)}}
           for combo in itertools.product(*[list(vals) for _, vals in axes])]
    pts = _with_seeds(pts, seeds, np.random.default_rng([seed, 1]))
    return Design(tuple(p for p, _ in axes), tuple(pts), "grid", seed)


def _continuous_design(method: str, d: int, n: int, seed: int) -> np.ndarray:
    if d == 0:
        return np.zeros((n, 0))
    if method == "lhs":
        return qmc.LatinHypercube(d=d, seed=seed).random(n)
    with warnings.catch_warnings():          # Sobol balance needs n = 2^m: allowed, not required
        warnings.simplefilter("ignore", UserWarning)
        return qmc.Sobol(d=d, scramble=True, seed=seed).random(n)


def sample(method: str, parameters: list[Parameter], n: int, seed: int = 0,
           fixed: dict | None = None, seeds=None) -> Design:
    """``n`` points (``method`` 'lhs' or 'sobol') over the continuous parameters, with the
    levels of the categorical ones crossed: each combination of levels gets ``n / k`` of
    the points (k combinations; the first ``n mod k`` one more), drawn from its own
    stream of ``seed``."""
    if method not in ("lhs", "sobol"):
        raise ScenarioError(f"design method {method!r}: must be 'lhs' or 'sobol'")
    if n < 1:
        raise ScenarioError(f"design size n = {n}: must be >= 1")
    cont = [p for p in parameters if not p.categorical]
    cats = [p for p in parameters if p.categorical]
    combos = list(itertools.product(*[p.levels for p in cats])) or [()]
    k = len(combos)
    if n < k:
        raise ScenarioError(f"design size n = {n}: fewer points than the {k} combinations of "
                            f"the categorical levels ({', '.join(p.key for p in cats)})")
    pts: list[dict] = []
    for i, combo in enumerate(combos):
        m = n // k + (1 if i < n % k else 0)
        u = _continuous_design(method, len(cont), m, seed * 1000 + i)
        for row in u:
            pt = dict(fixed or {})
            pt.update({p.key: _py(p.scale(row[j])) for j, p in enumerate(cont)})
            pt.update({p.key: _py(v) for p, v in zip(cats, combo)})
            pts.append(pt)
    pts = _with_seeds(pts, seeds, np.random.default_rng([seed, 2]))
    return Design(tuple(parameters), tuple(pts), method, seed)


def overrides(point: dict) -> list[str]:
    """``--set`` items of a point (strings quoted as TOML strings)."""
    out = []
    for k, v in point.items():
        v = _py(v)
        if isinstance(v, bool):
            out.append(f"{k}={'true' if v else 'false'}")
        elif isinstance(v, str):
            out.append(f"{k}={_toml_string(v)}")
        else:
            out.append(f"{k}={v!r}")
    return out


def _toml_string(v: str) -> str:
    return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
