"""Builders that turn a scenario's ``[bridge]`` table into a :class:`FrameModel`.

Lines created (arc length ``s`` in m):

- ``"deck"``: the deck axis, ``s = x`` from the start abutment;
- ``"pier1"``, ``"pier2"``, ...: each pier from its foundation (``s = z - pier_base_z_m``)
  up to the bearing level.

Local axes: the deck uses ``vecxz = +Z`` (local y = global Y, local z = global Z), so
its ``Iy`` is ``I_vertical_m4`` and ``Iz`` is ``I_lateral_m4``. Piers run upwards with
``vecxz = +X`` (local y = -Y, local z = +X): ``Iz`` = ``I_lateral_m4`` (lateral sway) and
``Iy`` = ``I_vertical_m4`` (longitudinal bending) -- the same ``I_*`` names mean the same
physical planes for the user.
"""
from __future__ import annotations

import math
from collections.abc import Iterable
from typing import TYPE_CHECKING

from .damping import rayleigh_coefficients
from .model import BeamSection, FrameBuilder, FrameModel

if TYPE_CHECKING:      # the builders read the validated tables; they do not import the schema
    from ..scenario import BridgeSpec, SectionSpec

DECK = "deck"
X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)


def pier_line(k: int) -> str:
    """Line name of pier ``k`` (1-based, from the start abutment)."""
    return f"pier{k}"


def section_from_spec(s: SectionSpec) -> BeamSection:
    return BeamSection(E=s.E_Pa, G=s.E_Pa / (2 * (1 + s.nu)), A=s.A_m2, Iy=s.I_vertical_m4,
                       Iz=s.I_lateral_m4, J=s.It_m4, rho=s.rho_kg_m3,
                       added_mass_kg_m=s.added_mass_kg_m)


def _breaks(length: float, extra: Iterable[float]) -> list[float]:
    pts = sorted({0.0, float(length), *(float(e) for e in extra if 0 < e < length)})
    return pts


def _key(x: float) -> float:
    """Dictionary key of a deck position, robust to round-off (1 nm)."""
    return round(float(x), 9)


def _n_elements(length: float, target: float) -> int:
    return max(1, math.ceil(length / target - 1e-9))


def build_frame(spec: BridgeSpec, pier_points: dict[int, list[float]] | None = None,
                deck_points: Iterable[float] = ()) -> FrameBuilder:
    """Frame definition (not yet assembled) of a scenario bridge.

    Parameters
    ----------
    spec : BridgeSpec
        The validated ``[bridge]`` table.
    pier_points : dict, optional
        Heights above the base (m) where pier ``k`` must have a node (impact point,
        sensors), so concentrated loads act on a node.
    deck_points : iterable of float, optional
        Deck positions (m) that must be nodes.
    """
    fb = FrameBuilder()
    deck = section_from_spec(spec.deck)
    supports = [0.0, *spec.pier_x_m, spec.length_m]
    deck_nodes: dict[float, int] = {}
    start = None
    for a, b in zip(supports[:-1], supports[1:]):
        pts = _breaks(b - a, [p - a for p in deck_points])
        for p0, p1 in zip(pts[:-1], pts[1:]):
            n = _n_elements(p1 - p0, spec.deck.element_length_m)
            ids = fb.add_line(DECK, (a + p0, 0, spec.deck_z_m), (a + p1, 0, spec.deck_z_m), n,
                              deck, Z, start_node=start)
            start = ids[-1]
            deck_nodes.setdefault(_key(a + p0), ids[0])
            deck_nodes[_key(a + p1)] = ids[-1]
    x_end = spec.length_m
    n0, n1 = deck_nodes[_key(0.0)], deck_nodes[_key(x_end)]
    fb.named_nodes.update(abutment_start=n0, abutment_end=n1)
    # abutments: vertical, lateral and torsion restrained; longitudinal at the fixed end(s)
    fb.fix(n0, [1, 2, 3] + ([0] if spec.fixed_end in ("start", "both") else []))
    fb.fix(n1, [1, 2, 3] + ([0] if spec.fixed_end in ("end", "both") else []))

    pier = section_from_spec(spec.pier)
    height = spec.deck_z_m - spec.pier_base_z_m
    for k, xp in enumerate(spec.pier_x_m, start=1):
        pts = _breaks(height, (pier_points or {}).get(k, []))
        base = None
        for p0, p1 in zip(pts[:-1], pts[1:]):
            n = _n_elements(p1 - p0, spec.pier.element_length_m)
            ids = fb.add_line(pier_line(k), (xp, 0, spec.pier_base_z_m + p0),
                              (xp, 0, spec.pier_base_z_m + p1), n, pier, X, start_node=base)
            if base is None:
                fb.named_nodes[f"pier{k}_base"] = ids[0]
            base = ids[-1]
        top = base
        fb.named_nodes[f"pier{k}_top"] = top
        fb.add_spring(fb.named_nodes[f"pier{k}_base"], None, spec.foundation.k,
                      spec.foundation.c, name=f"foundation{k}")
        fb.add_spring(top, deck_nodes[_key(xp)], spec.bearing.k, spec.bearing.c, name=f"bearing{k}")
    return fb


def build_bridge(spec: BridgeSpec, pier_points: dict[int, list[float]] | None = None,
                 deck_points: Iterable[float] = ()) -> FrameModel:
    """Assembled :class:`FrameModel` of a scenario bridge (see :func:`build_frame`)."""
    alpha, beta = rayleigh_coefficients(spec.damping)
    return build_frame(spec, pier_points, deck_points).assemble(
        alpha, beta, lumped_mass=spec.mass == "lumped")
