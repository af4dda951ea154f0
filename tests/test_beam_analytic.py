"""Simply supported beam against closed forms: bending frequencies, static deflection,
and the moving-force dynamic amplification (Fryba's series)."""
import math

import numpy as np
import pytest

from rom import modal_analysis
from ttb_env.bridge import build_bridge
from ttb_env.scenario import load
from ttb_env.simulation import compile_bridge
from ttb_env.solver.bridge_only import simulate_bridge


def _beam_props(s):
    d = s.bridge.deck
    return s.bridge.length_m, d.E_Pa * d.I_vertical_m4, d.rho_kg_m3 * d.A_m2


def test_first_five_vertical_bending_frequencies(ss_beam):
    # 40 consistent Hermite elements: the discretisation error of mode 5 (8 elements per
    # half wave) is ~1e-5, so 0.5 % tests the element, the assembly and the eigen-solver.
    s = load("simply-supported-beam", ["bridge.deck.element_length_m=0.625"])
    fe = build_bridge(s.bridge)
    basis = modal_analysis(fe, n_modes=60)
    L, EI, m = _beam_props(s)
    fv = [f for f, d in zip(basis.frequencies_hz, basis.dominant) if d == "vertical"][:5]
    exact = [n**2 * math.pi / (2 * L**2) * math.sqrt(EI / m) for n in range(1, 6)]
    assert len(fv) == 5
    np.testing.assert_allclose(fv, exact, rtol=5e-3)
    # and the mesh has converged far beyond that
    np.testing.assert_allclose(fv, exact, rtol=2e-4)


def test_static_midspan_deflection(ss_beam):
    # Hermite elements are exact at the nodes for point loads: 1e-9 is round-off.
    fe = build_bridge(ss_beam.bridge)
    L, EI, _ = _beam_props(ss_beam)
    P = 1.0e5
    f = np.asarray(fe.point_matrix("deck", L / 2).T @ np.array([0, 0, -P, 0, 0, 0])).ravel()
    u = np.linalg.solve(fe.K.toarray(), f)
    w = (fe.point_matrix("deck", L / 2) @ u)[2]
    assert w == pytest.approx(-P * L**3 / (48 * EI), rel=1e-9)


def fryba_midspan(alpha: float, tau: np.ndarray, n_modes: int) -> np.ndarray:
    """Mid-span deflection of an undamped simply supported beam under a constant force
    crossing at speed parameter alpha = v/(2 f1 L), divided by the static FL^3/48EI;
    tau = v t / L. Modal series (Fryba 1972): each mode j responds as
    (1/j^4) [sin(j pi tau) - (alpha/j) sin(j^2 pi tau / alpha)] / (1 - alpha^2/j^2)."""
    w = np.zeros_like(tau)
    for j in range(1, n_modes + 1):
        r = alpha / j
        w += (math.sin(j * math.pi / 2) / j**4 * (np.sin(j * math.pi * tau)
              - r * np.sin(j**2 * math.pi * tau / alpha)) / (1 - r**2))
    return w * 96 / math.pi**4


def test_fryba_one_mode_maximum_is_1743():
    # checks the series written above against Fryba's tabulated one-mode value
    tau = np.linspace(0, 1, 200001)
    assert fryba_midspan(0.618, tau, 1).max() == pytest.approx(1.743, abs=5e-4)


@pytest.mark.parametrize("alpha", [0.2, 0.618, 0.9])
@pytest.mark.parametrize("solver", ["full", "reduced"])
def test_moving_force_amplification_vs_fryba(alpha, solver):
    base = load("simply-supported-beam")
    L, EI, m = _beam_props(base)
    f1 = math.pi / (2 * L**2) * math.sqrt(EI / m)
    v = alpha * 2 * f1 * L
    n_steps = 600
    # reduced: keep the vertical modes 1, 3, 5 (cutoff 130 Hz > 25 f1 = 120 Hz); mode 3
    # alone carries 1/81 = 1.2 % of the static mid-span deflection, more than the 1 %
    # tolerance, so the default 30 Hz cutoff would be a truncation error, not a solver one
    s = load("simply-supported-beam", [f"event.speed_kmh={v * 3.6}", f"solver.duration_s={L / v}",
                                       f"solver.dt_s={L / v / n_steps}", "solver.cutoff_hz=130",
                                       f"solver.kind='{solver}'"])
    cb = compile_bridge(s)
    res = simulate_bridge(cb.structure, cb.loads, cb.sensors, s.solver.dt_s, s.solver.duration_s)
    F = s.event.force_kN * 1e3
    daf_fe = np.abs(res.sensor("midspan")["disp"][:, 2]).max() / (F * L**3 / (48 * EI))
    tau = np.linspace(0, 1, 20001)
    daf_series = fryba_midspan(alpha, tau, 25).max()
    # 1 %: time discretisation (600 steps per crossing, average-acceleration period error
    # (w dt)^2/12 < 1e-4 for the modes that matter) and series truncation (25 terms) are
    # both far below it
    print(f"alpha={alpha} {solver}: DAF FE {daf_fe:.5f} series {daf_series:.5f}")
    assert daf_fe == pytest.approx(daf_series, rel=1e-2)
