"""Thermal actions on the FE bridge and the track irregularity they cause.

Supported actions (case studies B, C, D):

- a uniform temperature change ``dT`` of chosen members: free axial strain ``alpha dT``;
- a vertical gradient through the deck, linear (top minus bottom ``dT_g``) or
  exponential ``T(y) = T0 exp(-a y)`` with ``y`` measured down from the top surface.
  A gradient is split into its uniform part ``eps0`` and its linear part (free
  curvature ``kappa = d(eps)/dz``); the self-equilibrated remainder causes no
  deformation of a beam and is dropped. The section is taken as of constant width over
  its depth for this split (**assumption**, exact for a rectangle; for a box girder pass
  your own ``(eps0, kappa)`` to :func:`thermal_load_vector`);
- the case-B rule for the pier-height change, ``dz = alpha h dT``, interpolated
  linearly along the line between supports.

Free thermal strains become consistent equivalent nodal loads, the static solution of
the FE model gives the deformed bridge, and :func:`rail_profiles` maps the deformed deck
to vertical and lateral irregularity profiles of both rails.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as sla

from ..bridge.builders import DECK
from ..bridge.model import FrameModel
from ..scenario import BridgeSpec, EventSpec, TrackSpec

_GAUSS_Y, _GAUSS_W = np.polynomial.legendre.leggauss(40)


def gradient_strain(temperature: Callable[[np.ndarray], np.ndarray], depth_m: float,
                    alpha: float) -> tuple[float, float]:
    """Uniform strain ``eps0`` (-) and free curvature ``kappa`` (1/m, positive when the
    top expands more) of a constant-width section with temperature ``T(y)`` (degC),
    ``y`` measured down from the top (0 to ``depth_m``).

    ``eps0 = alpha/h int T dy`` and ``kappa = alpha int T z dy / (h^3/12)`` with
    ``z = h/2 - y`` the height above the centroid.
    """
    h = float(depth_m)
    y = 0.5 * h * (_GAUSS_Y + 1.0)
    w = 0.5 * h * _GAUSS_W
    T = np.asarray(temperature(y), float)
    z = 0.5 * h - y
    eps0 = alpha * float(w @ T) / h
    kappa = alpha * float(w @ (T * z)) / (h**3 / 12.0)
    return eps0, kappa


def member_strains(bridge: BridgeSpec, event: EventSpec) -> dict[str, tuple[float, float]]:
    """``{"deck": (eps0, kappa), "pier": (eps0, kappa)}`` for a thermal event."""
    out = {}
    for group, sec in (("deck", bridge.deck), ("pier", bridge.pier)):
        applies = event.members in ("all", "deck" if group == "deck" else "piers")
        eps0 = sec.alpha_T_1_degC * event.delta_T_degC if applies else 0.0
        kappa = 0.0
        if group == "deck" and event.gradient != "none":
            if event.gradient == "linear":
                dT = event.gradient_delta_T_degC
                profile = lambda y, h=sec.depth_m: dT * (0.5 - y / h)  # noqa: E731
            else:
                profile = lambda y: event.T0_degC * np.exp(-event.a_1_m * y)  # noqa: E731
            e_g, kappa = gradient_strain(profile, sec.depth_m, sec.alpha_T_1_degC)
            eps0 += e_g
        out[group] = (eps0, kappa)
    return out


def thermal_load_vector(fe: FrameModel, strains: dict[str, tuple[float, float]]) -> np.ndarray:
    """Equivalent nodal loads (free dofs, N and N m) of free thermal strains.

    ``strains`` maps a member group (``"deck"``, ``"pier"``; a beam belongs to the group
    its ``group`` name starts with) to ``(eps0, kappa)``. ``kappa`` is a curvature in the
    element's local x-z plane (vertical for the deck): the element's ``w'' = -kappa``.
    """
    f = np.zeros(fe.n_dof)
    for e, beam in enumerate(fe.beams):
        key = next((g for g in strains if beam.group.startswith(g)), None)
        if key is None:
            continue
        eps0, kappa = strains[key]
        if eps0 == 0.0 and kappa == 0.0:
            continue
        s = beam.section
        n = s.E * s.A * eps0
        m = s.E * s.Iy * kappa
        f_local = np.zeros(12)
        f_local[0], f_local[6] = -n, n
        f_local[4], f_local[10] = -m, m
        f += fe.element_load(e, f_local)
    return f


def static_solution(fe: FrameModel, f: np.ndarray) -> np.ndarray:
    """Static displacement (free dofs) under the load vector ``f``."""
    return sla.spsolve(fe.K.tocsc(), f)


@dataclass(frozen=True)
class RailProfiles:
    """Deformation of both rails along the line, ready to add to random irregularity.

    Arrays are sampled at ``x_m``; vertical is positive up and lateral positive in +y,
    both in m. "left" is the rail at ``+gauge/2``.
    """

    x_m: np.ndarray
    vertical_left_m: np.ndarray
    vertical_right_m: np.ndarray
    lateral_left_m: np.ndarray
    lateral_right_m: np.ndarray

    @property
    def vertical_m(self) -> np.ndarray:
        return 0.5 * (self.vertical_left_m + self.vertical_right_m)

    @property
    def lateral_m(self) -> np.ndarray:
        return 0.5 * (self.lateral_left_m + self.lateral_right_m)


def rail_profiles(fe: FrameModel, u: np.ndarray, track: TrackSpec,
                  x_m: np.ndarray) -> RailProfiles:
    """Rail displacements of a static deck deformation ``u`` at deck positions ``x_m``,
    through the rigid offset from the deck axis to each rail."""
    x_m = np.asarray(x_m, float)
    out = {}
    for side, sgn in (("left", 1.0), ("right", -1.0)):
        off = (0.0, track.lateral_offset_m + sgn * track.gauge_m / 2, track.rail_height_m)
        d = np.array([(fe.point_matrix(DECK, x, off) @ u)[:3] for x in x_m])
        out[f"vertical_{side}_m"] = d[:, 2]
        out[f"lateral_{side}_m"] = d[:, 1]
    return RailProfiles(x_m=x_m, **out)


def pier_top_rise(height_m, delta_T_degC: float, alpha: float = 1.0e-5):
    """Case-B rule: vertical pier-top displacement ``alpha h dT`` (m)."""
    return alpha * np.asarray(height_m, float) * delta_T_degC


def interpolated_support_profile(x_supports_m, dz_supports_m, x_m, lead_m: float = 20.0):
    """Case-B rule: support displacements interpolated linearly along the line, from zero
    ``lead_m`` before the first support to zero ``lead_m`` after the last."""
    xs = np.asarray(x_supports_m, float)
    dz = np.asarray(dz_supports_m, float)
    if xs.shape != dz.shape or xs.ndim != 1 or np.any(np.diff(xs) <= 0):
        raise ValueError("support positions must be a strictly increasing 1-D array matching "
                         "the displacements")
    xp = np.r_[xs[0] - lead_m, xs, xs[-1] + lead_m]
    fp = np.r_[0.0, dz, 0.0]
    return np.interp(np.asarray(x_m, float), xp, fp, left=0.0, right=0.0)
