"""An independent OpenSeesPy model of a scenario bridge, built from the scenario's
published inputs (not from the toolkit's matrices), for cross-checks.

Same data, same mesh rule (elements no longer than ``element_length_m``, a node at the
impact height), elasticBeamColumn members with lumped translational mass plus explicit
nodal torsional inertia rho (Iy + Iz) L / 2 (OpenSees' lumped beam mass has none),
zeroLength foundation and bearing springs with Elastic(k, eta = c) materials (excluded
from Rayleigh damping, as the toolkit does), Rayleigh alpha M + beta K on the members.
"""
from __future__ import annotations

import math

import numpy as np

ops = None


def _ops():
    global ops
    if ops is None:
        import openseespy.opensees as _o
        ops = _o
    return ops


def _segments(length, target, breaks=()):
    pts = sorted({0.0, length, *[b for b in breaks if 0 < b < length]})
    out = []
    for a, b in zip(pts[:-1], pts[1:]):
        n = max(1, math.ceil((b - a) / target - 1e-9))
        out += [a + (b - a) * k / n for k in range(n)]
    return out + [length]


def build(scen, impact_height=None):
    o = _ops()
    o.wipe()
    o.model("basic", "-ndm", 3, "-ndf", 6)
    b = scen.bridge
    d, p = b.deck, b.pier
    tags = {"deck": {}, "pier": {}}
    nid = [0]

    def node(x, y, z):
        nid[0] += 1
        o.node(nid[0], x, y, z)
        return nid[0]

    xs = []
    acc = 0.0
    for span in b.spans_m:
        seg = _segments(span, d.element_length_m)
        xs += [acc + s for s in (seg if not xs else seg[1:])]
        acc += span
    deck_nodes = [node(x, 0.0, b.deck_z_m) for x in xs]
    for x, n in zip(xs, deck_nodes):
        tags["deck"][round(x, 6)] = n
    o.geomTransf("Linear", 1, 0.0, 0.0, 1.0)      # deck: vecxz = +Z
    o.geomTransf("Linear", 2, 1.0, 0.0, 0.0)      # piers: vecxz = +X
    eid = [0]
    rot_mass: dict[int, float] = {}
    rot_dof: dict[int, int] = {}

    def beam(i, j, sec, transf, L, torsion_dof):
        eid[0] += 1
        G = sec.E_Pa / (2 * (1 + sec.nu))
        o.element("elasticBeamColumn", eid[0], i, j, sec.A_m2, sec.E_Pa, G, sec.It_m4,
                  sec.I_vertical_m4, sec.I_lateral_m4, transf, "-mass",
                  sec.rho_kg_m3 * sec.A_m2 + sec.added_mass_kg_m)
        jr = sec.rho_kg_m3 * (sec.I_vertical_m4 + sec.I_lateral_m4) * L / 2
        for n in (i, j):
            rot_mass[n] = rot_mass.get(n, 0.0) + jr
            rot_dof[n] = torsion_dof

    for (x0, n0), (x1, n1) in zip(zip(xs[:-1], deck_nodes[:-1]), zip(xs[1:], deck_nodes[1:])):
        beam(n0, n1, d, 1, x1 - x0, 4)
    h = b.deck_z_m - b.pier_base_z_m
    mat = [0]

    def spring(i, j, k, c):
        mats, dirs = [], []
        for dof in range(6):
            if k[dof] == 0 and c[dof] == 0:
                continue
            mat[0] += 1
            o.uniaxialMaterial("Elastic", mat[0], k[dof], c[dof])
            mats.append(mat[0]); dirs.append(dof + 1)
        eid[0] += 1
        o.element("zeroLength", eid[0], i, j, "-mat", *mats, "-dir", *dirs)

    for kp, xp in enumerate(b.pier_x_m, start=1):
        breaks = [impact_height] if (impact_height is not None and kp == scen.event.pier) else []
        zs = _segments(h, p.element_length_m, breaks)
        pn = [node(xp, 0.0, b.pier_base_z_m + z) for z in zs]
        tags["pier"][kp] = dict(zip([round(z, 6) for z in zs], pn))
        for (z0, n0), (z1, n1) in zip(zip(zs[:-1], pn[:-1]), zip(zs[1:], pn[1:])):
            beam(n0, n1, p, 2, z1 - z0, 6)
        ground = node(xp, 0.0, b.pier_base_z_m)
        o.fix(ground, 1, 1, 1, 1, 1, 1)
        spring(ground, pn[0], b.foundation.k, b.foundation.c)
        spring(pn[-1], tags["deck"][round(xp, 6)], b.bearing.k, b.bearing.c)
    for n, m in rot_mass.items():
        v = [0.0] * 6
        v[rot_dof[n] - 1] = m
        o.mass(n, *v)
    fx_start = 1 if b.fixed_end in ("start", "both") else 0
    fx_end = 1 if b.fixed_end in ("end", "both") else 0
    o.fix(deck_nodes[0], fx_start, 1, 1, 1, 0, 0)
    o.fix(deck_nodes[-1], fx_end, 1, 1, 1, 0, 0)
    return tags


def frequencies(n):
    o = _ops()
    lam = o.eigen("-genBandArpack", n)
    return np.sqrt(np.array(lam)) / (2 * np.pi)


def transient(scen, force, dt, duration, impact_node, record_nodes):
    """Newmark (average acceleration) response to ``force(t)`` (N, global +y) at
    ``impact_node``; returns ``(t, {node: uy history})``."""
    o = _ops()
    from ttb_env.bridge.damping import rayleigh_coefficients
    alpha, beta = rayleigh_coefficients(scen.bridge.damping)
    o.rayleigh(alpha, beta, 0.0, 0.0)
    n = int(round(duration / dt))
    t = np.arange(n + 1) * dt
    o.timeSeries("Path", 1, "-dt", dt, "-values", *force(t).tolist())
    o.pattern("Plain", 1, 1)
    o.load(impact_node, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0)
    o.constraints("Plain")
    o.numberer("RCM")
    o.system("UmfPack")
    o.test("NormDispIncr", 1e-12, 10)
    o.algorithm("Linear")
    o.integrator("Newmark", 0.5, 0.25)
    o.analysis("Transient")
    hist = {m: np.zeros(n + 1) for m in record_nodes}
    for i in range(1, n + 1):
        if o.analyze(1, dt) != 0:
            raise RuntimeError(f"OpenSees transient failed at step {i}")
        for m in record_nodes:
            hist[m][i] = o.nodeDisp(m, 2)
    return t, hist
