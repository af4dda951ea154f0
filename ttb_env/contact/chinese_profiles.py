"""Wheel and rail profiles of the Chinese network: the LMA wheel and the 60N rail head.

Both are built from their arc-and-line definitions (``../shared/reference/
chinese-network.md``: the LMA of the CRH2 / CRH380A / CR400AF trains, the 60N head, the
reprofiled 60 kg/m head of the high-speed lines) and placed in the toolkit's convention
(:mod:`ttb_env.contact.profiles`): ``s`` outward from the wheelset centre / track centre
line, a wheel is its rolling radius ``r(s)``, a rail its top height ``z(s)``, up
positive, top of rail at 0, SI units (the ``*_mm`` functions and the element tables: mm).

Kept apart from ``profiles.py``, whose source keys the cached contact tables of the
existing pairs (the tables of these profiles are keyed by their sampled values).

Element tables
--------------
:data:`LMA_ELEMENTS` (``y`` mm from the nominal rolling circle, positive towards the field
side, flange back at ``y = -70``; ``z = r - r0`` mm, positive = larger radius) and
:data:`RAIL_60N_ELEMENTS` (``|y|`` mm from the rail centre, ``z`` mm down from the crown),
each a tuple of ``(y_from, y_to, name, element)``, the elements :class:`Arc` or
:class:`Line`. The constants are those of the definitions, 4 to 7 digits, so adjacent
elements meet within 1.0e-4 mm and the tangent ones agree in direction within 2.1e-4 deg
(0.012 deg at the 60N side face, whose 1:20 line is nearly vertical: R8 reaches slope 20
8e-5 mm before the 35.40 mm given); the LMA 1:40 / 1:15 cone joint (2.38 deg) and the
1:15 cone / 45 deg chamfer edge (41.2 deg) are kinks by definition; the 70 deg flank
joins its arcs tangentially (1.2e-4 and 4e-5 deg). ``tests/test_chinese_profiles.py``
checks every joint. The R450's centre height (449.7329, 4 decimals) puts the rolling
circle 7.6e-5 mm below ``r0`` (the arc through the rolling-circle point would have
449.732976).

Measures of the built profiles (the published values in brackets): LMA flange height
28.00 mm (28), flange thickness from the back face 32.90 / 31.97 / 31.25 mm at 10 / 12 /
14 mm above the rolling-circle level (32.90 / 31.97 / 31.25); 60N head width 70.98 mm
16 mm below the crown (70.98).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .profiles import Profile


@dataclass(frozen=True)
class Arc:
    """Circular arc ``z = zc +- sqrt(R^2 - (y - yc)^2)`` (mm).

    Attributes
    ----------
    yc, zc : float
        Centre (mm).
    R : float
        Radius (mm).
    upper : bool
        ``True`` for the ``+`` branch (``z`` above the centre), ``False`` for ``-``.
    """

    yc: float
    zc: float
    R: float
    upper: bool

    def _root(self, y):
        return np.sqrt(np.maximum(self.R**2 - (np.asarray(y, float) - self.yc) ** 2, 0.0))

    def z(self, y):
        """Height ``z`` (mm) at ``y`` (mm)."""
        return self.zc + (1.0 if self.upper else -1.0) * self._root(y)

    def slope(self, y):
        """``dz/dy`` (-) at ``y`` (mm); infinite where the arc is vertical."""
        with np.errstate(divide="ignore"):
            return (-1.0 if self.upper else 1.0) * (np.asarray(y, float) - self.yc) / self._root(y)


@dataclass(frozen=True)
class Line:
    """Straight line ``z = z0 + m (y - y0)`` (mm)."""

    y0: float
    z0: float
    m: float

    def z(self, y):
        """Height ``z`` (mm) at ``y`` (mm)."""
        return self.z0 + self.m * (np.asarray(y, float) - self.y0)

    def slope(self, y):
        """``dz/dy`` (-), constant."""
        return np.full_like(np.asarray(y, float), self.m)


#: LMA wheel: (y_from, y_to, name, element), y and z in mm (module docstring)
LMA_ELEMENTS = (
    (-70.0, -62.3077, "R25 flange back", Arc(-45.0, 6.6191685, 25.0, True)),
    (-62.3077, -52.5574, "R12 flange top", Arc(-54.0, 16.0, 12.0, True)),
    (-52.5574, -40.2653, "R15", Arc(-54.3607, 13.0218, 15.0, True)),
    (-40.2653, -38.0533, "70 deg flank", Line(-40.0, 17.423243, -2.747478)),
    (-38.0533, -28.4709, "R14 flange root", Arc(-24.8976, 16.8631, 14.0, False)),
    (-28.4709, -10.75, "R90", Arc(-5.5, 90.3460, 90.0, False)),
    (-10.75, 4.2535, "R450", Arc(15.5, 449.7329, 450.0, False)),
    (4.2535, 30.0, "1:40 cone", Line(4.3, -0.1276267, -0.025)),
    (30.0, 60.0, "1:15 cone", Line(30.0, -0.7701267, -1.0 / 15.0)),
    (60.0, 65.0, "45 deg chamfer", Line(60.0, -2.7701267, -1.0)),
)

#: 60N head, one half: (|y|_from, |y|_to, name, element), |y| and z (down) in mm
RAIL_60N_ELEMENTS = (
    (0.0, 9.0, "R200 crown", Arc(0.0, 200.0, 200.0, False)),
    (9.0, 25.5345, "R60", Arc(6.3, 60.1418, 60.0, False)),
    (25.5345, 34.4145, "R16", Arc(20.4053, 18.4640, 16.0, False)),
    (34.4145, 35.40, "R8", Arc(27.4099, 14.5993, 8.0, False)),
    (35.40, 36.18, "side face 1:20", Line(35.40, 14.201474, 20.0)),
)

#: the LMA's flange back from the nominal rolling circle (mm)
LMA_FLANGE_BACK_MM = -70.0


def _piecewise(elements, y: np.ndarray, label: str) -> np.ndarray:
    lo, hi = elements[0][0], elements[-1][1]
    if np.any((y < lo - 1e-9) | (y > hi + 1e-9)):
        raise ValueError(f"{label} is defined for {lo:g} <= y <= {hi:g} mm")
    z = np.full(y.shape, np.nan)
    for k, (a, b, _, el) in enumerate(elements):
        m = (y >= a) & ((y < b) if k < len(elements) - 1 else np.ones(y.shape, bool))
        z[m] = el.z(y[m])
    return z


def lma_wheel_z_mm(y_mm) -> np.ndarray:
    """LMA radius increase over the nominal rolling radius.

    Parameters
    ----------
    y_mm : array_like
        Lateral position from the nominal rolling circle (mm), positive towards the field
        side; ``-70 <= y <= 65`` (flange back to the chamfer's end).

    Returns
    -------
    numpy.ndarray
        ``z = r - r0`` (mm), positive = larger radius (28 mm at the flange top, y = -54).
    """
    return _piecewise(LMA_ELEMENTS, np.asarray(y_mm, float), "LMA")


def lma_wheel(r0: float = 0.46, flange_back_distance: float = 1.353, ds: float = 2e-5) -> Profile:
    """LMA wheel, placed as :func:`~ttb_env.contact.profiles.s1002_wheel` places S1002.

    Parameters
    ----------
    r0 : float
        Nominal rolling radius at the rolling circle (m).
    flange_back_distance : float
        Distance between the two flange backs, the wheelset's back-to-back distance (m);
        1.353 m in Chinese practice. The rolling circle lies 70 mm outside the flange
        back, at ``s = flange_back_distance / 2 + 0.070``.
    ds : float
        Sampling step (m).

    Returns
    -------
    Profile
        ``kind = "wheel"``: rolling radius ``r(s)`` (m) from the flange back to the end of
        the chamfer (135 mm).
    """
    s_rc = 0.5 * flange_back_distance - LMA_FLANGE_BACK_MM * 1e-3
    y = np.arange(LMA_ELEMENTS[0][0], LMA_ELEMENTS[-1][1] + 1e-9, ds * 1e3)
    return Profile("wheel", s_rc + y * 1e-3, r0 + lma_wheel_z_mm(y) * 1e-3, "LMA")


def rail_head_60n_mm(y_mm) -> np.ndarray:
    """Uncanted 60N head depth below its crown.

    Parameters
    ----------
    y_mm : array_like
        Lateral position from the rail centre line (mm); the head is symmetric,
        ``|y| <= 36.18`` (the end of the 1:20 side face).

    Returns
    -------
    numpy.ndarray
        Depth ``z`` below the crown (mm, positive down).
    """
    return _piecewise(RAIL_60N_ELEMENTS, np.abs(np.asarray(y_mm, float)), "60N")


def rail_60n(inclination: float = 1 / 40, gauge: float = 1.435, gauge_height: float = 0.016,
             ds: float = 2e-5) -> Profile:
    """60N rail of the left side, canted and placed as
    :func:`~ttb_env.contact.profiles.rail_60e1` places 60E1.

    Parameters
    ----------
    inclination : float
        Inward cant (-), 1/40 on Chinese lines (0: upright).
    gauge : float
        Track gauge (m), measured ``gauge_height`` below the top of rail.
    gauge_height : float
        Depth of the gauge point below the top of the canted rail (m); 16 mm in Chinese
        practice.
    ds : float
        Sampling step (m).

    Returns
    -------
    Profile
        ``kind = "rail"``: top height ``z(s)`` (m, 0 at the top) over the whole defined
        head (side faces to 29.8 mm below the crown), the innermost point
        ``gauge_height`` below the top at ``s = gauge / 2``.
    """
    half = RAIL_60N_ELEMENTS[-1][1]
    t = np.linspace(-math.pi / 2, math.pi / 2, 6001)
    y = half * np.sin(t)                                     # denser near the side faces
    z_up = -rail_head_60n_mm(y)
    # cant inward: rotate counter-clockwise in the (s outward, z up) plane
    cb, sb = math.cos(math.atan(inclination)), math.sin(math.atan(inclination))
    s_r, z_r = cb * y - sb * z_up, sb * y + cb * z_up
    z_r = z_r - z_r.max()                                    # top of rail at 0
    # gauge point: on the gauge side the height rises with y up to the top (even where
    # a 1:20 cant makes the 1:20 side face vertical in s), so find its y, then its s
    top = int(np.argmax(z_r))
    y_g = float(np.interp(-gauge_height * 1e3, z_r[:top + 1], y[:top + 1]))
    s_g = cb * y_g + sb * float(rail_head_60n_mm(y_g))
    order = np.argsort(s_r, kind="stable")
    s_r, z_r = s_r[order], z_r[order]
    s_m, z_m = (s_r - s_g) * 1e-3 + 0.5 * gauge, z_r * 1e-3
    s_new = np.arange(s_m[0], s_m[-1], ds)
    name = f"60N 1:{round(1 / inclination)}" if inclination else "60N 1:inf"
    return Profile("rail", s_new, np.interp(s_new, s_m, z_m), name)


def element_joints(elements) -> list[dict]:
    """Continuity and tangency at each joint of an element table.

    Parameters
    ----------
    elements : tuple
        :data:`LMA_ELEMENTS` or :data:`RAIL_60N_ELEMENTS`.

    Returns
    -------
    list of dict
        Per joint: ``y`` (mm), ``left`` / ``right`` (element names), ``dz_mm`` (the right
        element's ``z`` minus the left one's at ``y``, mm) and ``dangle_deg`` (the change
        of the surface direction ``atan(dz/dy)`` across the joint, deg); ``gap_mm``, the
        right element's start minus the left one's end in the table (0: no gap).
    """
    out = []
    for (_, b, n0, e0), (a, _, n1, e1) in zip(elements[:-1], elements[1:]):
        y = a
        out.append({"y": y, "left": n0, "right": n1,
                    "dz_mm": float(e1.z(y) - e0.z(y)),
                    "dangle_deg": math.degrees(float(np.arctan(e1.slope(y))
                                                     - np.arctan(e0.slope(y)))),
                    "gap_mm": float(a - b)})
    return out
