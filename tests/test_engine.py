"""The engine's contracts: a built model pickles to worker processes and gives the same
result there; a new excitation needs no model rebuild; the same seed gives the same
result; the equilibrium start holds anywhere on the approach."""
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from ttb_env.scenario import load
from ttb_env.simulation import build_train_model, excitation_for, run
from ttb_env.solver import initial_state, simulate

CASE = ["event.type='barge'", "event.peak_force_MN=40", "train.n_coaches=1",
        "event.trigger='time'", "event.start_time_s=0.3"]
X_DECK = 170.0                      # the head over the first span: the impact reaches it


def _crossing(model, ex, n=600):
    st = initial_state(model, 150 / 3.6, X_DECK)
    res = simulate(model, ex, st, n)
    return res.Q, res.Y, st.q.copy()


@pytest.fixture(scope="module")
def case():
    s = load("sea-bridge-ship-impact", CASE)
    _, model = build_train_model(s)
    return s, model, excitation_for(s, model)


def test_a_built_model_runs_the_same_in_a_worker_process(case):
    _, model, ex = case
    here = _crossing(model, ex)
    with ProcessPoolExecutor(max_workers=1) as pool:
        there = pool.submit(_crossing, model, ex).result()
    for a, b in zip(here, there):
        np.testing.assert_array_equal(a, b)


def test_the_same_seed_gives_the_same_run_and_another_seed_another():
    a = run("sea-bridge-ship-impact", CASE + ["track.irregularity='fra5'", "seed=3"])
    b = run("sea-bridge-ship-impact", CASE + ["track.irregularity='fra5'", "seed=3"])
    c = run("sea-bridge-ship-impact", CASE + ["track.irregularity='fra5'", "seed=4"])
    key = "max_derailment_coefficient"
    assert a["train"][key] == b["train"][key]
    assert a["train"][key] != c["train"][key]
    assert a["startup_s"] > 0 and a["wall_time_s"] > 0 and a["simulated_time_s"] == pytest.approx(
        b["simulated_time_s"])


def test_a_new_excitation_changes_force_and_onset_without_a_rebuild(case):
    from dataclasses import replace

    from ttb_env.events.impact import default_impact
    s, model, ex = case
    weak = replace(ex, impact=replace(ex.impact, force=default_impact("barge", 10e6), onset_time_s=0.2))
    st = initial_state(model, 150 / 3.6, X_DECK)
    strong_run = simulate(model, ex, initial_state(model, 150 / 3.6, X_DECK), 800)
    weak_run = simulate(model, weak, st, 800)
    # the impact starts when the excitation says and scales with its peak
    first = lambda r: r.time_s[np.flatnonzero(r.impact_N > 0)[0]]  # noqa: E731
    assert first(weak_run) == pytest.approx(0.2 + 1e-3, abs=1.1e-3)
    assert first(strong_run) == pytest.approx(0.3 + 1e-3, abs=1.1e-3)
    assert weak_run.impact_N.max() == pytest.approx(10e6, rel=1e-6)
    assert strong_run.impact_N.max() == pytest.approx(40e6, rel=1e-6)


@pytest.mark.parametrize("x0", [-300.0, -47.3, -35.0])
def test_equilibrium_start_anywhere_keeps_static_loads_on_rigid_level_track(x0):
    # no irregularity, no event: a train started anywhere on the approach stays in its
    # rolling equilibrium (the coach is 26.4 m long: every wheel off the deck): forces
    # constant to round-off, Q = Q0 but for the spin-creep share (6e-5 on the 1:20 pair
    # `new`, whose contact angle it scales with)
    s = load("sea-bridge-ship-impact", ["event.type='none'", "train.n_coaches=1",
                                        "track.irregularity='none'", "contact.profile='new'"])
    _, model = build_train_model(s)
    ex = excitation_for(s, model)
    res = simulate(model, ex, initial_state(model, 150 / 3.6, x0), 100)
    assert np.ptp(res.Q, axis=0).max() < 1e-9 * model.Q0.max()
    assert np.ptp(res.Y, axis=0).max() < 1e-9 * model.Q0.max()
    assert np.abs(res.Q / model.Q0[None, :, None] - 1).max() < 1e-4


@pytest.mark.parametrize("x0", [-300.0, -120.0])
def test_the_irregularity_fades_in_from_where_the_run_starts(x0):
    # the sample is drawn for the run's start, so a train started 100 m or more before
    # the compiled one starts on level track too (it used to meet the full irregularity
    # at once: 924 kN lateral and wheel lift); over the first 0.1 s (4 m of a 20 m
    # fade-in) the forces stay near the static ones
    s = load("sea-bridge-ship-impact", ["event.type='none'", "train.n_coaches=1"])
    _, model = build_train_model(s)
    ex = excitation_for(s, model, start_x_m=x0)
    res = simulate(model, ex, initial_state(model, 150 / 3.6, x0), 100)
    assert np.abs(res.Q / model.Q0[None, :, None] - 1).max() < 0.05
    assert np.abs(res.Y).max() < 0.1 * model.Q0.max()


def _one_coach(extra=()):
    s = load("sea-bridge-ship-impact", ["train.n_coaches=1", "track.irregularity='none'",
                                        *extra])
    _, model = build_train_model(s)
    return s, model, excitation_for(s, model)


def test_constant_braking_transfers_load_as_the_hand_calculation():
    # 1 m/s^2 of braking from 30 m/s on rigid level track, 4 s: once the suspension has
    # settled the wheel loads follow from statics (the car body pivots on its bogies,
    # each bogie on its axles): per bogie dR = -a m_c (h_c - h_s) / (2 l_c) from the car
    # body; within a bogie the moment -a [m_c/2 h_s + m_b h_b + 2 m_w r0 + 2 I_w/r0] of
    # the longitudinal forces at their heights and of the wheelsets' spin inertia. The
    # bodies of the 35-dof coach have no longitudinal dof, so the bogie cannot translate
    # and its longitudinal primary springs (k_px at h_b - r0 below the frame's centre)
    # resist its pitch beside the vertical ones: the axles take the share
    # f = k_pz l_t^2 / (k_pz l_t^2 + k_px (h_b - r0)^2) of that moment (0.83 here; a real
    # bogie translates and relieves those springs)
    s, model, ex = _one_coach(["event.type='none'"])
    coach = model.train.coaches[0]
    p = coach.params
    a = -1.0
    st = initial_state(model, 30.0, -300.0)
    from ttb_env.solver import Records, step
    rec = Records.empty(model, 4000)
    step(model, ex, st, 4000, accel=a, records=rec)
    Q = rec.Q[-200:].mean(axis=0).sum(axis=1)              # axle loads, last 0.2 s
    Q0 = 2 * model.Q0
    lc, lt, r0 = p.half_bogie_distance, p.half_wheelbase, p.wheel_radius
    dR = -a * p.m_c * (p.h_c - p.h_s) / (2 * lc)
    kz, kx = p.k_p[2], p.k_p[0]
    f = kz * lt**2 / (kz * lt**2 + kx * (p.h_b - r0) ** 2)
    dP = -a * f * (p.m_c / 2 * p.h_s + p.m_b * p.h_b + 2 * p.m_w * r0 + 2 * p.I_w[1] / r0) / lt
    want = np.array([dR + dP, dR - dP, -dR + dP, -dR - dP]) / 2
    got = Q - Q0
    # 1.5 %: the secondary longitudinal springs (at h_s) couple car-body and bogie pitch,
    # which the two-level statics leave out (measured 0.7 % here); the pitch rotations
    # (1e-3 rad) change the lever arms by less, and the settling transient is below
    # 0.1 % after 3.8 s
    np.testing.assert_allclose(got, want, rtol=0.015)
    # the rails supply the braking force of the coach's mass through longitudinal creep
    # (the brake torques also cover the wheelsets' spin inertia)
    m_coach = p.m_c + 2 * p.m_b + 4 * p.m_w
    assert st.arrays.long_force.sum() == pytest.approx(m_coach * a, rel=0.01)
    assert st.V == pytest.approx(30.0 - 4.0, rel=1e-9)


def test_a_train_braked_to_a_stop_on_the_deck_keeps_adhesion_under_an_impact():
    # stopped on the deck while the 40 MN barge hits pier 3: the wheels keep adhesion
    # (regularised creep below v_min), so the lateral forces stay those of carrying the
    # coach with the swaying deck, bounded by friction on the tread: |Y| < (mu + 0.1) Q
    # (0.1: the contact angle's share; measured max |Y|/Q 0.24). Without adhesion the
    # wheelsets slid to their flanges (|Y| = 53 kN, twice the rolling value). Known
    # limit: the stiff regularised law makes ~30 of the standing steps under the
    # impact end above the coupling tolerance (largest residual ~200 N, 0.3 % of Q0),
    # which the run reports in its diagnostics
    from ttb_env.solver import Records, step
    s, model, ex = _one_coach(["event.type='barge'", "event.peak_force_MN=40",
                               "event.trigger='time'", "event.start_time_s=6.0"])
    st = initial_state(model, 10.0, 170.0)
    rec = Records.empty(model, 9000)
    step(model, ex, st, 9000, accel=-2.0, records=rec)      # stops after 5 s, impact at 6 s
    assert st.V == 0.0
    standing = rec.tsv[:, 2] == 0.0
    assert standing.sum() > 3500
    Y, Q = np.abs(rec.Y[standing]), rec.Q[standing]
    assert rec.impact_N[standing].max() > 30e6
    assert (Y <= (s.contact.friction + 0.1) * Q).all()


def test_a_restored_state_steps_exactly_as_the_original_even_with_kept_tangents(case):
    # on the deck under the impact the coaches re-linearise their contact and keep the
    # tangents from step to step; those live in the State, so rewinding (and stepping
    # another state on the same model in between) changes nothing
    from ttb_env.solver import Records, step
    _, model, ex = case
    st = initial_state(model, 150 / 3.6, X_DECK)
    step(model, ex, st, 400)
    snap = st.copy()
    first = Records.empty(model, 300)
    step(model, ex, st, 300, records=first)
    assert st.diagnostics.tangent_updates > snap.diagnostics.tangent_updates
    other = initial_state(model, 100 / 3.6, -50.0)
    step(model, ex, other, 200)                      # another branch on the same model
    st.restore(snap)
    again = Records.empty(model, 300)
    step(model, ex, st, 300, records=again)
    np.testing.assert_array_equal(first.Q, again.Q)
    np.testing.assert_array_equal(first.Y, again.Y)


def test_bad_engine_input_is_refused_with_its_name_and_range(case):
    from ttb_env.solver import step
    _, model, ex = case
    with pytest.raises(ValueError, match=r"speed_m_s = -1.0: must be finite and >= 0"):
        initial_state(model, -1.0, -10.0)
    st = initial_state(model, 40.0, -10.0)
    with pytest.raises(ValueError, match=r"accel = nan: must be finite"):
        step(model, ex, st, 1, accel=float("nan"))
    with pytest.raises(ValueError, match=r"n = -2: must be >= 0"):
        step(model, ex, st, -2)
    with pytest.raises(ValueError, match=r"n_steps = 0: must be >= 1"):
        simulate(model, ex, st, 0)
    with pytest.raises(ValueError, match="'dt' is not a solver setting"):
        model.with_solver(dt=1e-4)
