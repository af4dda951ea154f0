"""Vessel-impact force histories and their application to a pier.

Default shapes (case A, normalised to a unit peak, ``t`` in s from first contact):

- barge: linear rise 0 -> 1 over 0.10 s, then ``exp(-(t - 0.10)/0.25)``, cut at 1.5 s;
- bulb: ``max(exp(-((t-0.25)/0.10)^2), 0.9 exp(-((t-0.75)/0.15)^2), 0.5 on 0.25<t<0.75)``,
  cut at 1.2 s.

They are sampled at ``sample_rate_hz`` (50 Hz in the publication) and interpolated
linearly between samples, like a measured record. A user CSV gives ``(t, force)`` rows.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def barge_shape(t: np.ndarray) -> np.ndarray:
    """Normalised barge impact: impulse-like single peak at 0.10 s."""
    t = np.asarray(t, float)
    out = np.where(t < 0.10, t / 0.10, np.exp(-(t - 0.10) / 0.25))
    return np.where((t < 0) | (t > 1.5), 0.0, out)


def bulb_shape(t: np.ndarray) -> np.ndarray:
    """Normalised bulb-vessel impact: double peak (0.25 s and 0.75 s) with a plateau."""
    t = np.asarray(t, float)
    p1 = np.exp(-(((t - 0.25) / 0.10) ** 2))
    p2 = 0.9 * np.exp(-(((t - 0.75) / 0.15) ** 2))
    plateau = np.where((t > 0.25) & (t < 0.75), 0.5, 0.0)
    out = np.maximum(np.maximum(p1, p2), plateau)
    return np.where((t < 0) | (t > 1.2), 0.0, out)


_SHAPES = {"barge": (barge_shape, 1.5), "bulb": (bulb_shape, 1.2)}


@dataclass(frozen=True)
class ImpactForce:
    """A force history ``F(t)`` in N, zero before ``start_time_s`` and after the record.

    Attributes
    ----------
    t_s : (k,) array
        Sample times from first contact, s (strictly increasing, starting at >= 0).
    force_N : (k,) array
        Force magnitude at the samples, N.
    start_time_s : float
        Time of first contact in the simulation, s.
    """

    t_s: np.ndarray
    force_N: np.ndarray
    start_time_s: float = 0.0

    def __call__(self, t) -> np.ndarray:
        tau = np.asarray(t, float) - self.start_time_s
        return np.interp(tau, self.t_s, self.force_N, left=0.0, right=0.0)

    @property
    def peak_N(self) -> float:
        return float(self.force_N.max())

    @property
    def duration_s(self) -> float:
        return float(self.t_s[-1])

    def impulse_Ns(self) -> float:
        return float(np.trapezoid(self.force_N, self.t_s))


def default_impact(shape: str, peak_force_N: float, start_time_s: float = 0.0,
                   sample_rate_hz: float = 50.0) -> ImpactForce:
    """The default barge or bulb history scaled to ``peak_force_N``."""
    if shape not in _SHAPES:
        raise ValueError(f"impact shape {shape!r}: must be one of {', '.join(_SHAPES)}")
    if peak_force_N <= 0:
        raise ValueError(f"peak force {peak_force_N} N: must be > 0")
    fn, cut = _SHAPES[shape]
    t = np.arange(0.0, cut + 0.5 / sample_rate_hz, 1.0 / sample_rate_hz)
    t = t[t <= cut + 1e-12]
    shape_vals = fn(t)
    return ImpactForce(t, peak_force_N * shape_vals / shape_vals.max(), start_time_s)


_CSV_UNITS = {"force_N": 1.0, "force_kN": 1e3, "force_MN": 1e6, "force_norm": None}


def read_impact_csv(path: str | Path, peak_force_N: float | None = None,
                    start_time_s: float = 0.0) -> ImpactForce:
    """Read a force history from CSV.

    Format: a header row ``t_s,<force column>`` with the force column one of
    ``force_N``, ``force_kN``, ``force_MN`` or ``force_norm`` (a normalised shape scaled
    so that its maximum equals ``peak_force_N``), then one row per sample. Times are
    seconds from first contact, strictly increasing, starting at >= 0; forces are finite
    and >= 0 (the direction is set by the scenario).
    """
    p = Path(path)
    if not p.is_file():
        raise ValueError(f"event.csv = '{p}': no such file")
    with open(p, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise ValueError(f"event.csv = '{p}': empty file")
    header = [h.strip() for h in rows[0]]
    if len(header) != 2 or header[0] != "t_s" or header[1] not in _CSV_UNITS:
        raise ValueError(f"event.csv = '{p}': header must be 't_s,<force>' with <force> one of "
                         f"{', '.join(_CSV_UNITS)}; got {','.join(header)!r}")
    try:
        data = np.array([[float(a), float(b)] for a, b in (r[:2] for r in rows[1:])])
    except (ValueError, TypeError) as exc:
        raise ValueError(f"event.csv = '{p}': every row needs two numbers ({exc})") from None
    if data.shape[0] < 2:
        raise ValueError(f"event.csv = '{p}': needs at least 2 samples, got {data.shape[0]}")
    t, f = data[:, 0], data[:, 1]
    if not np.isfinite(data).all():
        raise ValueError(f"event.csv = '{p}': non-finite value in row "
                         f"{int(np.argwhere(~np.isfinite(data))[0, 0]) + 2}")
    if t[0] < 0 or np.any(np.diff(t) <= 0):
        bad = 2 if t[0] < 0 else int(np.argmax(np.diff(t) <= 0)) + 3
        raise ValueError(f"event.csv = '{p}': times must start at >= 0 s and increase strictly "
                         f"(row {bad})")
    if np.any(f < 0):
        raise ValueError(f"event.csv = '{p}': force must be >= 0 (row {int(np.argmax(f < 0)) + 2}); "
                         "the direction is event.direction")
    scale = _CSV_UNITS[header[1]]
    if scale is None:
        if not peak_force_N or f.max() <= 0:
            raise ValueError(f"event.csv = '{p}': a force_norm column needs a positive "
                             "event.peak_force_MN and a non-zero shape")
        force = f / f.max() * peak_force_N
    else:
        force = f * scale
    return ImpactForce(t, force, start_time_s)


def impact_pattern(fe, pier: int, height_m: float, direction: str) -> np.ndarray:
    """Free-dof load vector of a unit horizontal force on ``pier`` at ``height_m`` above
    its base, in global ``+y`` (``lateral``) or ``+x`` (``longitudinal``)."""
    from ..bridge.builders import pier_line

    f6 = np.zeros(6)
    f6[{"lateral": 1, "longitudinal": 0}[direction]] = 1.0
    return np.asarray(fe.point_matrix(pier_line(pier), height_m).T @ f6).ravel()
