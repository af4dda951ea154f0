"""Track-structure longitudinal interaction (``ttb_env.track.interaction``) against closed
forms, its own equilibrium, and an independent OpenSeesPy model of UIC 774-3's E1-3
geometry (``docs/case-e.md``).

Closed forms (linear springs: plateaus far above any spring force): the rail and deck
equations ``EA_r u_r'' = k (u_r - u_d) - q``, ``EA_d u_d'' = -k (u_r - u_d)`` on the
deck and ``EA_r u_r'' = k u_r`` on the embankments decouple into the sum
``S = EA_r u_r + EA_d u_d`` (``S'' = -q``) and the slip ``w = u_r - u_d``
(``w'' = mu^2 w - q / EA_r``, ``mu^2 = k (1/EA_r + 1/EA_d)``); with decaying
exponentials on the embankments and the deck's end conditions (its bearing spring,
a free end) six constants follow from a 6 x 6 linear system. The FE model lumps the
springs at nodes and takes the rail force from linear bars: its error is of order
``(lambda h)^2 / 12`` (``lambda = sqrt(k / EA_r)`` = 0.056 1/m, h = 0.5 m: 7e-5;
measured 1.3e-5 to 1.1e-4), so 1e-3 of the largest value is the tolerance (the
issue's).
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from ttb_env.track.interaction import (DeckSupport, InteractionDeck, InteractionError,
                                       StageLoads, TrackBridge, TrackBridgeInteraction,
                                       TrackResistance, solve_stage)

E_RAIL = 2.1e11
A_RAIL = 2 * 76.70e-4                       # two UIC60 rails, m2
ALPHA_RAIL = 1.2e-5
# ASSUMED for the E1-3 geometry (the code's own test table is not public here): a steel
# deck of A = 0.74 m2, I = 2.59 m4, rail level 2.6 m above its neutral axis. The
# OpenSees comparison runs both codes on the same inputs, so these do not decide it
E_DECK, A_DECK, I_DECK, ARM = 2.1e11, 0.74, 2.59, 2.6
ALPHA_DECK = 1.2e-5
K_FIXED = 600_000e3                          # fixed bearing, N/m (E1-3)
L_DECK = 60.0
LINEAR = TrackResistance(1e12, 1e12, 1e5)    # k = 1e7 N/m per m, plateaus never reached


def _e13(resistance=None, element_m=0.5, k_fixed=K_FIXED, embankment_m=300.0,
         movable=True, arm=ARM) -> TrackBridgeInteraction:
    sup = (DeckSupport(0.0, k_fixed), DeckSupport(L_DECK, 0.0)) if movable else (
        DeckSupport(0.0, k_fixed),)
    deck = InteractionDeck(0.0, L_DECK, E_DECK * A_DECK, E_DECK * I_DECK, arm, ALPHA_DECK, sup)
    r = resistance or TrackResistance.uic_ballasted()
    return TrackBridgeInteraction(TrackBridge((deck,), E_RAIL * A_RAIL, ALPHA_RAIL, r, r,
                                              embankment_m=embankment_m, element_m=element_m))


def _closed_form(k, EAr, EAd, K, L, eps_T, q):
    """Rail force N_r(x), deck displacement u_d(x) and the bearing force of the linear
    problem: deck on a spring K at x = 0, free at L, free strain eps_T in the deck,
    uniform q on the rail over the deck (see the module docstring)."""
    lam = math.sqrt(k / EAr)
    mu = math.sqrt(k * (1 / EAr + 1 / EAd))
    tot = EAr + EAd
    wp = q / (EAr * mu**2)                                   # particular slip

    # unknowns: A (left emb.), B (right emb.), c0, c1 (S = -q x^2/2 + c1 x + c0),
    # c2, c3 (w = wp + c2 e^{mu x} + c3 e^{-mu (L - x)}... written decaying from each end)
    def parts(x):
        e1, e2 = math.exp(-mu * x), math.exp(-mu * (L - x))
        # w = wp + c2 e1 + c3 e2 ; w' = -mu c2 e1 + mu c3 e2
        return e1, e2

    rows, rhs = [], []

    def ur_row(x):       # coefficients of u_r(x) on (A, B, c0, c1, c2, c3) and constant
        e1, e2 = parts(x)
        c = np.array([0, 0, 1 / tot, x / tot, EAd * e1 / tot, EAd * e2 / tot])
        const = (-q * x * x / 2 + EAd * wp) / tot
        return c, const

    def dur_row(x):
        e1, e2 = parts(x)
        c = np.array([0, 0, 0, 1 / tot, -mu * EAd * e1 / tot, mu * EAd * e2 / tot])
        return c, -q * x / tot

    def ud_row(x):
        e1, e2 = parts(x)
        c = np.array([0, 0, 1 / tot, x / tot, -EAr * e1 / tot, -EAr * e2 / tot])
        return c, (-q * x * x / 2 - EAr * wp) / tot

    def dud_row(x):
        e1, e2 = parts(x)
        c = np.array([0, 0, 0, 1 / tot, mu * EAr * e1 / tot, -mu * EAr * e2 / tot])
        return c, -q * x / tot

    # u_r(0) = A, u_r'(0) = lam A; u_r(L) = B, u_r'(L) = -lam B
    c, k0 = ur_row(0.0)
    rows.append(c - np.array([1, 0, 0, 0, 0, 0])); rhs.append(-k0)
    c, k0 = dur_row(0.0)
    rows.append(c - np.array([lam, 0, 0, 0, 0, 0])); rhs.append(-k0)
    c, k0 = ur_row(L)
    rows.append(c - np.array([0, 1, 0, 0, 0, 0])); rhs.append(-k0)
    c, k0 = dur_row(L)
    rows.append(c + np.array([0, lam, 0, 0, 0, 0])); rhs.append(-k0)
    # the deck's end node at x = 0: its axial force N_d(0) = EA_d (u_d'(0) - eps_T)
    # balances the bearing's -K u_d(0)
    c1_, k1 = dud_row(0.0)
    c2_, k2 = ud_row(0.0)
    rows.append(EAd * c1_ - K * c2_); rhs.append(-(EAd * k1 - EAd * eps_T - K * k2))
    # EA_d (u_d'(L) - eps_T) = 0
    c, k0 = dud_row(L)
    rows.append(EAd * c); rhs.append(-(EAd * k0 - EAd * eps_T))
    sol = np.linalg.solve(np.array(rows), np.array(rhs))
    A, B = sol[0], sol[1]

    def N_r(x):
        x = np.asarray(x, float)
        out = np.empty_like(x)
        left, right = x < 0, x > L
        mid = ~(left | right)
        out[left] = EAr * lam * A * np.exp(lam * x[left])
        out[right] = -EAr * lam * B * np.exp(-lam * (x[right] - L))
        for i in np.flatnonzero(mid):
            c, k0 = dur_row(x[i])
            out[i] = EAr * (c @ sol + k0)
        return out

    def u_d(x):
        return np.array([ud_row(xi)[0] @ sol + ud_row(xi)[1] for xi in np.atleast_1d(x)])

    return N_r, u_d, -K * u_d(0.0)[0]


@pytest.mark.parametrize("case", ["temperature", "braking"])
def test_linear_springs_against_the_closed_form(case):
    dT, q = (35.0, 0.0) if case == "temperature" else (0.0, 20e3)
    K = K_FIXED if case == "temperature" else 50e6          # braking: a soft pier spring
    # the closed form holds the rails at the deck's neutral axis: no rigid arm (with one,
    # the springs' shear at the rail level bends the deck as well)
    m = _e13(LINEAR, element_m=0.5, k_fixed=K, arm=0.0)
    loads = (StageLoads(deck_dT_degC=dT) if case == "temperature"
             else StageLoads(braking_N_m=q, train_m=(0.0, L_DECK)))
    st = solve_stage(m, m.initial_state(), loads, increments=1)
    r = m.result(st)
    N_r, u_d, support = _closed_form(1e7, E_RAIL * A_RAIL, E_DECK * A_DECK, K, L_DECK,
                                     ALPHA_DECK * dT, q)
    want = N_r(r.x_elem_m)
    np.testing.assert_allclose(r.rail_force_N, want, rtol=0, atol=1e-3 * np.abs(want).max())
    ud = r.deck_disp_m[0][:, 0]
    xd = r.x_m[m.mesh.deck_nodes[0]]
    np.testing.assert_allclose(ud, u_d(xd), rtol=0, atol=1e-3 * np.abs(u_d(xd)).max())
    assert r.support_force_N[0][0] == pytest.approx(support, rel=1e-3)


def test_plastic_zones_carry_the_plateau_and_forces_balance():
    m = _e13(element_m=0.5)
    res = TrackResistance.uic_ballasted()
    st1 = solve_stage(m, m.initial_state(), StageLoads(deck_dT_degC=35.0))
    r1 = m.result(st1)
    x = r1.x_m
    # in a slipping zone the rail force changes by exactly the plateau per metre: at a
    # node whose springs all slip, dN = r * (tributary length) on the unloaded track
    inner = np.arange(1, x.size - 1)
    single = np.bincount(m.mesh.s_node, minlength=x.size) == 1     # not a deck end
    slip = inner[r1.slipping[inner] & single[inner]]
    assert slip.size > 20                           # the deck ends slip at +35 degC
    dN = np.abs(np.diff(r1.rail_force_N))[slip - 1]
    trib = 0.5 * (x[slip + 1] - x[slip - 1])
    # (each node balances to the Newton tolerance, 1e-3 N on forces of 1e4 N)
    np.testing.assert_allclose(dN, res.unloaded_N_m * trib, rtol=1e-6)
    # the fixed bearing takes what the springs on the deck give it
    on_deck = m.mesh.s_deck >= 0
    delta = m.D @ st1.u
    fs = m._springs(delta, st1.slip, st1.slip_extra, st1.loaded)[0]
    # (to the Newton tolerance summed over the deck's nodes: 1e-7 of 8e5 N)
    assert r1.support_force_N[0][0] == pytest.approx(-fs[on_deck].sum(), rel=1e-7)
    # braking on the deformed state (the loaded resistance under the train): the
    # applied total goes to the bearing, the embankment springs and the rail's far ends
    st2 = solve_stage(m, st1, StageLoads(braking_N_m=20e3, train_m=(-240.0, 60.0)))
    r2 = m.result(st2)
    delta = m.D @ st2.u
    fs2 = m._springs(delta, st2.slip, st2.slip_extra, st2.loaded)[0]
    emb = ~on_deck
    # the rail's fixed far ends take -N at the left, +N at the right
    ends = r2.rail_force_N[0] - r2.rail_force_N[-1]
    total = -r2.support_force_N[0][0] + fs2[emb].sum() + ends
    assert total == pytest.approx(20e3 * 300.0, rel=1e-7)


def test_deck_bending_moves_the_rail_level():
    # a simply supported deck under a uniform vertical load rotates its ends by
    # q L^3 / (24 EI); with a resistance too weak to hold it, the deck top at the ends
    # moves by -+ e theta (the rigid arm): 1e-3 (bending is exact with cubic beams)
    weak = TrackResistance(1e-3, 1e-3, 2e-3)
    m = _e13(weak, element_m=1.0)
    q = 80e3
    st = solve_stage(m, m.initial_state(), StageLoads(vertical_N_m=q, train_m=(-100.0, 100.0)),
                     increments=1)
    r = m.result(st)
    theta = q * L_DECK**3 / (24 * E_DECK * I_DECK)
    on = m.mesh.deck_nodes[0]
    top = r.deck_top_disp_m[on]
    u0 = r.deck_disp_m[0][0, 0]
    # the deck's left end rotates by -theta (sagging), its top moves +e theta there
    assert top[0] - u0 == pytest.approx(ARM * theta, rel=1e-3)
    assert top[-1] - r.deck_disp_m[0][-1, 0] == pytest.approx(-ARM * theta, rel=1e-3)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="loaded_N_m"):
        TrackResistance(60e3, 20e3, 2e-3)
    with pytest.raises(ValueError, match="elastic_limit_m"):
        TrackResistance(20e3, 60e3, 0.0)
    with pytest.raises(ValueError, match="no longitudinal support"):
        TrackBridge((InteractionDeck(0, 60, 1e10, 1e10, 2, 1e-5,
                                     (DeckSupport(0.0), DeckSupport(60.0))),),
                    1e9, 1.2e-5, TrackResistance.uic_ballasted(), TrackResistance.uic_ballasted())
    with pytest.raises(ValueError, match="two vertical supports"):
        _e13(movable=False)
    m = _e13()
    with pytest.raises(ValueError, match="train_m"):
        solve_stage(m, m.initial_state(), StageLoads(braking_N_m=1.0, train_m=(10.0, 5.0)))


def test_a_stage_that_cannot_converge_raises_with_the_stage_named():
    m = _e13()
    with pytest.raises(InteractionError, match="braking stage"):
        solve_stage(m, m.initial_state(), StageLoads(braking_N_m=20e3, train_m=(-240.0, 60.0)),
                    max_iter=1, name="braking stage")


# ------------------------------------------------------------------ OpenSeesPy
def _static(ops, increments: int) -> None:
    """A load-controlled static Newton analysis of the current patterns."""
    ops.system("UmfPack")
    ops.numberer("RCM")
    ops.constraints("Plain")
    ops.test("NormUnbalance", 1e-3, 100)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 1.0 / increments)
    ops.analysis("Static")
    assert ops.analyze(increments) == 0


def _opensees_e13(m: TrackBridgeInteraction, dT: float, q: float, train: tuple,
                  increments: int = 10) -> tuple[np.ndarray, float]:
    """The same discrete problem in OpenSees (1D): truss rails and deck, zeroLength
    ElasticPP springs (the loaded extra springs added after the thermal stage, unstressed
    where the rail then is), the deck temperature as its equivalent end loads. Returns
    the rail element forces and the deck's free-end displacement."""
    ops = pytest.importorskip("openseespy.opensees", reason="OpenSeesPy is in the dev extra")
    mesh, tb = m.mesh, m.tb
    ops.wipe()
    ops.model("basic", "-ndm", 1, "-ndf", 1)
    x = mesh.x
    n = x.size
    for i in range(n):                                     # rail nodes 1..n
        ops.node(i + 1, float(x[i]))
    on = mesh.deck_nodes[0]
    deck_tag = {}
    for j, i in enumerate(on):                             # deck nodes
        deck_tag[i] = 100000 + j
        ops.node(deck_tag[i], float(x[i]))
    ops.fix(1, 1)
    ops.fix(n, 1)
    ops.uniaxialMaterial("Elastic", 1, E_RAIL)
    ops.uniaxialMaterial("Elastic", 2, E_DECK)
    ops.uniaxialMaterial("Elastic", 3, K_FIXED)
    for e in range(n - 1):
        ops.element("truss", e + 1, e + 1, e + 2, A_RAIL, 1)
    for j in range(on.size - 1):
        ops.element("truss", 50000 + j, deck_tag[on[j]], deck_tag[on[j + 1]], A_DECK, 2)
    ops.node(900000, 0.0)
    ops.fix(900000, 1)
    ops.element("zeroLength", 900001, 900000, deck_tag[on[0]], "-mat", 3, "-dir", 1)
    res = tb.deck_resistance
    ground = 200000
    mat = 10
    ele = 300000
    for s in range(mesh.s_node.size):
        i = int(mesh.s_node[s])
        R, k = m.R[s], m.k[s]
        if mesh.s_deck[s] >= 0:
            base = deck_tag[i]
        else:
            ground += 1
            ops.node(ground, float(x[i]))
            ops.fix(ground, 1)
            base = ground
        mat += 1
        ops.uniaxialMaterial("ElasticPP", mat, k, R / k, -R / k, 0.0)
        ele += 1
        ops.element("zeroLength", ele, base, i + 1, "-mat", mat, "-dir", 1)
    N = E_DECK * A_DECK * ALPHA_DECK * dT
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(deck_tag[on[0]], -N)
    ops.load(deck_tag[on[-1]], N)
    _static(ops, increments)
    ops.loadConst("-time", 0.0)
    # the loaded resistance under the train: extra springs from the current slip on
    a, b = train
    for s in range(mesh.s_node.size):
        i = int(mesh.s_node[s])
        if not (a - 1e-9 <= x[i] <= b + 1e-9):
            continue
        base = deck_tag[i] if mesh.s_deck[s] >= 0 else None
        if base is None:
            ground += 1
            ops.node(ground, float(x[i]))
            ops.fix(ground, 1)
            base = ground
        R, k = m.R_extra[s], m.k_extra[s]
        mat += 1
        ops.uniaxialMaterial("ElasticPP", mat, k, R / k, -R / k)
        ele += 1
        # a zeroLength element added to a displaced domain measures its deformation
        # from the nodes' displacements at its creation: it starts unstressed
        ops.element("zeroLength", ele, base, i + 1, "-mat", mat, "-dir", 1)
    w = np.zeros(n)
    for e in range(n - 1):                                  # nodal shares of q on [a, b]
        lo, hi = max(x[e], a), min(x[e + 1], b)
        if hi > lo:
            L = x[e + 1] - x[e]
            s0, s1 = (lo - x[e]) / L, (hi - x[e]) / L
            w[e] += L * ((s1 - s1**2 / 2) - (s0 - s0**2 / 2))
            w[e + 1] += L * (s1**2 / 2 - s0**2 / 2)
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    for i in np.flatnonzero(w):
        ops.load(int(i) + 1, float(q * w[i]))
    ops.wipeAnalysis()
    _static(ops, increments)
    forces = np.array([ops.basicForce(e + 1)[0] for e in range(n - 1)])
    end = ops.nodeDisp(deck_tag[on[-1]], 1)
    ops.wipe()
    return forces, end


def test_uic_e13_against_opensees_at_16_train_positions():
    # E1-3 (UIC 774-3 appendix D geometry): 300 m embankment + 60 m deck + 300 m
    # embankment, fixed bearing 600,000 kN/m, two UIC60 rails, ballasted 20 / 60 kN/m
    # at 2 mm; deck +35 degC, then 20 kN/m braking over 300 m at 16 positions of the
    # train's head (from just onto the deck to 300 m past it). The same mesh (1 m) in
    # both, so the two codes solve the same discrete equations, each to a residual of
    # 1e-3 N on rail forces of ~5e5 N: 1e-6 of each position's largest rail force and
    # of the deck displacement (the issue asks 1 %; measured 1.5e-13 and 2e-14), far
    # below any modelling difference (one spring's law, the loaded springs' start)
    # (the rails at the deck's neutral axis in both: the OpenSees deck is a truss)
    m = _e13(element_m=1.0, arm=0.0)
    st1 = solve_stage(m, m.initial_state(), StageLoads(deck_dT_degC=35.0))
    worst_s, worst_d = 0.0, 0.0
    for head in np.linspace(10.0, 360.0, 16):
        train = (head - 300.0, head)
        st2 = solve_stage(m, st1, StageLoads(braking_N_m=20e3, train_m=train))
        r = m.result(st2)
        f_os, end_os = _opensees_e13(m, 35.0, 20e3, train)
        scale = np.abs(r.rail_force_N).max()
        worst_s = max(worst_s, np.abs(r.rail_force_N - f_os).max() / scale)
        worst_d = max(worst_d, abs(r.deck_disp_m[0][-1, 0] - end_os) / abs(end_os))
    assert worst_s < 1e-6 and worst_d < 1e-6, (worst_s, worst_d)


def test_the_fe_frame_gives_what_the_beam_deck_gives_on_a_simply_supported_span():
    # the bundled 25 m simply supported span (fixed at its start abutment) as the
    # toolkit's FE frame, and as an InteractionDeck of the same section on a rigid
    # fixed bearing (1e16 N/m) and a roller: the same beam on the same 0.625 m mesh, so
    # the FE frame's coupling (its free dofs beside the rails, the rail-level rows of
    # its point matrix, its thermal load vector, the vertical load by Gauss points)
    # must reproduce the beam deck to round-off and the bearing's 1e-16 N/m
    # compliance: 1e-6 (measured 1e-8 thermal, 2e-9 with the train)
    from ttb_env.scenario import load
    from ttb_env.simulation import compile_bridge
    from ttb_env.track.interaction import FrameInteraction

    s = load("simply-supported-beam")
    cb = compile_bridge(s, "full")
    d, e = s.bridge.deck, 1.2
    res = TrackResistance.uic_ballasted()
    EA_r = E_RAIL * A_RAIL
    frame = FrameInteraction(cb.fe, length_m=25.0, rail_offset_m=(0.0, 0.0, e), rail_EA_N=EA_r,
                             rail_alpha_1_degC=ALPHA_RAIL, deck_resistance=res,
                             embankment_resistance=res, element_m=0.625, embankment_m=200.0)
    deck = InteractionDeck(0.0, 25.0, d.E_Pa * d.A_m2, d.E_Pa * d.I_vertical_m4, e,
                           d.alpha_T_1_degC, (DeckSupport(0.0, 1e16), DeckSupport(25.0, 0.0)))
    beam = TrackBridgeInteraction(TrackBridge((deck,), EA_r, ALPHA_RAIL, res, res,
                                              embankment_m=200.0, element_m=0.625))
    stages = (StageLoads(deck_dT_degC=30.0),
              StageLoads(vertical_N_m=80e3, braking_N_m=20e3, train_m=(-100.0, 20.0)))
    a, b = frame.initial_state(), beam.initial_state()
    for ld in stages:
        a, b = solve_stage(frame, a, ld), solve_stage(beam, b, ld)
        ra, rb = frame.result(a), beam.result(b)
        np.testing.assert_allclose(ra.rail_force_N, rb.rail_force_N, rtol=0,
                                   atol=1e-6 * np.abs(rb.rail_force_N).max())
        on = np.isfinite(rb.deck_top_disp_m)
        np.testing.assert_allclose(ra.deck_top_disp_m[on], rb.deck_top_disp_m[on], rtol=0,
                                   atol=1e-6 * np.abs(rb.deck_top_disp_m[on]).max())
    assert frame.frame_displacement(a).shape == (cb.fe.n_dof,)


def test_a_rail_expansion_device_lets_the_rail_breathe():
    # a device on the embankment, 200 m from the deck; the rail cools by 40 degC. At
    # the device the rail passes no force, and from there on its resistance builds
    # the force up at the plateau r = 20 kN/m until it reaches the restrained E A alpha
    # dT (the breathing length E A alpha dT / r, 77 m here): in the slipping zone the
    # force is exactly r times the distance (the Newton tolerance on 1e6 N), beyond
    # it the fully restrained value; without the device the rail stays restrained
    # everywhere (E A alpha dT throughout, no interaction). The elastic transition
    # (u0 = 2 mm) sits between
    x_dev = -200.0
    m = TrackBridgeInteraction(TrackBridge(
        (InteractionDeck(0.0, L_DECK, E_DECK * A_DECK, E_DECK * I_DECK, 0.0, ALPHA_DECK,
                         (DeckSupport(0.0, K_FIXED), DeckSupport(L_DECK, 0.0))),),
        E_RAIL * A_RAIL, ALPHA_RAIL, TrackResistance.uic_ballasted(),
        TrackResistance.uic_ballasted(), embankment_m=600.0, element_m=0.5,
        expansion_devices_m=(x_dev,)))
    dT = -40.0
    st = solve_stage(m, m.initial_state(), StageLoads(rail_dT_degC=dT))
    r = m.result(st)
    N_full = -E_RAIL * A_RAIL * ALPHA_RAIL * dT                # tension when cooled
    breathing = N_full / 20e3
    assert breathing == pytest.approx(77.3, abs=0.1)
    e = int(np.flatnonzero(m.mesh.rail_cut)[0])            # the cut element
    N = r.rail_force_N                                      # the rail's whole axial force
    assert N[e] == 0.0
    # distance of each element's middle from its side's free end; the free end's node
    # also holds half the device element's resistance, 0.25 m of it
    xl, xr = r.x_m[e], r.x_m[e + 1]
    dist = np.where(r.x_elem_m < xl, xl - r.x_elem_m, r.x_elem_m - xr)
    near = (r.x_elem_m < xl) | (r.x_elem_m > xr)
    near &= dist < 0.6 * breathing
    np.testing.assert_allclose(N[near], 20e3 * (dist[near] + 0.25), rtol=0, atol=1e-6 * N_full)
    # beyond the slipping zone the rest decays elastically as exp(-lambda s), lambda =
    # sqrt(k / EA) = 0.056 1/m: 220 m on (300 m from the device) it is 4e-6 of r / lambda
    far = (dist > 300.0) & (r.x_elem_m < -100.0)
    assert far.sum() > 100
    np.testing.assert_allclose(N[far], N_full, rtol=1e-5)
    plain = TrackBridgeInteraction(replace(m.tb, expansion_devices_m=()))
    r0 = plain.result(solve_stage(plain, plain.initial_state(), StageLoads(rail_dT_degC=dT)))
    np.testing.assert_allclose(r0.rail_force_N, N_full, rtol=1e-9)
    with pytest.raises(ValueError, match="outside the modelled track"):
        TrackBridgeInteraction(replace(m.tb, expansion_devices_m=(-5000.0,)))
