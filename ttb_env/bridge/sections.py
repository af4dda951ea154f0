"""Section constants of parametric thin-walled sections (centre-line model, SI units).

A commercial FE code would take these from the drawings; where a publication gives only
outer sizes, these formulas turn the outer sizes and assumed plate thicknesses into the
beam constants. Thin-walled: every plate is a line at its centre with its thickness;
the plates' own bending about their centre lines is kept where it is not negligible.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class SectionConstants:
    """Area (m2), second moments (m4) for vertical (``I_vertical``, about the horizontal
    axis) and lateral bending, St Venant torsion constant (m4, Bredt for a closed cell)
    and the height of the centroid above the bottom (m)."""

    A: float
    I_vertical: float
    I_lateral: float
    J: float
    centroid_m: float


def box_girder(depth: float, top_width: float, bottom_width: float, top_slab: float,
               bottom_slab: float, web: float) -> SectionConstants:
    """Single-cell box: a top slab over the full deck width (its cantilevers included),
    two vertical webs at ``+- bottom_width / 2`` and a bottom slab between them.

    The torsion constant is Bredt's ``4 A_m^2 / sum(s / t)`` of the closed cell between
    the web and slab centre lines (the cantilevers add little and are left out).
    """
    zt, zb = depth - top_slab / 2, bottom_slab / 2
    hw = zt - zb
    if hw <= 0:
        raise ValueError(f"box girder: depth {depth} m leaves no web between the slabs")
    parts = [(top_width * top_slab, zt, top_width * top_slab**3 / 12),
             (bottom_width * bottom_slab, zb, bottom_width * bottom_slab**3 / 12),
             (2 * web * hw, 0.5 * (zt + zb), 2 * web * hw**3 / 12)]
    A = sum(a for a, _, _ in parts)
    zc = sum(a * z for a, z, _ in parts) / A
    Iv = sum(i0 + a * (z - zc)**2 for a, z, i0 in parts)
    Il = (top_slab * top_width**3 / 12 + bottom_slab * bottom_width**3 / 12
          + 2 * web * hw * (bottom_width / 2)**2)
    J = 4 * (bottom_width * hw)**2 / (bottom_width / top_slab + bottom_width / bottom_slab
                                      + 2 * hw / web)
    return SectionConstants(A, Iv, Il, J, zc)


def round_ended_hollow(width_lateral: float, width_longitudinal: float,
                       wall: float) -> SectionConstants:
    """Hollow pier of two semicircles (diameter = the smaller outer width) joined by
    straight walls along the larger one. ``I_vertical`` is for bending in the
    longitudinal (x-z) plane, about the lateral axis, as for the schema's piers."""
    lat, lon = width_lateral, width_longitudinal
    long_axis_x = lon >= lat
    d = min(lat, lon)
    r = (d - wall) / 2                      # centre-line radius of the round ends
    s = abs(lon - lat)                      # length of each straight wall
    if r <= 0:
        raise ValueError(f"hollow pier: wall {wall} m fills the section")
    A = wall * (2 * s + 2 * math.pi * r)
    # about the axis normal to the straight walls (their direction is the long axis)
    i_long = wall * s**3 / 6 + 2 * wall * r * (math.pi * s**2 / 4 + 2 * s * r + math.pi * r**2 / 2)
    i_short = 2 * s * wall * r**2 + math.pi * wall * r**3
    J = 4 * (math.pi * r**2 + 2 * r * s)**2 * wall / (2 * math.pi * r + 2 * s)
    Iv, Il = (i_long, i_short) if long_axis_x else (i_short, i_long)
    return SectionConstants(A, Iv, Il, J, 0.0)


def rectangular_hollow(width_lateral: float, length_longitudinal: float,
                       wall: float) -> SectionConstants:
    """Rectangular hollow pier of outer sizes ``width_lateral`` x ``length_longitudinal``
    and wall ``wall`` (centre-line model). ``I_vertical`` is for bending in the
    longitudinal (x-z) plane, as for the schema's piers."""
    b, d = width_lateral - wall, length_longitudinal - wall      # centre-line sizes
    if b <= 0 or d <= 0:
        raise ValueError(f"rectangular hollow pier: wall {wall} m fills the section")
    A = 2 * wall * (b + d)
    i_long = wall * d**3 / 6 + b * wall * d**2 / 2
    i_lat = wall * b**3 / 6 + d * wall * b**2 / 2
    J = 2 * wall * b**2 * d**2 / (b + d)
    return SectionConstants(A, i_long, i_lat, J, 0.0)


def solid_rectangle(width_lateral: float, length_longitudinal: float) -> SectionConstants:
    """Solid rectangular wall: ``I_vertical`` for bending in the longitudinal plane; the
    torsion constant of a rectangle (Roark: ``a b^3 (1/3 - 0.21 (b/a) (1 - b^4 / (12
    a^4)))``, ``b`` the shorter side)."""
    a, t = max(width_lateral, length_longitudinal), min(width_lateral, length_longitudinal)
    J = a * t**3 * (1.0 / 3.0 - 0.21 * (t / a) * (1.0 - t**4 / (12.0 * a**4)))
    return SectionConstants(width_lateral * length_longitudinal,
                            width_lateral * length_longitudinal**3 / 12,
                            length_longitudinal * width_lateral**3 / 12, J, 0.0)
