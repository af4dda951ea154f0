"""The wheel-rail force kernel shared by every solver (numba).

For each wheelset, given its motion relative to the track, the kernel looks up the
contact-geometry table (nearest tabulated y, 0.02 mm apart by default, so jumps are not
smeared), computes the normal force of every patch with Hertz (``N = C_H delta^1.5``,
zero in separation), the creepages, the Kalker linear forces saturated by
Shen-Hedrick-Elkins (or FASTSIM), and returns

- the generalised force on the wheelset dofs ``(y, z, roll, spin, yaw)``;
- per wheel: ``Q`` (vertical force on the rail, down positive), ``Y`` (lateral force on
  the rail, positive outwards, i.e. towards the flange side that climbs), the total
  normal force and the longitudinal creep force (track axes);
- per wheel the lateral and vertical force on the rail in track axes (for the bridge);
- a status: 0 ok, 1 the wheelset left the table's lateral range.

Creepages (left wheel; the right is mirrored through the sign of the contact angle in
track axes, ``delta_t = +-delta``): with ``e`` the lateral distance from the wheelset
centre to the contact point,

    xi_x = -(r - r0)/r0 - e psi'/V - r beta'/V
    xi_y = [(y' + r phi' - V psi) cos delta_t + (z' + e phi') sin delta_t] / V
    xi_sp = [psi' cos delta_t - (V/r0) sin delta_t] / V

Tangential forces act only for ``V >= v_min`` (rolling-contact theory needs rolling).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .creep import fastsim_core

# field order of the packed table array (n_y, 2 sides, 2 patches, N_FIELDS)
FIELDS = ("gap", "delta", "r", "Yc", "C_H", "a_coef", "b_coef", "C11", "C22", "C23")
N_FIELDS = len(FIELDS)


def pack_table(table) -> np.ndarray:
    """Stack a :class:`ContactTable`'s per-patch arrays into one contiguous array
    (missing secondary patches get an infinite gap)."""
    arr = np.stack([np.asarray(getattr(table, f), float) for f in FIELDS], axis=-1)
    missing = ~np.isfinite(arr[..., 1])
    arr[missing, 0] = np.inf
    arr[missing, 1:] = 0.0
    return np.ascontiguousarray(arr)


@njit(cache=True)
def _she(Fx, Fy, muN):
    f = math.sqrt(Fx * Fx + Fy * Fy)
    if f == 0.0:
        return 1.0
    if muN <= 0.0:
        return 0.0
    beta = f / muN
    if beta <= 3.0:
        return muN * (beta - beta * beta / 3.0 + beta ** 3 / 27.0) / f
    return muN / f


@njit(cache=True)
def wheel_rail_forces(tab, z0, phi0, y_start, dy, r0, a0,
                      y_side, y_c, z_rel, phi_rel, yd_rel, zd_rel, phid_rel, psi_rel, psid,
                      betad, V, G, mu, v_min, use_fastsim, n_fastsim,
                      gen, wheel, rail, status):
    """Fill ``gen`` (n, 5), ``wheel`` (n, 2, 4), ``rail`` (n, 2, 2), ``status`` (n,).

    ``y_side`` (n, 2): wheelset lateral displacement relative to each rail (m);
    ``y_c``: relative to the track centre; ``z_rel``, ``phi_rel``: vertical and roll
    relative to the track; ``*d_rel`` their rates; ``psi_rel`` yaw relative to the
    track direction; ``psid``, ``betad``: yaw and spin rates; ``a0`` (n,): static
    vertical approach; ``V`` speed (m/s).
    """
    n_y = z0.shape[0]
    i00 = int(round(-y_start / dy))
    z00 = z0[i00]
    phi00 = phi0[i00]
    for i in range(y_c.shape[0]):
        for q in range(5):
            gen[i, q] = 0.0
        status[i] = 0
        fc = (y_c[i] - y_start) / dy
        kc = int(math.floor(fc))
        if kc < 0 or kc >= n_y - 1:
            status[i] = 1
            for s in range(2):
                for q in range(4):
                    wheel[i, s, q] = 0.0
                rail[i, s, 0] = 0.0
                rail[i, s, 1] = 0.0
            continue
        w = fc - kc
        zc = (1.0 - w) * z0[kc] + w * z0[kc + 1] - z00
        phc = (1.0 - w) * phi0[kc] + w * phi0[kc + 1] - phi00
        for s in range(2):
            sgn = 1.0 if s == 0 else -1.0
            k = int(round((y_side[i, s] - y_start) / dy))
            Qs = 0.0
            Ys = 0.0
            Ns = 0.0
            Fxs = 0.0
            rl = 0.0
            rv = 0.0
            if k < 0 or k >= n_y:
                status[i] = 1
            else:
                y_tab = y_start + k * dy
                for p in range(2):
                    gap = tab[k, s, p, 0]
                    if not (gap < 1e9):
                        continue
                    delta = tab[k, s, p, 1]
                    r = tab[k, s, p, 2]
                    e = tab[k, s, p, 3] - y_tab
                    dt = sgn * delta
                    approach = a0[i] + zc - z_rel[i] + (phc - phi_rel[i]) * e - gap
                    cd = math.cos(delta)
                    dn = approach * cd
                    if dn <= 0.0:
                        continue
                    N = tab[k, s, p, 4] * dn ** 1.5
                    Fx = 0.0
                    Fy = 0.0
                    if V >= v_min:
                        c13 = N ** (1.0 / 3.0)
                        a_ = tab[k, s, p, 5] * c13
                        b_ = tab[k, s, p, 6] * c13
                        cdt = math.cos(dt)
                        sdt = math.sin(dt)
                        xi_x = -(r - r0) / r0 - psid[i] * e / V - r * betad[i] / V
                        vy = yd_rel[i] + r * phid_rel[i] - V * psi_rel[i]
                        vz = zd_rel[i] + e * phid_rel[i]
                        xi_y = (vy * cdt + vz * sdt) / V
                        xi_sp = (psid[i] * cdt - V / r0 * sdt) / V
                        if use_fastsim:
                            Fx, Fy, _ = fastsim_core(xi_x, xi_y, xi_sp, a_, b_, N, mu, G,
                                                     tab[k, s, p, 7], tab[k, s, p, 8],
                                                     tab[k, s, p, 9], n_fastsim)
                        else:
                            ab = a_ * b_
                            Fx = -G * ab * tab[k, s, p, 7] * xi_x
                            Fy = (-G * ab * tab[k, s, p, 8] * xi_y
                                  - G * ab ** 1.5 * tab[k, s, p, 9] * xi_sp)
                            eps = _she(Fx, Fy, mu * N)
                            Fx *= eps
                            Fy *= eps
                    sd = math.sin(dt)
                    cdt = math.cos(dt)
                    FY = -N * sd + Fy * cdt        # on the wheel, track axes
                    FZ = N * cdt + Fy * sd
                    gen[i, 0] += FY
                    gen[i, 1] += FZ
                    gen[i, 2] += e * FZ + r * FY
                    gen[i, 3] += -r * Fx
                    gen[i, 4] += -e * Fx
                    Qs += FZ
                    Ys += -sgn * FY
                    Ns += N
                    Fxs += Fx
                    rl += -FY
                    rv += -FZ
            wheel[i, s, 0] = Qs
            wheel[i, s, 1] = Ys
            wheel[i, s, 2] = Ns
            wheel[i, s, 3] = Fxs
            rail[i, s, 0] = rl
            rail[i, s, 1] = rv


def static_approach(table, Q0: np.ndarray) -> np.ndarray:
    """Vertical approach (m) that makes the centred wheelset carry ``Q0`` per wheel."""
    i0 = int(np.argmin(np.abs(table.y)))
    d = table.delta[i0, 0, 0]
    C_H = table.C_H[i0, 0, 0]
    N0 = np.asarray(Q0, float) / math.cos(d)
    return (N0 / C_H) ** (2.0 / 3.0) / math.cos(d)
