"""Scenario files: schema, TOML loading, ``--set`` overrides and validation.

A scenario is a TOML file with the tables ``[bridge]`` (with ``[bridge.deck]``,
``[bridge.pier]``, ``[bridge.foundation]``, ``[bridge.bearing]``, ``[bridge.damping]``),
``[track]``, ``[train]``, ``[contact]``, ``[event]``, ``[solver]``, ``[[sensors]]`` and a
top-level ``seed``. The dataclasses below *are* the schema: each field's metadata gives
its unit, its allowed range or choices and a one-line description, and
:func:`validate` walks them, so the documentation (``ttb scenarios --keys``), the checks
and the defaults never drift apart.

Units are SI unless the key says otherwise (``speed_kmh``, ``peak_force_MN``,
``delta_T_degC``); conversion to SI happens once, in the properties of these classes.

Every problem is reported as a :class:`ScenarioError` that names the dotted key, the
offending value and what is allowed, before any model is built.
"""
from __future__ import annotations

import copy
import dataclasses
import tomllib
import typing
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from .checks import BACK_TO_BACK_RANGE_MM, GAUGE_RANGE_MM, MAX_IMPACT_FORCE_MN, choice, number
from .registry import EVENT_KINDS, PROFILE_PAIRS, SPECTRA, TRAINS, Registry


class ScenarioError(ValueError):
    """A scenario value is missing, unknown, of the wrong type or out of range."""


def spec(default=dataclasses.MISSING, *, lo: float | None = None, hi: float | None = None,
         lo_open: bool = False, choices: "tuple | Registry | None" = None, unit: str = "",
         doc: str = "", factory=None, length: int | None = None):
    """A schema field: default, range (``lo`` inclusive unless ``lo_open``), choices,
    unit and description."""
    meta = dict(lo=lo, hi=hi, lo_open=lo_open, choices=choices, unit=unit, doc=doc,
                length=length)
    if factory is not None:
        return field(default_factory=factory, metadata=meta)
    return field(default=default, metadata=meta)


# ---------------------------------------------------------------------- bridge
@dataclass(frozen=True)
class SectionSpec:
    """A prismatic member: material and section constants."""

    E_Pa: float = spec(35.2e9, lo=0, lo_open=True, unit="Pa", doc="Young's modulus")
    nu: float = spec(0.2, lo=0.0, hi=0.5, unit="-", doc="Poisson's ratio (G = E/(2(1+nu)))")
    rho_kg_m3: float = spec(2500.0, lo=0, lo_open=True, unit="kg/m3", doc="density")
    A_m2: float = spec(1.0, lo=0, lo_open=True, unit="m2", doc="cross-section area")
    It_m4: float = spec(1.0, lo=0, lo_open=True, unit="m4", doc="torsion constant")
    I_vertical_m4: float = spec(
        1.0, lo=0, lo_open=True, unit="m4",
        doc="second moment for bending in the vertical plane (deck) / longitudinal "
            "plane (pier)")
    I_lateral_m4: float = spec(1.0, lo=0, lo_open=True, unit="m4",
                               doc="second moment for bending in the lateral plane")
    added_mass_kg_m: float = spec(0.0, lo=0.0, unit="kg/m",
                                  doc="non-structural mass (track, ballast, equipment)")
    depth_m: float = spec(1.0, lo=0, lo_open=True, unit="m",
                          doc="section depth (thermal gradients)")
    width_m: float = spec(1.0, lo=0, lo_open=True, unit="m", doc="section width")
    element_length_m: float = spec(2.0, lo=0, lo_open=True, hi=100.0, unit="m",
                                   doc="target finite-element length")
    alpha_T_1_degC: float = spec(1.0e-5, lo=0.0, hi=1e-3, unit="1/degC",
                                 doc="thermal expansion coefficient")
    torsional_inertia_kg_m: float = spec(0.0, lo=0.0, unit="kg m",
                                         doc="mass polar moment per length (0 = rho (Iy + Iz))")


def _six(lo=0.0):
    return dict(lo=lo, length=6)


@dataclass(frozen=True)
class SpringSpec:
    """A 6-dof spring-damper in global axes (order x, y, z, rx, ry, rz)."""

    k: list[float] = spec(factory=lambda: [0.0] * 6, unit="N/m | N m/rad",
                          doc="stiffness per direction (0 = free)", **_six())
    c: list[float] = spec(factory=lambda: [0.0] * 6, unit="N s/m | N m s/rad",
                          doc="damping per direction", **_six())


@dataclass(frozen=True)
class DampingSpec:
    """Rayleigh damping of the members: ``alpha M + beta K``, given directly
    (``mode = "coefficients"``) or from two frequencies and damping ratios."""

    mode: str = spec("coefficients", choices=("coefficients", "frequencies"), doc="how alpha and beta are set")
    alpha_1_s: float = spec(0.0, lo=0.0, unit="1/s", doc="mass-proportional coefficient")
    beta_s: float = spec(0.0, lo=0.0, unit="s", doc="stiffness-proportional coefficient")
    f1_hz: float = spec(1.0, lo=0, lo_open=True, unit="Hz", doc="first frequency (mode='frequencies')")
    f2_hz: float = spec(10.0, lo=0, lo_open=True, unit="Hz", doc="second frequency (mode='frequencies')")
    zeta1: float = spec(0.02, lo=0.0, hi=1.0, unit="-", doc="damping ratio at f1")
    zeta2: float = spec(0.02, lo=0.0, hi=1.0, unit="-", doc="damping ratio at f2")


@dataclass(frozen=True)
class BoxGirderSpec:
    """Variable-depth single-cell concrete box girder (``bridge.type = 'rigid_frame'``).

    Depth ``h = h_mid + (h_sup - h_mid) r^p``, with ``r`` the distance from the point
    of least depth divided by the length over which the depth varies (0 at mid-span, 1
    at a frame pier); the bottom slab and web thicknesses follow the same law. Section
    constants come from the thin-walled cell (``ttb_env.bridge.sections.box_girder``).
    """

    depth_support_m: float = spec(9.8, lo=0, lo_open=True, hi=30.0, unit="m",
                                  doc="girder depth at the frame piers")
    depth_midspan_m: float = spec(5.4, lo=0, lo_open=True, hi=30.0, unit="m",
                                  doc="girder depth at mid-span (and at the girder ends when "
                                      "the side spans exceed half the inner span)")
    depth_exponent: float = spec(2.0, lo=1.0, hi=4.0, unit="-",
                                 doc="exponent p of the depth law (2: parabolic)")
    top_width_m: float = spec(12.2, lo=0, lo_open=True, hi=60.0, unit="m", doc="deck width")
    bottom_width_m: float = spec(6.5, lo=0, lo_open=True, hi=60.0, unit="m",
                                 doc="bottom slab width (web centre lines, webs vertical)")
    top_slab_m: float = spec(0.30, lo=0, lo_open=True, hi=2.0, unit="m", doc="top slab thickness")
    bottom_slab_support_m: float = spec(1.0, lo=0, lo_open=True, hi=3.0, unit="m",
                                        doc="bottom slab thickness at the frame piers")
    bottom_slab_midspan_m: float = spec(0.32, lo=0, lo_open=True, hi=3.0, unit="m",
                                        doc="bottom slab thickness at mid-span")
    web_support_m: float = spec(0.9, lo=0, lo_open=True, hi=3.0, unit="m",
                                doc="web thickness (each) at the frame piers")
    web_midspan_m: float = spec(0.5, lo=0, lo_open=True, hi=3.0, unit="m",
                                doc="web thickness (each) at mid-span")
    E_Pa: float = spec(3.55e10, lo=0, lo_open=True, unit="Pa", doc="Young's modulus")
    nu: float = spec(0.2, lo=0.0, hi=0.5, unit="-", doc="Poisson's ratio")
    rho_kg_m3: float = spec(2600.0, lo=0, lo_open=True, unit="kg/m3",
                            doc="density of the reinforced concrete")
    added_mass_kg_m: float = spec(0.0, lo=0.0, unit="kg/m",
                                  doc="non-structural mass (track, parapets, equipment)")
    alpha_T_1_degC: float = spec(1.0e-5, lo=0.0, hi=1e-3, unit="1/degC",
                                 doc="thermal expansion coefficient")
    element_length_m: float = spec(4.0, lo=0, lo_open=True, hi=100.0, unit="m",
                                   doc="target finite-element length")


@dataclass(frozen=True)
class PierMaterialSpec:
    """The concrete and the mesh of a pier type (its geometry: the subclasses)."""

    E_Pa: float = spec(3.45e10, lo=0, lo_open=True, unit="Pa", doc="Young's modulus")
    nu: float = spec(0.2, lo=0.0, hi=0.5, unit="-", doc="Poisson's ratio")
    rho_kg_m3: float = spec(2600.0, lo=0, lo_open=True, unit="kg/m3", doc="density")
    alpha_T_1_degC: float = spec(1.0e-5, lo=0.0, hi=1e-3, unit="1/degC",
                                 doc="thermal expansion coefficient")
    element_length_m: float = spec(4.0, lo=0, lo_open=True, hi=100.0, unit="m",
                                   doc="target finite-element length")


@dataclass(frozen=True)
class HollowPierSpec(PierMaterialSpec):
    """Round-ended hollow pier (thin-walled): two semicircles of the smaller width joined
    by straight walls; its outer widths grow downwards by their tapers per face."""

    width_lateral_m: float = spec(7.2, lo=0, lo_open=True, hi=40.0, unit="m",
                                  doc="outer width across the bridge at the top")
    width_longitudinal_m: float = spec(8.0, lo=0, lo_open=True, hi=40.0, unit="m",
                                       doc="outer width along the bridge at the top")
    wall_m: float = spec(0.6, lo=0, lo_open=True, hi=10.0, unit="m", doc="wall thickness")
    taper_lateral: float = spec(0.0, lo=0.0, hi=0.2, unit="m/m",
                                doc="growth of the lateral width per face per metre down "
                                    "from the top")
    taper_longitudinal: float = spec(0.0, lo=0.0, hi=0.2, unit="m/m",
                                     doc="growth of the longitudinal width per face per "
                                         "metre down from the top")


@dataclass(frozen=True)
class DoubleWallPierSpec(PierMaterialSpec):
    """Combined double thin-walled pier (case E): a rectangular hollow lower part whose
    longitudinal length at its base is ``bridge.pier_bottom_length_m`` (``w``), tapering
    upwards, then a stiff cap from which two solid thin walls rise to the girder, where
    they join it monolithically ``wall_spacing_m`` apart."""

    width_lateral_m: float = spec(9.0, lo=0, lo_open=True, hi=40.0, unit="m",
                                  doc="outer width across the bridge (lower part and walls)")
    lower_height_m: float = spec(50.0, lo=0, lo_open=True, unit="m",
                                 doc="height of the hollow lower part, from its base")
    lower_wall_m: float = spec(0.8, lo=0, lo_open=True, hi=10.0, unit="m",
                               doc="wall thickness of the hollow lower part")
    taper_longitudinal: float = spec(0.02, lo=0.0, hi=0.2, unit="m/m",
                                     doc="shrink of the lower part's longitudinal length per "
                                         "face per metre up from its base")
    cap_depth_m: float = spec(4.0, lo=0, lo_open=True, hi=20.0, unit="m",
                              doc="depth of the cap between the lower part and the walls")
    wall_thickness_m: float = spec(1.8, lo=0, lo_open=True, hi=10.0, unit="m",
                                   doc="longitudinal thickness of each thin wall")
    wall_spacing_m: float = spec(8.0, lo=0, lo_open=True, hi=40.0, unit="m",
                                 doc="centre-to-centre distance of the two walls")


@dataclass(frozen=True)
class RigidFrameSpec:
    """Continuous rigid frame (``bridge.type = 'rigid_frame'``): a variable-depth box
    girder between two transition supports, monolithic with the frame piers, and simply
    supported approach spans (``bridge.deck``) on the other piers."""

    main_girder_supports: list[int] = spec(factory=lambda: [1, 4], lo=0, length=2,
                                           doc="support indices (0 = start abutment) at "
                                               "the two ends of the continuous girder")
    frame_piers: list[int] = spec(factory=lambda: [2, 3], lo=1,
                                  doc="piers monolithic with the girder")
    main_girder_end_bearings: str = spec("free", choices=("free", "fixed"),
                                         doc="longitudinal restraint of the girder ends on "
                                             "their transition piers")
    box: BoxGirderSpec = spec(factory=BoxGirderSpec, doc="variable-depth box girder")
    main_pier_type: str = spec("hollow", choices=("hollow", "double_wall"),
                               doc="frame piers: round-ended hollow (main_pier) or combined "
                                   "double thin-walled (double_wall, case E)")
    main_pier: HollowPierSpec = spec(factory=HollowPierSpec, doc="section of the frame piers")
    double_wall: DoubleWallPierSpec = spec(factory=DoubleWallPierSpec,
                                           doc="the frame piers when main_pier_type = "
                                               "'double_wall'")
    approach_pier: HollowPierSpec = spec(factory=HollowPierSpec,
                                         doc="section of every other pier")


@dataclass(frozen=True)
class TrussGirderSpec:
    """Double-deck steel truss girder of a cable-stayed bridge (``cable_stayed.girder =
    'truss'``): two Warren trusses ``width_m`` apart, chords ``depth_m`` apart (centre
    lines, the deck axis at mid-depth), cross beams and plan bracing at every panel point,
    the rail stringer on the lower cross beams (the ``deck`` line)."""

    depth_m: float = spec(12.0, lo=0, lo_open=True, hi=40.0, unit="m",
                          doc="chord centre lines, top to bottom")
    width_m: float = spec(24.0, lo=0, lo_open=True, hi=60.0, unit="m",
                          doc="distance between the two truss planes")
    panel_m: float = spec(12.0, lo=1.0, hi=50.0, unit="m",
                          doc="target panel length (every support, anchorage and deck point "
                              "is a panel point too)")
    E_Pa: float = spec(2.06e11, lo=0, lo_open=True, unit="Pa", doc="Young's modulus (steel)")
    nu: float = spec(0.3, lo=0.0, hi=0.5, unit="-", doc="Poisson's ratio")
    rho_kg_m3: float = spec(7850.0, lo=0, lo_open=True, unit="kg/m3", doc="density")
    alpha_T_1_degC: float = spec(1.2e-5, lo=0.0, hi=1e-3, unit="1/degC",
                                 doc="thermal expansion coefficient")
    chord_A_m2: float = spec(0.2, lo=0, lo_open=True, unit="m2", doc="area of each chord")
    chord_I_m4: float = spec(0.05, lo=0, lo_open=True, unit="m4",
                             doc="second moment of each chord (both axes)")
    chord_J_m4: float = spec(0.05, lo=0, lo_open=True, unit="m4", doc="torsion constant of a chord")
    web_A_m2: float = spec(0.06, lo=0, lo_open=True, unit="m2",
                           doc="area of each vertical and diagonal")
    web_I_m4: float = spec(0.005, lo=0, lo_open=True, unit="m4",
                           doc="second moment of each vertical and diagonal")
    cross_beam_A_m2: float = spec(0.08, lo=0, lo_open=True, unit="m2",
                                  doc="area of each top and bottom cross beam")
    cross_beam_I_m4: float = spec(0.1, lo=0, lo_open=True, unit="m4",
                                  doc="second moment of each cross beam (both axes)")
    brace_A_m2: float = spec(0.03, lo=0, lo_open=True, unit="m2",
                             doc="plan bracing diagonal in the top and bottom planes (the "
                                 "decks' in-plane stiffness)")
    stringer_A_m2: float = spec(0.05, lo=0, lo_open=True, unit="m2", doc="rail stringer area")
    stringer_I_m4: float = spec(0.05, lo=0, lo_open=True, unit="m4",
                                doc="rail stringer second moment (both axes)")
    added_mass_top_kg_m: float = spec(0.0, lo=0.0, unit="kg/m",
                                      doc="non-structural mass of the upper deck (road)")
    added_mass_bottom_kg_m: float = spec(0.0, lo=0.0, unit="kg/m",
                                         doc="non-structural mass of the lower deck (track)")


@dataclass(frozen=True)
class CableStayedSpec:
    """Cable-stayed bridge (``bridge.type = 'cable_stayed'``): towers at chosen supports,
    stay cables as pretensioned truss members (Ernst modulus), a dead-load state found
    by iteration and its geometric stiffness (``docs/case-c.md``)."""

    tower_supports: list[int] = spec(factory=lambda: [1, 2], lo=1,
                                     doc="support indices (0 = start abutment) of the towers")
    tower_heights_m: list[float] = spec(factory=lambda: [100.0, 100.0], lo=0, lo_open=True,
                                        unit="m", doc="tower top above its foundation (the "
                                        "support's base: deck_z_m less its pier height)")
    tower: SectionSpec = spec(factory=SectionSpec,
                              doc="tower section: the column (central plane) or each of the "
                                  "two legs (edge planes, combined into one column)")
    planes: str = spec("central", choices=("central", "edge"),
                       doc="one central cable plane (single tower column) or two edge "
                           "planes (two legs)")
    plane_offset_m: float = spec(0.0, lo=0.0, hi=30.0, unit="m",
                                 doc="lateral offset of each edge plane from the deck axis")
    layout: str = spec("semi_fan", choices=("fan", "semi_fan"),
                       doc="tower anchorages all at the top (fan) or spread over anchor_zone_m")
    cables_per_side: int = spec(4, lo=1, hi=60, doc="cables per tower, side and plane")
    cable_free_m: float = spec(12.0, lo=0, lo_open=True, unit="m",
                               doc="tower centre to the first deck anchorage (cable-free zone)")
    cable_spacing_m: float = spec(12.0, lo=0, lo_open=True, unit="m",
                                  doc="spacing of the deck anchorages")
    anchor_zone_m: float = spec(12.0, lo=0.0, unit="m",
                                doc="height of the tower anchorage zone below the top (semi-fan)")
    cable_E_Pa: float = spec(1.95e11, lo=0, lo_open=True, unit="Pa", doc="cable Young's modulus")
    cable_rho_kg_m3: float = spec(8500.0, lo=0, lo_open=True, unit="kg/m3",
                                  doc="cable density including sheath and filler")
    cable_area_m2: float = spec(0.0, lo=0.0, unit="m2",
                                doc="area of every cable (0 = size each from its dead-load "
                                    "force and cable_dead_stress_MPa)")
    cable_dead_stress_MPa: float = spec(600.0, lo=0, lo_open=True, hi=2000.0, unit="MPa",
                                        doc="dead-load stress used to size the cables")
    cable_alpha_T_1_degC: float = spec(1.2e-5, lo=0.0, hi=1e-3, unit="1/degC",
                                       doc="cable thermal expansion coefficient")
    ernst: bool = spec(True, doc="Ernst equivalent modulus of the sagging cables")
    geometric_stiffness: bool = spec(True, doc="linearise about the dead-load state "
                                     "(axial forces' geometric stiffness)")
    dead_load_rule: str = spec("zero_displacement", choices=("zero_displacement", "tributary"),
                               doc="cable forces of the dead-load state: every deck anchorage at "
                                   "its design elevation (exact; refused if a cable would need "
                                   "compression), or each cable lifting the deck weight of its "
                                   "tributary length (stiff girders, partial cable-stayed "
                                   "systems: the girder carries the rest)")
    fixed_tower: int = spec(0, lo=0,
                            doc="tower (1-based) whose deck connection holds the deck "
                                "longitudinally (0: every tower, with tower_bearing.k[0])")
    tower_bearing: SpringSpec = spec(factory=SpringSpec,
                                     doc="deck-to-tower connection (global x, y, z, rx, ry, rz)")
    girder: str = spec("spine", choices=("spine", "truss"),
                       doc="the girder as one beam (bridge.deck) or as a double-deck truss "
                           "(cable_stayed.truss; the deck line is its rail stringer)")
    truss: TrussGirderSpec = spec(factory=TrussGirderSpec, doc="truss girder (girder='truss')")


BRIDGE_TYPES = ("continuous", "simply_supported", "rigid_frame", "cable_stayed")


@dataclass(frozen=True)
class BridgeSpec:
    type: str = spec("continuous", choices=BRIDGE_TYPES,
                     doc="continuous girder on piers, a single simply supported span, a "
                         "continuous rigid frame, or a cable-stayed bridge")
    spans_m: list[float] = spec(factory=lambda: [25.0], lo=0, lo_open=True, unit="m",
                                doc="span lengths, from the start abutment")
    deck_z_m: float = spec(0.0, unit="m", doc="level of the deck axis")
    pier_base_z_m: float = spec(0.0, unit="m", doc="level of the pier foundations")
    pier_heights_m: list[float] = spec(factory=list, lo=0, lo_open=True, unit="m",
                                       doc="height of each pier, foundation to deck axis "
                                           "(empty: deck_z_m - pier_base_z_m for all)")
    abutment_heights_m: list[float] = spec(factory=lambda: [0.0, 0.0], lo=0.0, length=2,
                                           unit="m", doc="abutment heights (start, end), for "
                                           "the pier-height thermal rule only")
    fixed_end: str = spec("start", choices=("start", "end", "both", "none"),
                          doc="abutment(s) that restrain the deck longitudinally")
    pier_bottom_length_m: float = spec(0.0, lo=0.0, hi=60.0, unit="m",
                                       doc="longitudinal length w of the double thin-walled "
                                           "frame piers at their base (rigid_frame."
                                           "main_pier_type = 'double_wall'; 0 otherwise)")
    mass: str = spec("consistent", choices=("consistent", "lumped"), doc="mass matrix")
    deck: SectionSpec = spec(factory=SectionSpec, doc="deck girder")
    pier: SectionSpec = spec(factory=SectionSpec, doc="piers (foundation to bearing)")
    foundation: SpringSpec = spec(factory=SpringSpec, doc="pier base to ground springs")
    bearing: SpringSpec = spec(factory=SpringSpec, doc="pier top to deck bearings")
    damping: DampingSpec = spec(factory=DampingSpec, doc="Rayleigh damping of members")
    rigid_frame: RigidFrameSpec = spec(factory=RigidFrameSpec,
                                       doc="rigid-frame girder and piers (type='rigid_frame')")
    cable_stayed: CableStayedSpec = spec(factory=CableStayedSpec,
                                         doc="towers and cables (type='cable_stayed')")

    @property
    def length_m(self) -> float:
        return float(sum(self.spans_m))

    @property
    def pier_x_m(self) -> list[float]:
        """Longitudinal positions of the piers (between spans)."""
        out, acc = [], 0.0
        for s in self.spans_m[:-1]:
            acc += s
            out.append(acc)
        return out if self.type != "simply_supported" else []

    @property
    def support_x_m(self) -> list[float]:
        """Positions of every support: start abutment, piers, end abutment."""
        return [0.0, *self.pier_x_m, self.length_m] if self.pier_x_m else [0.0, self.length_m]

    @property
    def pier_heights(self) -> list[float]:
        """Height of each pier (m), foundation to deck axis."""
        if self.pier_heights_m:
            return [float(h) for h in self.pier_heights_m]
        return [self.deck_z_m - self.pier_base_z_m] * len(self.pier_x_m)

    def pier_base_z(self, k: int) -> float:
        """Foundation level (m) of pier ``k`` (1-based)."""
        return self.deck_z_m - self.pier_heights[k - 1]


# ---------------------------------------------------------------------- track/train


@dataclass(frozen=True)
class RailSupportSpec:
    """How the rail heads follow the deck (see ``ttb_env.track.rail_support``)."""

    model: str = spec("rigid", choices=("rigid", "elastic"),
                      doc="rigid: rail heads on the deck plus irregularity; elastic: a "
                          "co-moving rail mass on the fastening under every wheel")
    rail_mass_kg_m: float = spec(60.64, lo=0, lo_open=True, hi=200.0, unit="kg/m",
                                 doc="rail mass (Zhai: CHN60)")
    rail_EI_vertical_MNm2: float = spec(6.624, lo=0, lo_open=True, hi=100.0, unit="MN m2",
                                        doc="rail bending stiffness, vertical plane (Zhai)")
    rail_EI_lateral_MNm2: float = spec(1.079, lo=0, lo_open=True, hi=100.0, unit="MN m2",
                                       doc="rail bending stiffness, lateral plane "
                                           "(ASSUMED: CHN60 section)")
    pad_vertical_stiffness_MN_m: float = spec(65.0, lo=0, lo_open=True, hi=1e4, unit="MN/m",
                                              doc="vertical stiffness per fastener (Zhai)")
    pad_vertical_damping_kNs_m: float = spec(75.0, lo=0.0, hi=1e4, unit="kN s/m",
                                             doc="vertical damping per fastener (Zhai)")
    pad_lateral_stiffness_MN_m: float = spec(30.0, lo=0, lo_open=True, hi=1e4, unit="MN/m",
                                             doc="lateral stiffness per fastener (ASSUMED; "
                                                 "docs/physics.md §5.3: 10-50 MN/m)")
    pad_lateral_damping_kNs_m: float = spec(60.0, lo=0.0, hi=1e4, unit="kN s/m",
                                            doc="lateral damping per fastener (ASSUMED)")
    fastener_spacing_m: float = spec(0.6, lo=0.1, hi=2.0, unit="m", doc="fastener spacing")

    def build(self):
        """The equivalent :class:`~ttb_env.track.rail_support.RailSupport`, or ``None``
        for rigid rails."""
        if self.model == "rigid":
            return None
        from .track.rail_support import RailSupport
        return RailSupport.from_fastening(
            rail_mass_kg_m=self.rail_mass_kg_m,
            rail_EI_lateral_Nm2=self.rail_EI_lateral_MNm2 * 1e6,
            rail_EI_vertical_Nm2=self.rail_EI_vertical_MNm2 * 1e6,
            pad_lateral_N_m=self.pad_lateral_stiffness_MN_m * 1e6,
            pad_vertical_N_m=self.pad_vertical_stiffness_MN_m * 1e6,
            pad_lateral_Ns_m=self.pad_lateral_damping_kNs_m * 1e3,
            pad_vertical_Ns_m=self.pad_vertical_damping_kNs_m * 1e3,
            spacing_m=self.fastener_spacing_m)


@dataclass(frozen=True)
class BeamEndSpec:
    """Beam-end expansion zone (case C): slab + rail expansion device + slab over the joint
    between the main girder and the approach beam (``ttb_env.track.beam_end``)."""

    ends: str = spec("none", choices=("none", "start", "end", "both"),
                     doc="bridge end(s) with an expansion zone (the approach beam beyond is "
                         "taken as undeformed)")
    slab_length_m: float = spec(4.9, lo=0, lo_open=True, hi=50.0, unit="m",
                                doc="track slab on each side of the device")
    device_length_m: float = spec(17.55, lo=0, lo_open=True, hi=100.0, unit="m",
                                  doc="rail expansion device, centred on the joint")
    device_range_mm: float = spec(500.0, lo=0, lo_open=True, unit="mm",
                                  doc="device movement range (+-) at the main-girder end")
    slab_width_m: float = spec(2.5, lo=0, lo_open=True, hi=10.0, unit="m", doc="track slab width")
    pad_modulus_N_mm3: float = spec(0.05, lo=0, lo_open=True, hi=10.0, unit="N/mm3",
                                    doc="bed modulus of the rubber pad under the slab")
    fastener_stiffness_MN_m: float = spec(35.0, lo=0, lo_open=True, hi=1e4, unit="MN/m",
                                          doc="vertical stiffness of one fastener")
    fastener_spacing_m: float = spec(0.6, lo=0.1, hi=2.0, unit="m", doc="fastener spacing")
    device_support: str = spec("slab_track", choices=("slab_track", "sleepers"),
                               doc="the rail's vertical support over the device: the slab "
                                   "track's throughout, or its sleepers with the scissor bays "
                                   "following the joint opening "
                                   "(ttb_env.track.expansion_device; needs elastic rails)")
    device_bays: int = spec(4, lo=1, hi=50, doc="movable bays of the scissor over the joint "
                                                "(ASSUMED for case C: 3 movable sleepers)")
    device_mid_spacing_m: float = spec(0.5, lo=0.1, hi=2.0, unit="m",
                                       doc="each movable bay at mid-travel (ASSUMED)")
    device_max_spacing_m: float = spec(0.65, lo=0.1, hi=2.0, unit="m",
                                       doc="largest movable bay the device allows (ASSUMED)")
    device_sleeper_spacing_m: float = spec(0.6, lo=0.1, hi=2.0, unit="m",
                                           doc="the device's fixed sleepers (ASSUMED)")
    device_fastener_MN_m: float = spec(35.0, lo=0, lo_open=True, hi=1e4, unit="MN/m",
                                       doc="rail fastener on a device sleeper (ASSUMED: WJ-7)")
    device_sleeper_support_MN_m: float = spec(500.0, lo=0, lo_open=True, hi=1e5, unit="MN/m",
                                              doc="a device sleeper's bearing on the steel "
                                                  "beams, in series with its fastener "
                                                  "(ASSUMED)")
    device_scissor_support_MN_m: float = spec(100.0, lo=0, lo_open=True, hi=1e5, unit="MN/m",
                                              doc="a movable sleeper's support on the "
                                                  "scissor mechanism (no substructure), in "
                                                  "series with its fastener (ASSUMED)")

    def device(self):
        """The :class:`~ttb_env.track.expansion_device.ExpansionDevice` of the zone."""
        from .track.expansion_device import ExpansionDevice
        return ExpansionDevice(length_m=self.device_length_m, range_m=self.device_range_mm * 1e-3,
                               bays=self.device_bays, mid_spacing_m=self.device_mid_spacing_m,
                               sleeper_spacing_m=self.device_sleeper_spacing_m,
                               fastener_N_m=self.device_fastener_MN_m * 1e6,
                               sleeper_support_N_m=self.device_sleeper_support_MN_m * 1e6,
                               scissor_support_N_m=self.device_scissor_support_MN_m * 1e6,
                               max_spacing_m=self.device_max_spacing_m)


@dataclass(frozen=True)
class TrackSpec:
    rail_height_m: float = spec(0.0, lo=-20.0, hi=20.0, unit="m",
                                doc="rail level above the deck axis (rigid offset; negative: "
                                    "below it, as a lower deck)")
    gauge_m: float = spec(1.435, lo=0.5, hi=2.0, unit="m", doc="track gauge")
    lateral_offset_m: float = spec(0.0, lo=-30.0, hi=30.0, unit="m",
                                   doc="track centre line offset from the deck axis")
    irregularity: str = spec("none", choices=SPECTRA, doc="random irregularity spectrum")
    vertical_std_mm: float = spec(0.0, lo=0.0, hi=100.0, unit="mm",
                                  doc="scale the vertical profile to this std (0 = as drawn)")
    alignment_std_mm: float = spec(0.0, lo=0.0, hi=100.0, unit="mm",
                                   doc="scale the alignment to this std (0 = as drawn)")
    cross_level_std_mrad: float = spec(0.0, lo=0.0, hi=100.0, unit="mrad",
                                       doc="scale the cross-level to this std (0 = as drawn)")
    gauge_std_mm: float = spec(0.0, lo=0.0, hi=100.0, unit="mm",
                               doc="scale the gauge irregularity to this std (0 = as drawn)")
    wavelength_min_m: float = spec(0.0, lo=0.0, unit="m", doc="shortest wavelength (0 = spectrum band)")
    wavelength_max_m: float = spec(0.0, lo=0.0, unit="m", doc="longest wavelength (0 = spectrum band)")
    taper_m: float = spec(20.0, lo=0.0, hi=1000.0, unit="m",
                          doc="irregularity fades in over this length ahead of the train")
    synthesis: str = spec("fft", choices=("fft", "harmonic"),
                          doc="irregularity synthesis: inverse FFT on the sample's frequency "
                              "grid (milliseconds per seed), or 1000 harmonics at random "
                              "frequencies (seconds; the samples made before the engine)")
    components: list[str] = spec(factory=lambda: ["vertical", "alignment", "cross_level", "gauge"],
                                 choices=("vertical", "alignment", "cross_level", "gauge"),
                                 doc="irregularity components applied (gauge: approximate, "
                                     "see docs/verification.md)")
    support: RailSupportSpec = spec(factory=RailSupportSpec, doc="rail support under the wheels")
    beam_end: BeamEndSpec = spec(factory=BeamEndSpec, doc="beam-end expansion zone(s)")


@dataclass(frozen=True)
class TrainSpec:
    enabled: bool = spec(False, doc="run a train over the bridge (coupled solver)")
    speed_kmh: float = spec(150.0, lo=0, lo_open=True, hi=600.0, unit="km/h", doc="train speed")
    consist: str = spec("case-a-double-deck", choices=TRAINS, doc="bundled train")
    n_coaches: int = spec(0, lo=0, hi=50, doc="use the first n coaches (0 = all)")
    start_x_m: float = spec(-10.0, hi=0.0, unit="m",
                            doc="position of the train head at t = 0 (before the bridge)")
    until: str = spec("passed", choices=("passed", "duration"),
                      doc="run until the train has left the bridge, or for solver.duration_s")

    @property
    def speed_m_s(self) -> float:
        return self.speed_kmh / 3.6


@dataclass(frozen=True)
class ContactSpec:
    profile: str = spec("train", choices=PROFILE_PAIRS,
                        doc="wheel-rail profile pair (its parts: the five keys below); "
                            "'train': the pair of the train's line (crh2: lma-60n, crh3: "
                            "s1002cn-60n, metro cars: lma-60n, case A: new-0.05)")
    wheel_file: str = spec("", doc="a wheel profile file (SIMPACK .prw or the CSV 'ttb contact' "
                                   "reads) instead of the pair's wheel; empty: the pair's")
    rail_file: str = spec("", doc="a rail profile file (.prr, canted already, or CSV) instead "
                                  "of the pair's rail; empty: the pair's")
    rail_inclination: str = spec("", choices=("", "1:20", "1:30", "1:40", "0"),
                                 doc="cant of a built 60E1 or 60N rail; empty: the pair's")
    gauge_mm: float = spec(0.0, lo=0.0, hi=GAUGE_RANGE_MM[1], unit="mm",
                           doc="track gauge 14 mm below the top of rail (16 mm for 60N); 0: "
                               "the pair's, else EN 13848-5's 1430-1470 mm")
    back_to_back_mm: float = spec(0.0, lo=0.0, hi=BACK_TO_BACK_RANGE_MM[1], unit="mm",
                                  doc="wheelset back-to-back distance; 0: the pair's, else "
                                      "EN 13260's 1357-1363 mm (TB/T's 1350-1356 mm for "
                                      "LMA and S1002CN wheels)")
    friction: float = spec(0.3, lo=0, lo_open=True, hi=1.0, unit="-", doc="friction coefficient")
    creep: str = spec("she", choices=("she", "fastsim"),
                      doc="tangential law: Kalker linear + Shen-Hedrick-Elkins, or FASTSIM")
    normal_damping_Ns_m: float = spec(0.0, lo=0.0, hi=1e7, unit="N s/m",
                                      doc="normal damping per contact patch, in contact only "
                                          "(rail-pad damping of a rigid-rail model; 0 = pure Hertz; "
                                          "elastic rails carry their pad damping already)")


@dataclass(frozen=True)
class ZoneSpec:
    """A stretch of track whose index maxima are reported on their own."""

    name: str = spec(doc="zone name used in outputs")
    x_start_m: float = spec(0.0, unit="m", doc="start (track x, may lie off the bridge)")
    x_end_m: float = spec(0.0, unit="m", doc="end (> x_start_m)")


@dataclass(frozen=True)
class SafetySpec:
    derailment_limit: float = spec(1.2, lo=0, lo_open=True, unit="-",
                                   doc="Y/Q limit (1.2 as in case A; EN 14363 on track and TB 10621: 0.8)")
    unloading_limit: float = spec(0.9, lo=0, lo_open=True, unit="-",
                                  doc="dQ/Q0 limit (EN 14067-6, as in case A; 0.6 Chinese codes)")
    axle_force_alpha: float = spec(1.0, lo=0, lo_open=True, unit="-",
                                   doc="Prud'homme factor: H_lim = alpha (10 + P0/3) kN")
    carbody_vertical_limit_m_s2: float = spec(1.3, lo=0, lo_open=True, unit="m/s2",
                                              doc="car body vertical acceleration (TB 10621)")
    carbody_lateral_limit_m_s2: float = spec(1.0, lo=0, lo_open=True, unit="m/s2",
                                             doc="car body lateral acceleration (TB 10621)")
    sperling_limit: float = spec(2.75, lo=0, lo_open=True, unit="-", doc="Sperling index ('good', GB 5599)")
    filter: str = spec("none", choices=("none", "en14363"),
                       doc="processing of the indices: raw, or EN 14363 (20 Hz low-pass; 2 m "
                           "sliding mean of |Y|/Q and H; 0.4-10 Hz band-pass of car-body "
                           "accelerations); the raw maxima are reported either way")
    approach_margin_m: float = spec(0.0, lo=0.0, hi=1000.0, unit="m",
                                    doc="maxima are taken while a wheel or car-body point is "
                                        "on the bridge or within this distance of either end")
    wheel_load_limit_kN: float = spec(170.0, lo=0, lo_open=True, unit="kN",
                                      doc="wheel-rail vertical force Q (TB 10621; case D)")
    zones: list[ZoneSpec] = spec(factory=list, doc="stretches of track with their own maxima "
                                 "(array of tables [[safety.zones]])")


# ---------------------------------------------------------------------- events
# The defaults of the two shapes are those of ttb_env/events/impact.py (BARGE_DEFAULTS,
# BULB_DEFAULTS; tests/test_impact.py checks that they agree): ASSUMED shapes, calibrated
# to the published case-A response (scripts/calibrate_impact_shapes.py).
@dataclass(frozen=True)
class BargeShapeSpec:
    """Default barge shape: linear rise to the peak, exponential decay, cut."""

    rise_s: float = spec(0.13, lo=0, lo_open=True, hi=1.0, unit="s",
                         doc="barge: linear rise time from contact to the peak (calibrated)")
    decay_s: float = spec(0.23, lo=0, lo_open=True, hi=5.0, unit="s",
                          doc="barge: time constant of the exponential decay after the peak "
                              "(calibrated)")
    cut_s: float = spec(1.5, lo=0, lo_open=True, hi=10.0, unit="s",
                        doc="barge: end of the record (> rise_s)")


@dataclass(frozen=True)
class BulbShapeSpec:
    """Default bulb shape: two Gaussian peaks joined by a plateau, cut."""

    peak1_s: float = spec(0.25, lo=0, lo_open=True, hi=5.0, unit="s",
                          doc="bulb: time of the first (highest, normalised) peak")
    width1_s: float = spec(0.10, lo=0, lo_open=True, hi=2.0, unit="s",
                           doc="bulb: width of the first peak, exp(-((t - peak1_s)/width1_s)^2)")
    peak2_s: float = spec(0.64, lo=0, lo_open=True, hi=10.0, unit="s",
                          doc="bulb: time of the second peak (> peak1_s; calibrated)")
    width2_s: float = spec(0.15, lo=0, lo_open=True, hi=2.0, unit="s",
                           doc="bulb: width of the second peak")
    peak2_level: float = spec(0.78, lo=0, lo_open=True, hi=1.0, unit="-",
                              doc="bulb: height of the second peak relative to the first "
                                  "(calibrated)")
    plateau_level: float = spec(0.5, lo=0.0, hi=1.0, unit="-",
                                doc="bulb: force level between the peaks relative to the first "
                                    "(<= peak2_level)")
    cut_s: float = spec(1.2, lo=0, lo_open=True, hi=10.0, unit="s",
                        doc="bulb: end of the record (> peak2_s)")


@dataclass(frozen=True)
class EventSpec:
    trigger: str = spec("time", choices=("time", "train_over_pier"),
                        doc="impact starts at start_time_s, or when the first coach's centre "
                            "of mass is above the impacted pier (without a train: at "
                            "start_time_s)")
    type: str = spec("none", choices=EVENT_KINDS,
                     doc="load event on the bridge")
    peak_force_MN: float = spec(40.0, lo=0, lo_open=True, hi=MAX_IMPACT_FORCE_MN, unit="MN",
                                doc="impact peak force (5 to 40 MN typical; at most EN "
                                    "1991-1-7's largest sea-going class, 460 MN)")
    pier: int = spec(3, lo=1, doc="impacted pier, numbered from the start abutment")
    height_m: float = spec(13.0, lo=0.0, unit="m", doc="impact height above the pier base")
    direction: str = spec("lateral", choices=("lateral", "longitudinal"),
                          doc="horizontal direction of the impact force (+y or +x)")
    start_time_s: float = spec(0.5, lo=0.0, unit="s", doc="impact start time")
    sample_rate_hz: float = spec(50.0, lo=0, lo_open=True, unit="Hz",
                                 doc="sampling of the default impact shapes")
    barge: BargeShapeSpec = spec(factory=BargeShapeSpec,
                                 doc="parameters of the default barge shape (type='barge')")
    bulb: BulbShapeSpec = spec(factory=BulbShapeSpec,
                               doc="parameters of the default bulb shape (type='bulb')")
    csv: str = spec("", doc="path of a (t, force) CSV file for type='csv'")
    delta_T_degC: float = spec(0.0, lo=-100.0, hi=100.0, unit="degC",
                               doc="uniform temperature change (type='thermal')")
    members: str = spec("all", choices=("all", "deck", "piers", "towers", "cables"),
                        doc="members that the uniform change applies to (each with its own "
                            "expansion coefficient; 'cables': the cable-to-girder difference)")
    thermal_model: str = spec("fe", choices=("fe", "pier_rule"),
                              doc="rails from the static FE deformation, or case B's rule: "
                                  "pier-top rise alpha h dT of every support, interpolated "
                                  "along the line (piers' alpha, bridge.pier_heights_m and "
                                  "abutment_heights_m)")
    pier_rule_lead_m: float = spec(20.0, lo=0.0, hi=1000.0, unit="m",
                                   doc="pier rule: the profile runs from zero this far before "
                                       "the first abutment to zero this far after the last")
    gradient: str = spec("none", choices=("none", "linear", "exponential", "plate"),
                         doc="vertical temperature gradient through the deck (plate: case D's "
                             "T0' exp(-a' y), T0' = T0 (1 - exp(-a t)), a' from the plate "
                             "thickness t)")
    plate_thickness_m: float = spec(0.16, lo=0.16, hi=1.0, unit="m",
                                    doc="top plate thickness t of the plate rule")
    deck_extra_degC: float = spec(0.0, lo=-100.0, hi=100.0, unit="degC",
                                  doc="the girders' own temperature beyond the uniform change "
                                      "(a member group's heat balance: sun, radiation, mass)")
    tower_extra_degC: float = spec(0.0, lo=-100.0, hi=100.0, unit="degC",
                                   doc="the towers' own temperature beyond the uniform change")
    cable_extra_degC: float = spec(0.0, lo=-100.0, hi=100.0, unit="degC",
                                   doc="the cables' own temperature beyond the uniform change")
    pier_extra_degC: float = spec(0.0, lo=-100.0, hi=100.0, unit="degC",
                                  doc="the piers' own temperature beyond the uniform change")
    tower_face_delta_T_degC: float = spec(0.0, lo=-100.0, hi=100.0, unit="degC",
                                          doc="tower longitudinal temperature difference: "
                                              "+x face minus -x face (cable-stayed)")
    gradient_delta_T_degC: float = spec(0.0, lo=-100.0, hi=100.0, unit="degC",
                                        doc="top minus bottom temperature (linear gradient)")
    T0_degC: float = spec(20.0, lo=-100.0, hi=100.0, unit="degC",
                          doc="top-surface temperature of T0 exp(-a y) (exponential)")
    a_1_m: float = spec(5.0, lo=0, lo_open=True, unit="1/m", doc="decay of T0 exp(-a y)")
    force_kN: float = spec(100.0, lo=0, lo_open=True, unit="kN",
                           doc="vertical moving force (type='moving_force')")
    speed_kmh: float = spec(100.0, lo=0, lo_open=True, hi=1000.0, unit="km/h",
                            doc="speed of the moving force")

    @property
    def peak_force_N(self) -> float:
        return self.peak_force_MN * 1e6

    @property
    def shape_params(self) -> dict[str, float]:
        """Parameters of the default shape of ``type`` ('barge' or 'bulb'; else empty)."""
        if self.type not in ("barge", "bulb"):
            return {}
        return dataclasses.asdict(getattr(self, self.type))


@dataclass(frozen=True)
class RailCheckSpec:
    """The rail stress check of continuous welded rail on the bridge (TB 10015-2012, as in
    case E; ``ttb_env.safety.rail_check``): the track-bridge interaction on the FE frame
    under the deck temperature and the train's braking and vertical load, the free rail's
    thermal stress, and the dynamic bending stress from the run's wheel loads. The
    fastenings (spacing, vertical pad stiffness, the rail's bending stiffness) are the
    track's, ``track.support``: one set of fasteners for the run and the check."""

    enabled: bool = spec(False, doc="compute the rail check after a train run")
    rail: str = spec("CHN60", choices=("CHN60", "60E1"), doc="rail section")
    grade: str = spec("U75V", choices=("U71Mn", "U71MnG", "U75V", "U75VG", "U76CrRE",
                                       "U77MnCr", "U78CrV"), doc="rail steel grade")
    rail_max_degC: float = spec(63.0, lo=-60.0, hi=90.0, unit="degC",
                                doc="maximum rail temperature (case E: 63)")
    rail_min_degC: float = spec(-1.8, lo=-60.0, hi=90.0, unit="degC",
                                doc="minimum rail temperature (case E: -1.8)")
    locking_degC: float = spec(31.0, lo=-60.0, hi=90.0, unit="degC",
                               doc="rail locking temperature (case E: 31)")
    deck_delta_T_degC: float = spec(30.0, lo=-60.0, hi=60.0, unit="degC",
                                    doc="deck temperature change (TB 10015-2012: 30 "
                                        "ballastless concrete, 15 ballasted, 25 steel)")
    fastener_resistance_kN: float = spec(7.0, lo=0, lo_open=True, hi=100.0, unit="kN",
                                         doc="longitudinal resistance per fastener (rail "
                                             "seat), at track.support.fastener_spacing_m")
    fastener_elastic_limit_mm: float = spec(0.5, lo=0, lo_open=True, hi=10.0, unit="mm",
                                            doc="slip at which the fastener's resistance is "
                                                "reached")
    embankment: str = spec("uic_ballasted", choices=("uic_ballasted", "fasteners"),
                           doc="resistance off the bridge: UIC 774-3 ballast (20 / 60 kN/m "
                               "at 2 mm) or the same fasteners")
    braking: str = spec("train", choices=("train", "en1991"),
                        doc="braking: adhesion x the train's weight, or EN 1991-2's 20 kN/m")
    adhesion: float = spec(0.25, lo=0, lo_open=True, hi=1.0, unit="-",
                           doc="braking adhesion coefficient (case E: 0.25)")
    train_positions: int = spec(12, lo=1, hi=200, doc="positions of the braking train")
    pier_top_limit_mm: float = spec(31.6, lo=0, lo_open=True, hi=1000.0, unit="mm",
                                    doc="limit of the pier-top longitudinal displacement")
    embankment_m: float = spec(300.0, lo=50.0, hi=2000.0, unit="m",
                               doc="embankment modelled each side")
    element_m: float = spec(1.0, lo=0.1, hi=10.0, unit="m", doc="rail element length")


@dataclass(frozen=True)
class SolverSpec:
    kind: str = spec("reduced", choices=("reduced", "full"), doc="structure operator")
    dt_s: float = spec(0.002, lo=0, lo_open=True, hi=0.1, unit="s", doc="time step")
    duration_s: float = spec(10.0, lo=0, lo_open=True, hi=3600.0, unit="s",
                             doc="simulated time of a bridge-only run")
    cutoff_hz: float = spec(0.0, lo=0.0, unit="Hz",
                            doc="keep modes up to this frequency (0 = max(30 Hz, 1.5 f1, f3))")
    n_modes: int = spec(0, lo=0, doc="keep this many modes instead of a cutoff (0 = use cutoff)")
    static_correction: bool = spec(True, doc="residual-flexibility correction of fixed loads")
    coupling_tol: float = spec(1e-4, lo=0, lo_open=True, hi=1e-1, unit="-",
                               doc="wheel-rail force tolerance of the coupling iteration, "
                                   "relative to the static wheel load")
    deck_longitudinal_loads: bool = spec(True, doc="the deck carries the longitudinal "
                                         "wheel-rail forces (braking, traction, creep); "
                                         "false: as the solver before the engine")


@dataclass(frozen=True)
class SensorSpec:
    name: str = spec(doc="sensor name used in outputs")
    kind: str = spec("deck", choices=("deck", "pier"), doc="where the sensor sits")
    x_m: float = spec(0.0, lo=0.0, unit="m", doc="deck position (kind='deck')")
    pier: int = spec(1, lo=1, doc="pier number (kind='pier')")
    z_m: float = spec(0.0, lo=0.0, unit="m", doc="height above the pier base (kind='pier')")


@dataclass(frozen=True)
class Scenario:
    name: str = spec("unnamed", doc="scenario name")
    description: str = spec("", doc="free text, sources and assumptions")
    seed: int = spec(0, lo=0, doc="seed of every random draw")
    bridge: BridgeSpec = spec(factory=BridgeSpec)
    track: TrackSpec = spec(factory=TrackSpec)
    train: TrainSpec = spec(factory=TrainSpec)
    contact: ContactSpec = spec(factory=ContactSpec)
    safety: SafetySpec = spec(factory=SafetySpec)
    rail_check: RailCheckSpec = spec(factory=RailCheckSpec)
    event: EventSpec = spec(factory=EventSpec)
    solver: SolverSpec = spec(factory=SolverSpec)
    sensors: list[SensorSpec] = spec(factory=list, doc="array of tables [[sensors]]")

# ---------------------------------------------------------------------- validation
def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp))


def _check_number(key, value, meta, tp):
    return number(key, value, meta.get("lo"), meta.get("hi"), unit=meta.get("unit") or "",
                  lo_open=bool(meta.get("lo_open")), integer=tp is int, error=ScenarioError,
                  type_name=_type_name(tp))


def _unit(meta):
    u = meta.get("unit")
    return f" ({u})" if u and u != "-" else ""


def _convert(key: str, value: Any, tp, meta: dict):
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ScenarioError(f"{key} = {value!r}: expected a table")
        return _build(tp, value, key)
    if origin is list:
        (item,) = typing.get_args(tp)
        if not isinstance(value, list):
            raise ScenarioError(f"{key} = {value!r}: expected an array")
        n = meta.get("length")
        if n is not None and len(value) != n:
            raise ScenarioError(f"{key} = {value!r}: expected {n} entries, got {len(value)}")
        if dataclasses.is_dataclass(item):
            return [_convert(f"{key}[{i}]", v, item, {}) for i, v in enumerate(value)]
        if not value and key.endswith("spans_m"):
            raise ScenarioError(f"{key} = []: at least one span is needed")
        return [_convert(f"{key}[{i}]", v, item, meta) for i, v in enumerate(value)]
    if tp in (float, int):
        return _check_number(key, value, meta, tp)
    if tp is bool:
        if not isinstance(value, bool):
            raise ScenarioError(f"{key} = {value!r}: expected true or false")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ScenarioError(f"{key} = {value!r}: expected a string")
        ch = choices_of(meta)
        return choice(key, value, ch, error=ScenarioError) if ch else value
    raise TypeError(f"unsupported schema type {tp} at {key}")  # pragma: no cover


def choices_of(meta) -> tuple | None:
    """A field's allowed values: its tuple, or the names of its registry
    (:mod:`ttb_env.registry`) as they are now."""
    ch = meta.get("choices")
    if isinstance(ch, Registry):
        names = ch.names()
        if not names:
            raise RuntimeError(f"the {ch.kind} registry is empty: the modules that fill it "
                               "did not import")
        return names
    return ch


def _build(cls, data: dict, prefix: str = ""):
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        where = prefix or "top level"
        raise ScenarioError(f"unknown key '{_join(prefix, unknown[0])}' in {where}; "
                            f"allowed: {', '.join(sorted(fields))}")
    kwargs = {}
    for name, f in fields.items():
        key = _join(prefix, name)
        if name in data:
            kwargs[name] = _convert(key, data[name], hints[name], dict(f.metadata))
        elif f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ScenarioError(f"{key} is required ({f.metadata.get('doc', '')})")
    return cls(**kwargs)


def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name


def _check_consistency(s: Scenario) -> None:
    """Cross-field checks: values that are each in range but impossible together."""
    c = s.contact
    if (c.profile == "train" or c.wheel_file or c.rail_file or c.rail_inclination
            or c.gauge_mm or c.back_to_back_mm):
        from .contact.pairs import pair_for          # the pair checks its own parts
        try:
            pair_for(c, s.train.consist)
        except ValueError as exc:
            raise ScenarioError(str(exc)) from None
    b = s.bridge
    if b.pier_bottom_length_m and not (b.type == "rigid_frame"
                                       and b.rigid_frame.main_pier_type == "double_wall"):
        raise ScenarioError(f"bridge.pier_bottom_length_m = {b.pier_bottom_length_m:g}: only "
                            "for double thin-walled piers (bridge.type = 'rigid_frame' with "
                            "bridge.rigid_frame.main_pier_type = 'double_wall')")
    rc = s.rail_check
    if rc.enabled:
        if not rc.rail_min_degC <= rc.locking_degC <= rc.rail_max_degC:
            raise ScenarioError(f"rail_check.locking_degC = {rc.locking_degC:g}: must lie "
                                f"between rail_min_degC = {rc.rail_min_degC:g} and "
                                f"rail_max_degC = {rc.rail_max_degC:g}")
        if not s.train.enabled:
            raise ScenarioError("rail_check.enabled = true: the check needs the train run's "
                                "wheel loads (train.enabled = true)")
    if b.type != "simply_supported" and len(b.spans_m) < 2:
        raise ScenarioError(f"bridge.spans_m = {b.spans_m}: a {b.type} bridge needs >= 2 spans "
                            "(use bridge.type = 'simply_supported' for one)")
    if b.type == "simply_supported" and len(b.spans_m) != 1:
        raise ScenarioError(f"bridge.spans_m = {b.spans_m}: a simply supported bridge has exactly one span")
    n_piers = len(b.pier_x_m)
    if b.pier_heights_m and len(b.pier_heights_m) != n_piers:
        raise ScenarioError(f"bridge.pier_heights_m has {len(b.pier_heights_m)} entries: the "
                            f"bridge has {n_piers} piers (or leave it empty)")
    if n_piers and not b.pier_heights_m and b.deck_z_m - b.pier_base_z_m <= 0:
        raise ScenarioError(f"bridge.deck_z_m = {b.deck_z_m}: must be above bridge.pier_base_z_m "
                            f"= {b.pier_base_z_m} (pier height {b.deck_z_m - b.pier_base_z_m:g} m)")
    heights = b.pier_heights
    if b.type == "rigid_frame":
        _check_rigid_frame(b, n_piers)
    if b.type == "cable_stayed":
        _check_cable_stayed(b, n_piers)
    if b.damping.mode == "frequencies" and b.damping.f2_hz <= b.damping.f1_hz:
        raise ScenarioError(f"bridge.damping.f2_hz = {b.damping.f2_hz}: must be > f1_hz = {b.damping.f1_hz}")
    # the event checks its own fields (ttb_env.events.kinds: each kind's check)
    EVENT_KINDS.get_entry(s.event.type).check(s, heights)
    if s.train.enabled and s.track.irregularity != "none" and not s.track.components:
        raise ScenarioError("track.components = []: give at least one of 'vertical', "
                            "'alignment', 'cross_level', 'gauge', or set track.irregularity = 'none'")
    if s.train.enabled and s.solver.dt_s > 0.002:
        raise ScenarioError(f"solver.dt_s = {s.solver.dt_s}: coupled train runs need <= 0.002 s "
                            "(the wheel-rail contact is stiff)")
    if s.solver.dt_s > s.solver.duration_s:
        raise ScenarioError(f"solver.dt_s = {s.solver.dt_s}: must not exceed solver.duration_s "
                            f"= {s.solver.duration_s}")
    be = s.track.beam_end
    if be.ends != "none" and be.device_support == "sleepers":
        if s.train.enabled and s.track.support.model != "elastic":
            raise ScenarioError("track.beam_end.device_support = 'sleepers': the device's "
                                "support acts on the co-moving rail (track.support.model = "
                                "'elastic'); use device_support = 'slab_track' on rigid rails")
        try:
            be.device()
        except ValueError as err:
            raise ScenarioError(f"track.beam_end: {err}") from None
    reserved = {"beam_end_start", "beam_end_end"} if be.ends != "none" else set()
    zone_names = set()
    for i, z in enumerate(s.safety.zones):
        if z.name in reserved:
            raise ScenarioError(f"safety.zones[{i}].name = {z.name!r}: reserved for the beam-end "
                                "zones of track.beam_end")
        if z.x_end_m <= z.x_start_m:
            raise ScenarioError(f"safety.zones[{i}].x_end_m = {z.x_end_m}: must be > x_start_m "
                                f"= {z.x_start_m}")
        if z.name in zone_names:
            raise ScenarioError(f"safety.zones[{i}].name = {z.name!r}: zone names must be unique")
        zone_names.add(z.name)
    names = set()
    for i, sn in enumerate(s.sensors):
        key = f"sensors[{i}]"
        if sn.name in names:
            raise ScenarioError(f"{key}.name = {sn.name!r}: sensor names must be unique")
        names.add(sn.name)
        if sn.kind == "deck" and sn.x_m > b.length_m:
            raise ScenarioError(f"{key}.x_m = {sn.x_m}: must be on the deck, 0 to {b.length_m:g} m")
        if sn.kind == "pier":
            check_pier_point(b, heights, sn.pier, sn.z_m, f"{key}.pier", f"{key}.z_m",
                             "the girder's displacement over the pier is the deck's")


def check_pier_point(b: BridgeSpec, heights: list[float], pier: int, z: float, pier_key: str,
                     z_key: str, why: str) -> None:
    """A point on pier ``pier`` at ``z`` m above its base (a sensor, an impact) must exist:
    the pier on the bridge, the point within it, and on a double thin-walled frame pier
    on its hollow lower part (``why``: what stands above it instead)."""
    n_piers = len(heights)
    if pier > n_piers:
        raise ScenarioError(f"{pier_key} = {pier}: the bridge has "
                            + (f"piers 1 to {n_piers}" if n_piers else "no piers"))
    if z > heights[pier - 1]:
        raise ScenarioError(f"{z_key} = {z}: must be within the pier, 0 to "
                            f"{heights[pier - 1]:g} m above its base")
    rf = b.rigid_frame
    if (b.type == "rigid_frame" and rf.main_pier_type == "double_wall"
            and pier in rf.frame_piers and z > rf.double_wall.lower_height_m):
        raise ScenarioError(f"{z_key} = {z}: on a double thin-walled pier it sits on its "
                            f"hollow lower part, 0 to {rf.double_wall.lower_height_m:g} m "
                            f"above its base ({why})")


def _check_rigid_frame(b: BridgeSpec, n_piers: int) -> None:
    rf = b.rigid_frame
    a, z = rf.main_girder_supports
    if not 0 <= a < z <= n_piers + 1:
        raise ScenarioError(f"bridge.rigid_frame.main_girder_supports = {rf.main_girder_supports}: "
                            f"two increasing support indices within 0 to {n_piers + 1}")
    for k in rf.frame_piers:
        if not a < k < z:
            raise ScenarioError(f"bridge.rigid_frame.frame_piers = {rf.frame_piers}: each must be "
                                f"a pier between the girder ends, {a + 1} to {z - 1}")
    if not rf.frame_piers:
        raise ScenarioError("bridge.rigid_frame.frame_piers = []: a rigid frame needs at least "
                            "one pier monolithic with the girder")
    bx = rf.box
    if bx.depth_midspan_m <= 0.5 * (bx.top_slab_m + bx.bottom_slab_midspan_m):
        raise ScenarioError(f"bridge.rigid_frame.box.depth_midspan_m = {bx.depth_midspan_m}: must "
                            "exceed half the top and bottom slab thicknesses together (no web "
                            "left between the slabs)")
    if bx.depth_support_m < bx.depth_midspan_m:
        raise ScenarioError(f"bridge.rigid_frame.box.depth_support_m = {bx.depth_support_m}: must "
                            f"be >= depth_midspan_m = {bx.depth_midspan_m}")
    if bx.bottom_width_m > bx.top_width_m:
        raise ScenarioError(f"bridge.rigid_frame.box.bottom_width_m = {bx.bottom_width_m}: must "
                            f"be <= top_width_m = {bx.top_width_m}")
    for name in ("main_pier", "approach_pier"):
        p = getattr(rf, name)
        if 2 * p.wall_m >= min(p.width_lateral_m, p.width_longitudinal_m):
            raise ScenarioError(f"bridge.rigid_frame.{name}.wall_m = {p.wall_m}: must be less "
                                f"than half the smaller outer width")
    dw, w = rf.double_wall, b.pier_bottom_length_m
    if rf.main_pier_type == "double_wall":
        key = "bridge.rigid_frame.double_wall"
        if w <= 0:
            raise ScenarioError("bridge.pier_bottom_length_m = 0: a double thin-walled pier "
                                "needs its bottom length w (m)")
        top = w - 2 * dw.taper_longitudinal * dw.lower_height_m
        if top <= 2 * dw.lower_wall_m or 2 * dw.lower_wall_m >= dw.width_lateral_m:
            raise ScenarioError(f"bridge.pier_bottom_length_m = {w:g}: the hollow lower part "
                                f"({key}.lower_wall_m = {dw.lower_wall_m:g}, taper "
                                f"{dw.taper_longitudinal:g} over {dw.lower_height_m:g} m) "
                                f"leaves no hollow at its top ({top:.2f} m long)")
        if dw.wall_spacing_m + dw.wall_thickness_m > top + 1e-9:
            raise ScenarioError(f"{key}.wall_spacing_m = {dw.wall_spacing_m:g}: the walls "
                                f"({dw.wall_thickness_m:g} m thick) must stand on the lower "
                                f"part's top, {top:.2f} m long")
        for k in rf.frame_piers:
            h = b.pier_heights[k - 1]
            if dw.lower_height_m + dw.cap_depth_m >= h:
                raise ScenarioError(f"{key}.lower_height_m = {dw.lower_height_m:g}: with the "
                                    f"{dw.cap_depth_m:g} m cap it leaves no wall below the "
                                    f"girder on pier {k} ({h:g} m high)")


def _check_cable_stayed(b: BridgeSpec, n_piers: int) -> None:
    cs = b.cable_stayed
    key = "bridge.cable_stayed"
    if not cs.tower_supports or sorted(set(cs.tower_supports)) != list(cs.tower_supports):
        raise ScenarioError(f"{key}.tower_supports = {cs.tower_supports}: strictly increasing "
                            "support indices")
    if cs.tower_supports[-1] > n_piers:
        raise ScenarioError(f"{key}.tower_supports = {cs.tower_supports}: towers stand on the "
                            f"intermediate supports 1 to {n_piers}")
    if len(cs.tower_heights_m) != len(cs.tower_supports):
        raise ScenarioError(f"{key}.tower_heights_m has {len(cs.tower_heights_m)} entries for "
                            f"{len(cs.tower_supports)} towers")
    x = b.support_x_m
    reach = cs.cable_free_m + (cs.cables_per_side - 1) * cs.cable_spacing_m
    for j, (k, h) in enumerate(zip(cs.tower_supports, cs.tower_heights_m), start=1):
        above = h - b.pier_heights[k - 1]
        zone = cs.anchor_zone_m if cs.layout == "semi_fan" else 0.0
        if above <= zone or above <= 0:
            raise ScenarioError(f"{key}.tower_heights_m[{j - 1}] = {h}: the tower top must be "
                                f"above the deck" + (f" by more than anchor_zone_m = {zone:g}"
                                                     if zone else "")
                                + f" (deck axis {b.pier_heights[k - 1]:g} m above the tower base)")
        if x[k] - reach <= 0 or x[k] + reach >= b.length_m:
            raise ScenarioError(f"{key}.cables_per_side = {cs.cables_per_side}: the outermost "
                                f"anchorage of tower {j} lies {reach:g} m from it, on or beyond "
                                f"an abutment (the deck runs from 0 to {b.length_m:g} m)")
    for j in range(len(cs.tower_supports) - 1):
        gap = x[cs.tower_supports[j + 1]] - x[cs.tower_supports[j]]
        if 2 * reach >= gap:
            raise ScenarioError(f"{key}.cables_per_side = {cs.cables_per_side}: the fans of towers "
                                f"{j + 1} and {j + 2} overlap ({2 * reach:g} m of cables in a "
                                f"{gap:g} m span)")
    if cs.fixed_tower > len(cs.tower_supports):
        raise ScenarioError(f"{key}.fixed_tower = {cs.fixed_tower}: 0 or a tower 1 to "
                            f"{len(cs.tower_supports)}")
    if cs.planes == "edge" and cs.plane_offset_m <= 0:
        raise ScenarioError(f"{key}.plane_offset_m = {cs.plane_offset_m}: edge planes need a "
                            "lateral offset > 0")
    if cs.girder == "truss" and cs.planes == "edge" and abs(cs.plane_offset_m -
                                                            cs.truss.width_m / 2) > 1e-9:
        raise ScenarioError(f"{key}.plane_offset_m = {cs.plane_offset_m}: edge planes of a truss "
                            f"girder anchor on its truss planes, truss.width_m / 2 = "
                            f"{cs.truss.width_m / 2:g}")
    if cs.layout == "semi_fan" and cs.cables_per_side > 1 and cs.anchor_zone_m <= 0:
        raise ScenarioError(f"{key}.anchor_zone_m = 0: a semi-fan spreads its anchorages over a "
                            "height > 0 (or use layout = 'fan')")


def validate(data: dict) -> Scenario:
    """Validate a raw (TOML-parsed) dictionary and return a :class:`Scenario`."""
    if not isinstance(data, dict):
        raise ScenarioError("a scenario must be a TOML table")
    scen = _build(Scenario, data)
    _check_consistency(scen)
    return scen


# ---------------------------------------------------------------------- loading
def bundled_scenarios() -> dict[str, Path]:
    """Names and paths of the scenarios shipped with the package."""
    root = resources.files("ttb_env") / "scenarios"
    return {Path(p.name).stem: Path(str(p)) for p in root.iterdir() if p.name.endswith(".toml")}


def parse_override(item: str) -> tuple[str, Any]:
    """Split ``dotted.key=value``; the value is read as a TOML value (numbers, booleans,
    arrays, quoted strings) and taken as a bare string when it is not one."""
    if "=" not in item:
        raise ScenarioError(f"override {item!r}: expected dotted.key=value")
    key, raw = item.split("=", 1)
    key, raw = key.strip(), raw.strip()
    if not key:
        raise ScenarioError(f"override {item!r}: empty key")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def apply_overrides(data: dict, overrides: typing.Iterable[str]) -> dict:
    """Return a copy of ``data`` with each ``dotted.key=value`` set (``sensors[1].x_m``
    addresses an element of an array of tables)."""
    data = copy.deepcopy(data)
    for item in overrides:
        key, value = parse_override(item)
        node = data
        parts = key.split(".")
        for p in parts[:-1]:
            node = _child(node, p, key)
        last = parts[-1]
        if "[" in last:
            name, idx = _index(last, key)
            lst = node.get(name)
            if not isinstance(lst, list) or idx >= len(lst):
                raise ScenarioError(f"override {key}: no element {idx} in '{name}'")
            lst[idx] = value
        else:
            node[last] = value
    return data


def _index(part: str, key: str) -> tuple[str, int]:
    name, _, rest = part.partition("[")
    try:
        return name, int(rest.rstrip("]"))
    except ValueError:
        raise ScenarioError(f"override {key}: bad index in '{part}'") from None


def _child(node: dict, part: str, key: str) -> dict:
    if "[" in part:
        name, idx = _index(part, key)
        lst = node.get(name)
        if not isinstance(lst, list) or idx >= len(lst):
            raise ScenarioError(f"override {key}: no element {idx} in '{name}'")
        return lst[idx]
    child = node.setdefault(part, {})
    if not isinstance(child, dict):
        raise ScenarioError(f"override {key}: '{part}' is not a table")
    return child


def read_raw(name_or_path: str | Path) -> tuple[dict, Path]:
    """Parse a bundled scenario (by name) or a user file (by path) without validating."""
    bundled = bundled_scenarios()
    p = Path(name_or_path)
    if str(name_or_path) in bundled:
        p = bundled[str(name_or_path)]
    elif not p.is_file():
        raise ScenarioError(f"scenario {str(name_or_path)!r}: not a bundled scenario "
                            f"({', '.join(sorted(bundled))}) and no such file")
    try:
        with open(p, "rb") as fh:
            return tomllib.load(fh), p
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(f"scenario file {p}: invalid TOML: {exc}") from None


def load(name_or_path: str | Path, overrides: typing.Iterable[str] = ()) -> Scenario:
    """Load, override and validate a scenario.

    Parameters
    ----------
    name_or_path : str or Path
        A bundled scenario name (see :func:`bundled_scenarios`) or a TOML file path.
    overrides : iterable of str
        ``dotted.key=value`` items applied before validation (a single string is one
        item).
    """
    if isinstance(overrides, str):
        overrides = [overrides]
    data, path = read_raw(name_or_path)
    data = apply_overrides(data, overrides)
    # profile files next to the scenario file may be named relative to it (as event.csv)
    contact = data.get("contact") or {}
    for k in ("wheel_file", "rail_file"):
        v = contact.get(k)
        if isinstance(v, str) and v and not Path(v).is_absolute() and (path.parent / v).exists():
            contact[k] = str((path.parent / v).resolve())
    scen = validate(data)
    if scen.event.type == "csv":
        csv = Path(scen.event.csv)
        if not csv.is_absolute():
            csv = (path.parent / csv).resolve() if (path.parent / csv).exists() else csv.resolve()
        scen = dataclasses.replace(scen, event=dataclasses.replace(scen.event, csv=str(csv)))
    return scen


def schema_rows(cls=Scenario, prefix: str = "") -> list[dict]:
    """Flat list of every key with its type, default, unit, range and description."""
    rows = []
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        key = _join(prefix, f.name)
        if dataclasses.is_dataclass(tp):
            rows += schema_rows(tp, key)
            continue
        args = typing.get_args(tp)
        if typing.get_origin(tp) is list and args and dataclasses.is_dataclass(args[0]):
            rows += schema_rows(args[0], key + "[]")
            continue
        m = f.metadata
        default = (f.default if f.default is not dataclasses.MISSING else
                   (f.default_factory() if f.default_factory is not dataclasses.MISSING else None))
        rng = ""
        if choices_of(m):
            rng = " | ".join(c if c else "''" for c in choices_of(m))
        elif m.get("lo") is not None or m.get("hi") is not None:
            lo = "" if m.get("lo") is None else (f"{m['lo']:g} <" if m.get("lo_open") else f"{m['lo']:g} <=")
            hi = "" if m.get("hi") is None else f"<= {m['hi']:g}"
            rng = f"{lo} x {hi}".strip()
        rows.append(dict(key=key, type=_type_name(typing.get_origin(tp) or tp), default=default,
                         unit=m.get("unit", ""), allowed=rng, doc=m.get("doc", "")))
    return rows



def check_value(key: str, value: Any) -> Any:
    """``value`` of the scenario key ``key`` (dotted, e.g. ``train.speed_kmh``) converted
    and checked as a scenario file's value would be (type, range, choices), or a
    :class:`ScenarioError` naming the key, the value and what is allowed. Cross-field
    checks need the whole scenario (:func:`validate`)."""
    cls, meta, tp = Scenario, {}, None
    for i, part in enumerate(key.split(".")):
        if cls is None or not dataclasses.is_dataclass(cls):
            raise ScenarioError(f"unknown scenario key {key!r}")
        fields = {f.name: f for f in dataclasses.fields(cls)}
        if part not in fields:
            raise ScenarioError(f"unknown scenario key {key!r} (no {part!r} in "
                                f"{'.'.join(key.split('.')[:i]) or 'the top level'})")
        tp = typing.get_type_hints(cls)[part]
        meta = dict(fields[part].metadata)
        cls = tp if dataclasses.is_dataclass(tp) else None
    if dataclasses.is_dataclass(tp):
        raise ScenarioError(f"{key}: is a table, not a value")
    if type(value).__module__ == "numpy" and hasattr(value, "item"):
        value = value.item()                           # a numpy scalar: its Python value
    return _convert(key, value, tp, meta)
