"""Hydraulic dampers inside the coupled step: against the linear stability analysis
(Maxwell internal states) and against the rotational dashpot they replace."""
import dataclasses
import math

import numpy as np
import pytest

from textbook_wheelset import textbook_table
from ttb_env.vehicle import COACHES, build_coach, train_of
from ttb_env.vehicle.stability import LinearStability

BOGIE_BAND = (2.0, 30.0)


@pytest.fixture(scope="module")
def bridge():
    from ttb_env.scenario import load
    from ttb_env.simulation import compile_bridge

    return compile_bridge(load("simply-supported-beam", ["event.type='none'"]))


def _run(bridge, p, table, V, y0, duration, dt=5e-4):
    """One coach on the approach track from a lateral offset ``y0`` of every wheelset:
    (t, front wheelset lateral, the coach's dofs over time)."""
    from ttb_env.solver import Excitation, build_model, initial_state, simulate

    rails = np.array([[0.0, 0.7175, 0.0], [0.0, -0.7175, 0.0]])
    model = build_model(train_of([build_coach(p)]), table, bridge.structure, bridge.sensors,
                        dt, rail_offsets=rails)
    st = initial_state(model, V, -(V * (duration + 2.0) + 100.0))
    v = model.veh
    st.q[v.ws_coach, v.ws_dofs[:, 0]] = y0
    res = simulate(model, Excitation(), st, int(round(duration / dt)))
    return res.time_s - res.time_s[0], res.wheelset_lateral[:, 0]


def test_maxwell_yaw_dampers_in_the_step_grow_and_decay_as_the_linear_analysis_says(bridge):
    # the case-A coach's Maxwell yaw dampers (series 4 MN/m, corner k/c = 3 rad/s: at
    # the 6 Hz bogie mode mostly the series spring) on the textbook wheelset: at 0.9 and
    # 1.1 times the linear critical speed the bogie mode of the nonlinear step decays and
    # grows at the eigenvalue's rate and frequency. 0.02 mm: the dampers' stroke rate
    # stays below the law's first knot (0.01 m/s), the creep far from saturation.
    # Rate 15 % (window peaks at the recording step; measured -2.22 against -2.15 and
    # +1.81 against +1.95 1/s), frequency 5 %.
    p = COACHES["case-a-motor"]
    table = textbook_table(0.15, 8.0)
    ls = LinearStability(build_coach(p), table)
    Vc = ls.critical_speed(np.linspace(10.0, 140.0, 40), band_hz=BOGIE_BAND)["critical_speed_m_s"]
    assert Vc is not None
    for factor in (0.9, 1.1):
        pt = ls.at(factor * Vc)
        i = pt.least_damped(BOGIE_BAND)
        assert "bogie" in pt.labels[i]
        t, y = _run(bridge, p, table, factor * Vc, 0.02e-3, 2.0)
        a1 = np.abs(y[(t > 0.5) & (t < 1.0)]).max()
        a2 = np.abs(y[(t > 1.5) & (t < 2.0)]).max()
        assert (a2 > a1) == (factor > 1.0)
        assert np.log(a2 / a1) == pytest.approx(pt.eigenvalues[i].real, rel=0.15)
        yy = y[t > 0.5]
        f = np.count_nonzero(np.diff(np.sign(yy)) != 0) / 2 / (t[-1] - 0.5)
        assert f == pytest.approx(pt.frequency_hz(i), rel=0.05)


def test_dashpot_dampers_act_as_the_rotational_dashpot_they_replace(bridge):
    # CRH3's linear yaw dampers made pure dashpots (infinite series stiffness): two per
    # bogie at +-a give the rotational damping 2 c a^2 of the yaw_damping they replace.
    # The dashpots' velocity is the step's trapezoidal one, the rotational dashpot's
    # Newmark's (gamma 0.6): they may differ by O((gamma - 1/2) w dt); measured 2.7e-5 of
    # the motion, while 10 % more rotational damping moves it by 4.6e-2, so 1e-3.
    p = COACHES["crh3-motor"]
    (d,) = p.dampers
    dash = dataclasses.replace(d, series_stiffness_N_m=math.inf)
    c_rot = d.per_bogie * d.low_velocity_slope_Ns_m * d.half_span_m**2
    assert c_rot == pytest.approx(2.0e6)
    table = textbook_table(0.3, 10.0)
    V = 100.0
    _, y_damp = _run(bridge, p.with_(dampers=(dash,)), table, V, 1e-3, 1.5)
    _, y_rot = _run(bridge, p.with_(dampers=(), yaw_damping=c_rot), table, V, 1e-3, 1.5)
    scale = np.abs(y_rot).max()
    assert np.abs(y_damp - y_rot).max() < 1e-3 * scale


def test_stiff_dashpot_dampers_converge_on_their_tangent(bridge):
    # CRH2's yaw and lateral damper laws as pure dashpots (2452.5 kN s/m up to the
    # blow-off): on the contact tangent alone the iteration on their rows is a fixed
    # point of spectral radius ~1.7 at dt = 1 ms, rescued only by damped updates and
    # re-linearisations (measured: 2.69 iterations a step, up to 29, 371
    # re-linearisations in 2 s); with the dampers' tangent at rest 1.08, up to 4, and 2
    from ttb_env.solver import Excitation, build_model, initial_state, simulate

    p = COACHES["crh2-motor"]
    p = p.with_(dampers=tuple(dataclasses.replace(d, series_stiffness_N_m=math.inf)
                              for d in p.dampers))
    rails = np.array([[0.0, 0.7175, 0.0], [0.0, -0.7175, 0.0]])
    model = build_model(train_of([build_coach(p)]), textbook_table(0.15, 8.0),
                        bridge.structure, bridge.sensors, 1e-3, rail_offsets=rails)
    V = 60.0
    st = initial_state(model, V, -(V * 4.0 + 100.0))
    st.q[model.veh.ws_coach, model.veh.ws_dofs[:, 0]] = 1e-3
    res = simulate(model, Excitation(), st, 2000)
    assert res.derailment is None and res.unconverged_steps == 0
    d = st.diagnostics
    assert d.mean_iterations < 1.5 and d.tangent_updates < 20 and d.halved_steps == 0
