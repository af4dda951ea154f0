"""Continuous rigid frames (``bridge.type = 'rigid_frame'``), as case B's high-pier bridge.

Along the line (support 0 and the last are abutments, ``bridge.spans_m`` between them):

- the **main girder**, continuous between the supports ``main_girder_supports``: a
  variable-depth single-cell box (``rigid_frame.box``), each element prismatic with the
  section of its centre (:func:`box_depth`, :func:`ttb_env.bridge.sections.box_girder`),
  its spine at the constant deck level (**assumption**: the variation of the centroid
  height, a few metres, is not modelled as an arch);
- **frame piers** (``frame_piers``), monolithic with the girder: the pier's top node is
  the girder's node;
- on every other pier the girders rest on **bearings** (``bridge.bearing``): the main
  girder's ends with their longitudinal stiffness removed when
  ``main_girder_end_bearings = 'free'``; each **approach span** (``bridge.deck``, simply
  supported) fixed at its start and sliding at its far end (**assumption**, the usual
  arrangement);
- **piers**: round-ended hollow sections (``main_pier`` for the frame piers,
  ``approach_pier`` for the others), tapered downwards, on pile-cap springs
  (``bridge.foundation``); pier ``k`` is ``bridge.pier_heights_m[k-1]`` high;
- or, with ``main_pier_type = 'double_wall'`` (case E), **combined double thin-walled**
  frame piers (:func:`add_double_wall_pier`): a rectangular hollow lower part of bottom
  length ``bridge.pier_bottom_length_m``, a cap, and two solid walls monolithic with the
  girder ``wall_spacing_m`` apart.
"""
from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from ..builders import DECK, X, Z, assemble, hold_abutments, key, mesh_line, pier_line, section_from_spec
from ..model import BeamSection, FrameBuilder, FrameModel
from ..sections import (SectionConstants, box_girder, rectangular_hollow, round_ended_hollow,
                        solid_rectangle)
from . import register
from .girder import add_pier

if TYPE_CHECKING:
    from ...scenario import BridgeSpec, DoubleWallPierSpec, HollowPierSpec


def box_depth(spec: BridgeSpec, x: float) -> float:
    """Depth law of the main girder at ``x`` (m): ``h_mid + (h_sup - h_mid) xi^p`` with
    ``xi`` falling from 1 at a frame pier to 0 at mid-span; towards a girder end the depth
    varies over the same length as towards the neighbouring mid-span (balanced
    cantilevers) and stays at ``h_mid`` beyond."""
    rf, xs = spec.rigid_frame, spec.support_x_m
    bx = rf.box
    piers = sorted(xs[k] for k in rf.frame_piers)
    inner = [0.5 * (b - a) for a, b in zip(piers[:-1], piers[1:])]
    xi = 0.0
    for i, xp in enumerate(piers):
        left = inner[i - 1] if i > 0 else (inner[0] if inner else xp - xs[rf.main_girder_supports[0]])
        right = inner[i] if i < len(inner) else (inner[-1] if inner else
                                                 xs[rf.main_girder_supports[1]] - xp)
        reach = left if x < xp else right
        xi = max(xi, 1.0 - min(abs(x - xp) / reach, 1.0))
    return bx.depth_midspan_m + (bx.depth_support_m - bx.depth_midspan_m) * xi**bx.depth_exponent


def box_section(spec: BridgeSpec, x: float) -> BeamSection:
    """Section of the main girder at ``x``: plate thicknesses follow the depth law."""
    bx = spec.rigid_frame.box
    h = box_depth(spec, x)
    f = (h - bx.depth_midspan_m) / max(bx.depth_support_m - bx.depth_midspan_m, 1e-12)
    c = box_girder(h, bx.top_width_m, bx.bottom_width_m, bx.top_slab_m,
                   bx.bottom_slab_midspan_m + f * (bx.bottom_slab_support_m - bx.bottom_slab_midspan_m),
                   bx.web_midspan_m + f * (bx.web_support_m - bx.web_midspan_m))
    rho = bx.rho_kg_m3
    return BeamSection(E=bx.E_Pa, G=bx.E_Pa / (2 * (1 + bx.nu)), A=c.A, Iy=c.I_vertical,
                       Iz=c.I_lateral, J=c.J, rho=rho, added_mass_kg_m=bx.added_mass_kg_m,
                       # polar moment of the concrete plus the non-structural mass spread
                       # evenly over the deck width (assumption)
                       torsional_inertia_kg_m=rho * (c.I_vertical + c.I_lateral)
                       + bx.added_mass_kg_m * bx.top_width_m**2 / 12,
                       alpha_T=bx.alpha_T_1_degC)


def pier_section(p: HollowPierSpec, depth_below_top: float) -> BeamSection:
    """Section of a tapered round-ended hollow pier ``depth_below_top`` m below its top."""
    d = 2 * depth_below_top
    c = round_ended_hollow(p.width_lateral_m + d * p.taper_lateral,
                           p.width_longitudinal_m + d * p.taper_longitudinal, p.wall_m)
    return BeamSection(E=p.E_Pa, G=p.E_Pa / (2 * (1 + p.nu)), A=c.A, Iy=c.I_vertical,
                       Iz=c.I_lateral, J=c.J, rho=p.rho_kg_m3, alpha_T=p.alpha_T_1_degC)


def _section(c: SectionConstants, E: float, nu: float, rho: float, alpha: float) -> BeamSection:
    return BeamSection(E=E, G=E / (2 * (1 + nu)), A=c.A, Iy=c.I_vertical, Iz=c.I_lateral,
                       J=c.J, rho=rho, alpha_T=alpha)


def wall_positions(spec: BridgeSpec) -> list[float]:
    """Where the thin walls of the double-walled frame piers meet the girder (m)."""
    rf = spec.rigid_frame
    if rf.main_pier_type != "double_wall":
        return []
    half = 0.5 * rf.double_wall.wall_spacing_m
    return [spec.support_x_m[k] + d for k in rf.frame_piers for d in (-half, half)]


def add_double_wall_pier(fb: FrameBuilder, spec: BridgeSpec, k: int, xp: float,
                         girder_nodes: dict[float, int], points=()) -> int:
    """Frame pier ``k`` as a combined double thin-walled pier (``rigid_frame.
    double_wall``), from its foundation spring to the girder:

    - the **lower part**, a rectangular hollow section whose longitudinal length shrinks
      from ``w = bridge.pier_bottom_length_m`` at its base by ``taper_longitudinal`` per
      face per metre, up to ``lower_height_m``;
    - the **cap**, a solid block ``cap_depth_m`` deep over the lower part's top
      (ASSUMED: modelled as a vertical stub to the cap's mid-depth and a horizontal beam
      there to the two walls, both of its solid section);
    - two **walls**, solid ``wall_thickness_m`` x ``width_lateral_m``, from the cap's top
      to the girder, monolithic with it at ``xp -+ wall_spacing_m / 2``.

    ``pier{k}_top`` names the girder node over the pier, ``pier{k}_base`` the base."""
    from .girder import add_pier

    dw = spec.rigid_frame.double_wall
    w = spec.pier_bottom_length_m
    E, nu, rho, al = dw.E_Pa, dw.nu, dw.rho_kg_m3, dw.alpha_T_1_degC
    base_z = spec.pier_base_z(k)
    z1 = base_z + dw.lower_height_m
    top_len = w - 2 * dw.taper_longitudinal * dw.lower_height_m

    def lower(s: float) -> BeamSection:
        return _section(rectangular_hollow(dw.width_lateral_m,
                                           w - 2 * dw.taper_longitudinal * s, dw.lower_wall_m),
                        E, nu, rho, al)

    pts = [p for p in points if p < dw.lower_height_m]
    low_top = add_pier(fb, spec, k, xp, lower, dw.element_length_m, pts, top_z=z1)
    base = fb.named_nodes[f"pier{k}_base"]
    zc, zt = z1 + 0.5 * dw.cap_depth_m, z1 + dw.cap_depth_m
    stub = _section(solid_rectangle(dw.width_lateral_m, top_len), E, nu, rho, al)
    beam = _section(solid_rectangle(dw.width_lateral_m, dw.cap_depth_m), E, nu, rho, al)
    wall = _section(solid_rectangle(dw.width_lateral_m, dw.wall_thickness_m), E, nu, rho, al)
    name = pier_line(k)
    centre = fb.add_line(f"{name}_cap", (xp, 0.0, z1), (xp, 0.0, zc), 1, stub, X,
                         start_node=low_top)[-1]
    half = 0.5 * dw.wall_spacing_m
    for j, d in enumerate((-half, half), 1):
        end = fb.add_line(f"{name}_cap", (xp, 0.0, zc), (xp + d, 0.0, zc), 1, beam, Z,
                          start_node=centre)[-1]
        foot = fb.add_line(f"{name}_cap", (xp + d, 0.0, zc), (xp + d, 0.0, zt), 1, stub, X,
                           start_node=end)[-1]
        mesh_line(fb, f"{name}_wall{j}", (xp + d, 0.0, zt), (xp + d, 0.0, spec.deck_z_m), (),
                  dw.element_length_m, lambda s: wall, X, start_node=foot,
                  end_node=girder_nodes[key(xp + d)])
    fb.named_nodes[f"pier{k}_base"] = base
    fb.named_nodes[f"pier{k}_top"] = girder_nodes[key(xp)]
    return girder_nodes[key(xp)]


@register("rigid_frame")
def build(spec: BridgeSpec, pier_points: dict[int, list[float]],
          deck_points: Iterable[float]) -> FrameModel:
    """Assembled rigid-frame line (module docstring)."""
    rf = spec.rigid_frame
    xs = spec.support_x_m
    a, z = rf.main_girder_supports
    fb = FrameBuilder()
    approach = section_from_spec(spec.deck)
    # girder segments in x order: (first support, last support, nodes by x)
    segments: list[tuple[int, int, dict[float, int]]] = []
    i = 0
    while i < len(xs) - 1:
        j = z if i == a else i + 1
        pts = [x - xs[i] for x in (*xs[i:j + 1], *deck_points, *wall_positions(spec))
               if xs[i] <= x <= xs[j]]
        if i == a:
            nodes = mesh_line(fb, DECK, (xs[i], 0.0, spec.deck_z_m), (xs[j], 0.0, spec.deck_z_m),
                              pts, rf.box.element_length_m,
                              lambda s, x0=xs[i]: box_section(spec, x0 + s), Z, group="deck")
        else:
            nodes = mesh_line(fb, DECK, (xs[i], 0.0, spec.deck_z_m), (xs[j], 0.0, spec.deck_z_m),
                              pts, spec.deck.element_length_m, lambda s: approach, Z, group="deck")
        segments.append((i, j, {key(xs[i] + s): n for s, n in nodes.items()}))
        i = j
    first, last = segments[0][2][key(0.0)], segments[-1][2][key(spec.length_m)]
    hold_abutments(fb, spec, first, last)
    heights = spec.pier_heights
    sliding = list(spec.bearing.k)
    sliding[0] = 0.0
    for k in range(1, len(xs) - 1):
        h = heights[k - 1]
        p = rf.main_pier if k in rf.frame_piers else rf.approach_pier
        section = (lambda s, p=p, h=h: pier_section(p, h - s))
        pts = pier_points.get(k, [])
        if k in rf.frame_piers:
            nodes_k = next(seg for seg in segments if seg[0] < k < seg[1])[2]
            if rf.main_pier_type == "double_wall":
                add_double_wall_pier(fb, spec, k, xs[k], nodes_k, pts)
                continue
            add_pier(fb, spec, k, xs[k], section, p.element_length_m, pts, top_node=nodes_k[key(xs[k])])
            continue
        top = add_pier(fb, spec, k, xs[k], section, p.element_length_m, pts)
        for s0, s1, nodes in segments:
            if k not in (s0, s1):
                continue
            main = s0 == a and s1 == z
            far_end = k == s1
            free = (rf.main_girder_end_bearings == "free") if main else far_end
            fb.add_spring(top, nodes[key(xs[k])], sliding if free else spec.bearing.k,
                          spec.bearing.c, name=f"bearing{k}_{'left' if far_end else 'right'}")
    fe = assemble(fb, spec)
    fe.info["girder_depth_m"] = np.array([[x, box_depth(spec, x)] for x in
                                          np.linspace(xs[a], xs[z], 69)])
    return fe
