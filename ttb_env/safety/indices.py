"""Runability indices and their limits.

Per wheel: ``Q`` (vertical force on the rail), ``Y`` (lateral force on the rail, positive
outwards), derailment coefficient ``Y/Q`` and unloading ratio ``dQ/Q0 = (Q0 - Q)/Q0``;
per wheelset the lateral axle force ``H`` (sum of the lateral forces, track axes); car
body lateral and vertical accelerations above the bogie centres; Sperling ride indices.
Every limit is a configurable value with its source (``physics.md``):

| index | default | source |
|---|---|---|
| Y/Q | 1.2 | EN 14363 (straight track, as used in the vessel-collision study); 0.8 in curves / TB 10621 |
| dQ/Q0 | 0.9 | EN 14067-6 (as used in the vessel-collision study); 0.6 GB 5599 / TB 10621 |
| H | alpha (10 + P0/3) kN | Prud'homme, EN 14363 (alpha = 1 passenger, 0.85 freight) |
| car body vertical / lateral | 1.3 / 1.0 m/s^2 | TB 10621 |
| Sperling | 2.75 | GB 5599 ("good") |

Processing (``filter``): ``"none"`` uses the raw signals; ``"en14363"`` low-passes Y, Q
and H at 20 Hz (4th-order Butterworth, zero phase) and takes the 2 m sliding mean over
the distance travelled, as EN 14363 prescribes for Y/Q and H.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, sosfiltfilt

LIMIT_SOURCES = {
    "derailment_coefficient": "EN 14363 straight track (1.2) as in the vessel-collision study",
    "unloading_ratio": "EN 14067-6 (0.9) as in the vessel-collision study",
    "lateral_axle_force_N": "Prud'homme, EN 14363: alpha (10 + P0/3) kN",
    "carbody_vertical_m_s2": "TB 10621",
    "carbody_lateral_m_s2": "TB 10621",
    "sperling": "GB 5599 grade 'good'",
}


@dataclass(frozen=True)
class Limits:
    derailment_coefficient: float = 1.2
    unloading_ratio: float = 0.9
    axle_force_alpha: float = 1.0
    carbody_vertical_m_s2: float = 1.3
    carbody_lateral_m_s2: float = 1.0
    sperling: float = 2.75

    def lateral_axle_force_N(self, Q0: float) -> float:
        """Prud'homme limit for static wheel load ``Q0`` (N): P0 = 2 Q0."""
        P0_kN = 2 * Q0 / 1e3
        return self.axle_force_alpha * (10.0 + P0_kN / 3.0) * 1e3


def derailment_coefficient(Y: np.ndarray, Q: np.ndarray, Q0: np.ndarray,
                           min_load: float = 0.1) -> np.ndarray:
    """Y/Q; NaN where ``Q < min_load Q0`` (the wheel is nearly unloaded or lifted, and
    the quotient says nothing: the unloading ratio reports that case)."""
    Q0 = np.broadcast_to(Q0, np.shape(Q))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.asarray(Y) / np.asarray(Q)
    return np.where(np.asarray(Q) >= min_load * Q0, r, np.nan)


def unloading_ratio(Q: np.ndarray, Q0: np.ndarray) -> np.ndarray:
    """dQ/Q0 = (Q0 - Q)/Q0 (1 at wheel lift)."""
    return (Q0 - np.asarray(Q)) / Q0


def lowpass(signal: np.ndarray, fs: float, fc: float = 20.0, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass along axis 0."""
    if fc >= 0.5 * fs:
        return np.asarray(signal)
    sos = butter(order, fc, fs=fs, output="sos")
    if signal.shape[0] <= 3 * (2 * order + 1):
        return np.asarray(signal)
    return sosfiltfilt(sos, signal, axis=0)


def sliding_mean(signal: np.ndarray, distance: np.ndarray, window_m: float = 2.0) -> np.ndarray:
    """Centred sliding mean over ``window_m`` of travelled distance (axis 0)."""
    d = np.asarray(distance, float)
    if d.size < 2:
        return np.asarray(signal)
    step = np.median(np.diff(d))
    n = max(1, int(round(window_m / step))) if step > 0 else 1
    if n <= 1:
        return np.asarray(signal)
    kernel = np.ones(n) / n
    pad = n // 2
    x = np.asarray(signal, float)
    xp = np.concatenate([np.repeat(x[:1], pad, 0), x, np.repeat(x[-1:], n - 1 - pad, 0)])
    out = np.apply_along_axis(lambda c: np.convolve(c, kernel, mode="valid"), 0, xp)
    return out


def sperling_weighting(f: np.ndarray, direction: str) -> np.ndarray:
    """Sperling's frequency weighting F(f) (vertical or lateral)."""
    f = np.asarray(f, float)
    if direction == "vertical":
        return np.where(f < 5.9, 0.325 * f**2, np.where(f < 20.0, 400.0 / f**2, 1.0))
    if direction == "lateral":
        return np.where(f < 5.4, 0.8 * f**2, np.where(f < 26.0, 650.0 / f**2, 1.0))
    raise ValueError(f"direction {direction!r}: 'vertical' or 'lateral'")


def sperling(acc: np.ndarray, fs: float, direction: str, band=(0.5, 30.0)) -> float:
    """Sperling index ``W = 0.896 (sum_i a_i^3 F(f_i)/f_i)^(1/10)`` with ``a_i`` the
    single-sided amplitude spectrum of ``acc`` (m/s^2, converted to cm/s^2)."""
    a = np.asarray(acc, float) - np.mean(acc)
    n = a.size
    if n < 8:
        return 0.0
    spec = np.abs(np.fft.rfft(a)) * 2.0 / n * 100.0          # cm/s^2 amplitudes
    f = np.fft.rfftfreq(n, 1.0 / fs)
    m = (f >= band[0]) & (f <= band[1])
    total = float(np.sum(spec[m] ** 3 * sperling_weighting(f[m], direction) / f[m]))
    return 0.896 * total ** 0.1 if total > 0 else 0.0


def train_summary(res, limits: Limits, filter: str = "none") -> dict:
    """The ``train`` block of a run summary from a :class:`TrainResult`; maxima are
    taken while each wheelset is on the bridge."""
    Q, Y, Q0 = res.Q, res.Y, res.Q0
    H = res.lateral_axle_force()
    dt = float(np.median(np.diff(res.time_s))) if res.time_s.size > 1 else 1.0
    if filter == "en14363":
        fs = 1.0 / dt
        Q, Y, H = (lowpass(a, fs) for a in (Q, Y, H))
        Q, Y, H = (sliding_mean(a, res.head_x_m) for a in (Q, Y, H))
    on = res.on_bridge()
    yq = derailment_coefficient(Y, Q, Q0[None, :, None])
    dq = unloading_ratio(Q, Q0[None, :, None])
    yq_on = np.where(on[:, :, None], yq, np.nan)
    dq_on = np.where(on[:, :, None], dq, np.nan)
    H_on = np.where(on, np.abs(H), np.nan)
    lift = bool(np.any((Q <= 0.0) & on[:, :, None]))

    def nanmax(a, axis=None):
        """Maximum ignoring NaN (samples off the bridge or unloaded); NaN if none."""
        m = np.max(np.where(np.isnan(a), -np.inf, a), axis=axis)
        return np.where(np.isneginf(m), np.nan, m)

    per_ws = []
    yq_ws = nanmax(yq_on, axis=(0, 2)) if yq_on.size else []
    for w in range(Q0.size):
        per_ws.append({"wheelset": w + 1, "coach": w // 4 + 1,
                       "max_derailment_coefficient": _f(nanmax(yq_on[:, w])),
                       "max_unloading_ratio": _f(nanmax(dq_on[:, w])),
                       "max_lateral_axle_force_N": _f(nanmax(H_on[:, w]))})
    cb = res.carbody_acc
    fs = 1.0 / dt
    cb_lat = float(np.abs(cb[..., 0]).max()) if cb.size else 0.0
    cb_ver = float(np.abs(cb[..., 1]).max()) if cb.size else 0.0
    sp_lat = max((sperling(cb[:, c, p, 0], fs, "lateral") for c in range(cb.shape[1])
                  for p in range(2)), default=0.0)
    sp_ver = max((sperling(cb[:, c, p, 1], fs, "vertical") for c in range(cb.shape[1])
                  for p in range(2)), default=0.0)
    max_yq, max_dq, max_h = _f(nanmax(yq_on)), _f(nanmax(dq_on)), _f(nanmax(H_on))
    h_lim = limits.lateral_axle_force_N(float(Q0.max()))
    ex = {
        "derailment_coefficient": _ex(max_yq, limits.derailment_coefficient, "derailment_coefficient"),
        "unloading_ratio": _ex(max_dq, limits.unloading_ratio, "unloading_ratio"),
        "lateral_axle_force_N": _ex(max_h, h_lim, "lateral_axle_force_N"),
        "carbody_vertical_m_s2": _ex(cb_ver, limits.carbody_vertical_m_s2, "carbody_vertical_m_s2"),
        "carbody_lateral_m_s2": _ex(cb_lat, limits.carbody_lateral_m_s2, "carbody_lateral_m_s2"),
        "sperling": _ex(max(sp_lat, sp_ver), limits.sperling, "sperling"),
    }
    return {"max_derailment_coefficient": max_yq, "max_unloading_ratio": max_dq,
            "max_lateral_axle_force_N": max_h,
            "max_carbody_acc_m_s2": {"vertical": cb_ver, "lateral": cb_lat},
            "sperling": {"vertical": sp_ver, "lateral": sp_lat},
            "wheel_lift": lift, "filter": filter, "per_wheelset": per_ws, "exceedances": ex,
            "critical_wheelset": int(np.nanargmax(np.nan_to_num(yq_ws, nan=-1.0))) + 1
            if len(per_ws) else None}


def _f(v) -> float | None:
    v = float(v)
    return None if math.isnan(v) else v


def _ex(value, limit, key) -> dict:
    return {"max": value, "limit": float(limit), "exceeded": bool(value is not None and value > limit),
            "source": LIMIT_SOURCES[key]}
