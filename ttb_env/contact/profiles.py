"""Wheel and rail profiles.

Conventions (SI, m): each profile describes *one side* of the track in a lateral
coordinate ``s`` measured **outward from the track centre line** (rail) or from the
wheelset centre (wheel), so the flange and the gauge face are at the small-``s`` end.
A rail is its top-surface height ``z(s)`` (up positive, top of rail at 0); a wheel is
its rolling radius ``r(s)``. The same profiles serve both sides (mirrored); the
contact-geometry module places them.

Bundled definitions:

- :func:`s1002_wheel`: the analytic S1002 (sections A-H, H. Netter's definition
  restated in ``docs/physics.md`` §1.2), tape circle 70 mm outside the
  flange back.
- :func:`rail_60e1`: the 60E1 (UIC60) head built from its arcs, R300 crown to +-10.5 mm,
  R80, R13 gauge corner tangent to the 1:20 head flank at +-36.0 mm (72 mm head). The
  arc transitions were fitted to the Manchester-benchmark UIC60 points (RMS 1e-5 mm);
  they agree within 0.05 mm with the EN 13674-1 drawing construction (R300 / R80 / R13
  ending at the 20.456 / 52.053 / 72.0 mm widths; see ``tests/test_contact_geometry.py``).
  The rail is canted by ``inclination`` and placed with its gauge point (``gauge_height``
  below the top) at ``gauge / 2``.
- :func:`worn_wheel`: a hollow-worn S1002, its running band a straight steeper cone
  (see its docstring).
- :func:`read_simpack_profile`: SIMPACK ``.prr`` / ``.prw`` files (e.g. the Manchester
  benchmark profiles), for users' own profiles; :func:`read_profile_csv` a plain CSV.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import brentq


@dataclass(frozen=True)
class Profile:
    """A sampled profile: ``kind`` is ``"wheel"`` (``value`` = rolling radius) or
    ``"rail"`` (``value`` = surface height); ``s`` strictly increasing (m)."""

    kind: str
    s: np.ndarray
    value: np.ndarray
    name: str = ""

    def __post_init__(self):
        if self.kind not in ("wheel", "rail"):
            raise ValueError(f"profile kind {self.kind!r}: must be 'wheel' or 'rail'")
        s, v = np.asarray(self.s, float), np.asarray(self.value, float)
        if s.ndim != 1 or s.shape != v.shape or s.size < 10:
            raise ValueError(f"profile {self.name!r}: s and values must be 1-D arrays of equal "
                             "length (>= 10 points)")
        if np.any(np.diff(s) <= 0) or not np.isfinite(v).all():
            raise ValueError(f"profile {self.name!r}: s must increase strictly and values be "
                             "finite (a profile must be a function of the lateral coordinate)")

# --------------------------------------------------------------------------- S1002
def s1002_z_mm(y_mm: np.ndarray) -> np.ndarray:
    """S1002 height (mm, positive downward = larger radius) at ``y`` mm from the tape
    circle (negative towards the flange), valid for -70 <= y <= 60."""
    y = np.asarray(y_mm, float)
    if np.any((y < -70.0 - 1e-9) | (y > 60.0 + 1e-9)):
        raise ValueError("S1002 is defined for -70 <= y <= 60 mm")
    zA = 1.364323640 - 0.066666667 * y
    zB = (-3.358537058e-2 * y + 1.565681624e-3 * y**2 - 2.810427944e-5 * y**3
          + 5.844240864e-8 * y**4 - 1.562379023e-8 * y**5 + 5.309217349e-15 * y**6
          - 5.957839843e-12 * y**7 + 2.646656573e-13 * y**8)
    zC = -(4.320221063e3 + 1.038384026e3 * y + 1.065501873e2 * y**2 + 6.051367875 * y**3
           + 2.054332446e-1 * y**4 + 4.169739389e-3 * y**5 + 4.687195829e-5 * y**6
           + 2.252755540e-7 * y**7)
    with np.errstate(invalid="ignore"):
        zD = 16.446 - np.sqrt(np.maximum(13.0**2 - (y + 26.210665) ** 2, 0.0))
        zE = -93.576667419 - 2.747477419 * y
        zF = 8.834924130 + np.sqrt(np.maximum(20.0**2 - (y + 58.558326413) ** 2, 0.0))
        zG = 16.0 + np.sqrt(np.maximum(12.0**2 - (y + 55.0) ** 2, 0.0))
        zH = 9.519259302 + np.sqrt(np.maximum(20.5**2 - (y + 49.5) ** 2, 0.0))
    return np.select(
        [y >= 32.15796, y >= -26.0, y >= -35.0, y >= -38.426669071, y >= -39.764473993,
         y >= -49.662510381, y >= -62.764705882],
        [zA, zB, zC, zD, zE, zF, zG], zH)


def s1002_wheel(r0: float = 0.46, flange_back_distance: float = 1.360,
                ds: float = 2e-5) -> Profile:
    """S1002 wheel with nominal rolling radius ``r0`` (m) at the tape circle, mounted
    with ``flange_back_distance`` (m) between the two flange backs."""
    s_tc = 0.5 * flange_back_distance + 0.070
    y = np.arange(-70.0, 60.0 + 1e-9, ds * 1e3)
    return Profile("wheel", s_tc + y * 1e-3, r0 + s1002_z_mm(y) * 1e-3, "S1002")


WORN_CONE = 0.1354
"""Slope of the worn tread's running band (CALIBRATED, ``scripts/calibrate_worn_pair.py``:
EN 15302 0.150 at 3 mm on case A's track, 60E1 at 1:40, gauge 1440.3 mm)."""


def worn_wheel(r0: float = 0.46, flange_back_distance: float = 1.360,
               cone: float = WORN_CONE, band_end_mm: float = 2.0, edge_mm: float = 1.0,
               ds: float = 2e-5) -> Profile:
    """A hollow-worn S1002: its running band worn into a straight cone of slope ``cone``.

    The band starts where S1002's own slope equals ``cone`` (on the flange root's side of
    the tape circle, tangent: no kink) and runs straight to ``band_end_mm`` (mm from the
    tape circle, field side positive), where it blends back into S1002's slope over
    ``edge_mm``; the field side beyond keeps its shape, lowered by the band's depth.
    Material is only removed (``w' = (cone - sigma) phi >= 0``, ``sigma`` S1002's slope,
    ``phi`` the band), the flange is untouched. On a convex rail head a straight cone
    gives a rolling-radius difference proportional to ``y`` while the contact stays in
    the band, so the conicity is flat over the amplitudes the band holds.

    **Assumption.** Worn profiles of the case-A fleet are not public. The band end
    (+2 mm) and its edge (1 mm) are ASSUMED; the slope is CALIBRATED so that the worn
    pair, on case A's track (:func:`rail_60e1` at 1:40, gauge 1440.3 mm, flange back
    1360 mm, the calibrated new pair's), has EN 15302's 0.150 at 3 mm, the study's worn
    value (``tests/test_contact_geometry.py`` measures it): the band is then 1.33 mm deep
    at its end, 0.150 from 1 to 5 mm, and flange contact starts at 8.48 mm against
    the new pair's 8.90 mm.
    """
    from scipy.optimize import brentq

    if not 0.0 < cone < 0.3:
        raise ValueError(f"worn wheel cone = {cone}: must be in (0, 0.3)")
    new = s1002_wheel(r0, flange_back_distance, ds)
    y_mm = (new.s - (0.5 * flange_back_distance + 0.070)) * 1e3

    def slope(u):                      # S1002's radius falling per mm outwards
        u = np.asarray(u, float)
        return -(s1002_z_mm(u + 1e-4) - s1002_z_mm(u - 1e-4)) / 2e-4

    y_start = brentq(lambda u: float(slope([u])[0]) - cone, -25.5, band_end_mm)
    band = np.where(y_mm >= y_start, 0.5 * (1.0 - np.tanh((y_mm - band_end_mm) / edge_mm)), 0.0)
    dw = (cone - slope(np.clip(y_mm, -69.99, 59.99))) * band
    w_mm = np.r_[0.0, np.cumsum(0.5 * (dw[1:] + dw[:-1]) * np.diff(y_mm))]
    return Profile("wheel", new.s, new.value - w_mm * 1e-3, "S1002-worn")


def cone_wheel(conicity: float = 0.05, r0: float = 0.46, flange_back_distance: float = 1.360,
               flange_height: float = 0.028, flange_angle_deg: float = 70.0,
               ds: float = 2e-5) -> Profile:
    """A plain cone of slope ``conicity`` with a straight flange (for tests): radius
    ``r0`` at the tape circle 70 mm outside the flange back, the cone reaching 35 mm
    towards the flange, then a flank of ``flange_angle_deg`` up to ``flange_height``.
    On any convex rail head the tread contact gives ``r_L - r_R = 2 conicity y``."""
    s_tc = 0.5 * flange_back_distance + 0.070
    s = np.arange(s_tc - 0.060, s_tc + 0.060, ds)
    r = r0 - conicity * (s - s_tc)
    root = s_tc - 0.035
    flank = np.tan(np.radians(flange_angle_deg)) * (root - s)
    r = np.where(s < root, r0 + conicity * 0.035 + np.minimum(flank, flange_height), r)
    return Profile("wheel", s, r, f"cone {conicity:g}")


# --------------------------------------------------------------------------- 60E1
_R300, _R80, _R13 = 300.0, 80.0, 13.0
_FLANK = math.pi / 2 - math.atan(1 / 20)        # head flank: 1:20 from the vertical


def _head_geometry(a2: float):
    a1 = math.asin(10.5 / _R300)
    y1, z1 = _R300 * math.sin(a1), _R300 - _R300 * math.cos(a1)
    c2 = (y1 - _R80 * math.sin(a1), z1 + _R80 * math.cos(a1))
    y2, z2 = c2[0] + _R80 * math.sin(a2), c2[1] - _R80 * math.cos(a2)
    c3 = (y2 - _R13 * math.sin(a2), z2 + _R13 * math.cos(a2))
    y3, z3 = c3[0] + _R13 * math.sin(_FLANK), c3[1] - _R13 * math.cos(_FLANK)
    return y1, c2, y2, c3, y3, z3


# the R80/R13 transition angle that makes the flank start at the 36.0 mm half-width
_A2 = brentq(lambda a: _head_geometry(a)[4] - 36.0, 0.05, 0.5, xtol=1e-14)


def rail_head_60e1_mm(y_mm: np.ndarray) -> np.ndarray:
    """Uncanted 60E1 head depth below its top (mm, positive down) at ``y`` mm from the
    head centre line, for |y| up to the flank (the head is symmetric)."""
    y1, c2, y2, c3, y3, z3 = _head_geometry(_A2)
    ya = np.abs(np.asarray(y_mm, float))
    return np.select(
        [ya <= y1, ya <= y2, ya <= y3],
        [_R300 - np.sqrt(np.maximum(_R300**2 - ya**2, 0.0)),
         c2[1] - np.sqrt(np.maximum(_R80**2 - (ya - c2[0]) ** 2, 0.0)),
         c3[1] - np.sqrt(np.maximum(_R13**2 - (ya - c3[0]) ** 2, 0.0))],
        z3 + (ya - y3) * math.tan(_FLANK))


def rail_60e1(inclination: float = 1 / 40, gauge: float = 1.435, gauge_height: float = 0.014,
              depth_mm: float = 30.0, ds: float = 2e-5) -> Profile:
    """60E1 rail of the left side, canted inward by ``inclination`` (1/40, 1/20, or 0),
    gauge face point ``gauge_height`` below the top placed at ``s = gauge / 2``.

    The head is sampled down to ``depth_mm`` below its top (deep enough for flange
    contact; the wheel flange tip of S1002 reaches about 28 mm)."""
    beta = math.atan(inclination)
    t = np.linspace(-math.pi / 2, math.pi / 2, 6001)
    y_half = 36.0 + (depth_mm - 14.26) * math.tan(math.pi / 2 - _FLANK) + 2.0
    y = y_half * np.sin(t)                                      # denser near the flanks
    z_up = -rail_head_60e1_mm(y)
    keep = z_up >= -depth_mm - 3.0
    y, z_up = y[keep], z_up[keep]
    # cant: rotate counter-clockwise in the (s outward, z up) plane about the head top
    cb, sb = math.cos(beta), math.sin(beta)
    s_r, z_r = cb * y - sb * z_up, sb * y + cb * z_up
    z_r -= z_r.max()                                            # top of rail at 0
    order = np.argsort(s_r)
    s_r, z_r = s_r[order], z_r[order]
    # gauge point: innermost point gauge_height below the top
    inner = s_r < s_r[np.argmax(z_r)]
    s_g = np.interp(-gauge_height * 1e3, z_r[inner], s_r[inner])
    s_m = (s_r - s_g) * 1e-3 + 0.5 * gauge
    z_m = z_r * 1e-3
    s_new = np.arange(s_m[0], s_m[-1], ds)
    return Profile("rail", s_new, np.interp(s_new, s_m, z_m),
                   f"60E1 1:{round(1 / inclination) if inclination else 'inf'}")


# --------------------------------------------------------------------------- files
def _simpack_points(path: Path) -> tuple[dict, np.ndarray]:
    opts, rows, on = {}, [], False
    for raw in path.read_text().splitlines():
        line = raw.split("!", 1)[0].strip()
        if not line:
            continue
        if line.startswith("point.begin"):
            on = True
            continue
        if line.startswith("point.end"):
            on = False
            continue
        if on:
            parts = line.replace(",", " ").split()
            rows.append([float(parts[0]), float(parts[1])])
        elif "=" in line:
            k, v = (x.strip() for x in line.split("=", 1))
            opts.setdefault(k, v.strip("'"))  # first wins: header.type before spline.type
    if len(rows) < 10:
        raise ValueError(f"profile file {path}: fewer than 10 points between point.begin/end")
    return opts, np.array(rows)


def read_simpack_profile(path: str | Path, *, r0: float = 0.46, flange_back_distance: float = 1.360,
                         gauge: float = 1.435, gauge_height: float = 0.014,
                         fb_pos_mm: float = -70.0) -> Profile:
    """Read a SIMPACK profile (``type = 0`` rail, ``1`` wheel) into the toolkit's
    convention, placing it as CONTACT does for the Manchester benchmark.

    Rail files: y towards the field side, z down, already canted (SIMPACK ``.prr``);
    the gauge point ``gauge_height`` below the top goes to ``s = gauge/2``. Wheel files:
    y from the tape circle, z down (radius increase), with ``mirror.y``/``inversion``
    honoured; the flange back (``fb_pos_mm`` from the tape circle) goes to
    ``flange_back_distance/2``.
    """
    p = Path(path)
    opts, pts = _simpack_points(p)
    f = float(opts.get("units.len.f", "1000")) or 1000.0
    y, z = pts[:, 0] / f, pts[:, 1] / f
    if opts.get("mirror.y", "0").strip() == "1":
        y = -y
    kind = "wheel" if opts.get("type", "0").strip() == "1" else "rail"
    order = np.argsort(y)
    y, z = y[order], z[order]
    keep = np.r_[True, np.diff(y) > 1e-9]
    y, z = y[keep], z[keep]
    if kind == "rail":
        z_up = -(z - z.min())
        inner = y < y[np.argmax(z_up)]
        y_g = np.interp(-gauge_height, z_up[inner], y[inner])
        return Profile("rail", y - y_g + 0.5 * gauge, z_up, p.stem)
    s = y - fb_pos_mm * 1e-3 + 0.5 * flange_back_distance
    return Profile("wheel", s, r0 + z, p.stem)


def read_profile_csv(path: str | Path) -> Profile:
    """Read a plain profile file: ``# kind = wheel`` (or ``rail``) in a comment line,
    then a header ``s_mm,value_mm`` and rows (``s`` outward from the track centre /
    wheelset centre; ``value`` the rolling radius of a wheel or the surface height of a
    rail, mm)."""
    p = Path(path)
    kind, rows, header = None, [], None
    with open(p, newline="") as fh:
        for row in csv.reader(fh):
            if not row:
                continue
            if row[0].lstrip().startswith("#"):
                text = ",".join(row).lstrip("# ").replace(" ", "")
                if text.startswith("kind="):
                    kind = text.split("=", 1)[1]
                continue
            if header is None:
                header = [h.strip() for h in row]
                continue
            rows.append(row)
    if kind not in ("wheel", "rail"):
        raise ValueError(f"profile file {p}: needs a comment line '# kind = wheel' or '# kind = rail'")
    if header != ["s_mm", "value_mm"]:
        raise ValueError(f"profile file {p}: header must be 's_mm,value_mm', got {header}")
    try:
        data = np.array([[float(a), float(b)] for a, b in (r[:2] for r in rows)]) * 1e-3
    except ValueError as exc:
        raise ValueError(f"profile file {p}: every row needs two numbers ({exc})") from None
    return Profile(kind, data[:, 0], data[:, 1], p.stem)
