"""``ttb_env/ShipImpactSpeedControl-v1``: conventions, seeding, the alert model, the
fast-forward, the margin cost, the surrogate fidelity and the v1 baselines.

The full fidelity runs one coach with a short lead time (a coupled run of ~1 km); the
surrogate fidelity needs no solver. The fast-forward's distribution test (20 seeds with
and without impact against the whole approach coupled) is in the slow suite."""
import math
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env

import ttb  # noqa: F401  (registers the v1 id)
from conftest import SLOW_REDUCED
from ttb.envs.ship_impact_alert import N_ALERT_OBS, SETTLE_S
from ttb.rl.baselines import SpeedHold, baseline

ID = "ttb_env/ShipImpactSpeedControl-v1"
# short lead times: the coupled part is what it is at the defaults, the approach shorter
QUICK = {"coaches": 1, "lead_s": [20.0, 30.0], "alert_after_s": [1.0, 2.0]}


def _make(**kw):
    return gym.make(ID, **{**QUICK, **kw})


@pytest.fixture(scope="module")
def sur_env():
    env = gym.make(ID, fidelity="surrogate")
    yield env
    env.close()


@pytest.mark.parametrize("fidelity", ["full", "surrogate"])
def test_gymnasium_and_sb3_checkers_pass(fidelity):
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    kw = {"coaches": 2} if fidelity == "surrogate" else {}
    env = _make(fidelity=fidelity, render_mode="rgb_array", **kw)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # the bundled surrogate says when it was built by another solver (until rebuilt)
        warnings.filterwarnings("ignore", message=".*was built with solver", category=UserWarning)
        gym_check_env(env.unwrapped, skip_render_check=False)
        sb3_check_env(env.unwrapped, warn=True)
    env.close()


def _episode(env, seed, policy=None, n=None):
    policy = policy or SpeedHold(1.0)
    obs, info = env.reset(seed=seed)
    out, k, done = [obs], 0, False
    while not done and (n is None or k < n):
        obs, r, term, trunc, info = env.step(policy(obs))
        out.append(np.append(obs, [r, info["cost"]]))
        k += 1
        done = term or trunc
    return info, np.concatenate(out)


def test_same_seed_same_episode(sur_env):
    a, b = _episode(sur_env, 11), _episode(sur_env, 11)
    assert a[0]["event"] == b[0]["event"]
    np.testing.assert_array_equal(a[1], b[1])
    assert sur_env.reset(seed=12)[1]["event"] != a[0]["event"]
    env = _make()
    i1, o1 = _episode(env, 5, n=40)
    i2, o2 = _episode(env, 5, n=40)
    np.testing.assert_array_equal(o1, o2)
    assert i1["event"] == i2["event"]
    env.close()


def test_bad_reset_options_are_refused_by_name(sur_env):
    cases = {"unknown_key": 1, "pier": 9, "lead_s": -5.0, "time_error_z": math.nan,
             "start_speed_kmh": 400.0, "impact_type": "tanker", "seed": -1}
    for key, value in cases.items():
        with pytest.raises(ValueError, match=key):
            sur_env.reset(seed=0, options={key: value})
    with pytest.raises(ValueError, match="impact_time_s is derived"):
        sur_env.reset(seed=0, options={"impact_time_s": 100.0})
    with pytest.raises(ValueError, match="undetected event is an impact"):
        sur_env.reset(seed=0, options={"detected": False, "impact": False})
    with pytest.raises(ValueError, match="approach_m"):
        gym.make(ID, approach_m=100.0)
    with pytest.raises(ValueError, match="fidelity"):
        gym.make(ID, fidelity="medium")
    with pytest.raises(ValueError, match="p_impact"):
        gym.make(ID, p_impact=1.5)


def test_sampling_follows_the_documented_model(sur_env):
    u = sur_env.unwrapped
    ev = [sur_env.reset(seed=s)[1]["event"] for s in range(400)]
    detected = np.array([e["detected"] for e in ev])
    impact = np.array([e["impact"] for e in ev])
    # 400 draws: 4 binomial std around the defaults
    assert abs((~detected).mean() - u.p_undetected) < 4 * math.sqrt(0.09 / 400)
    assert abs(impact[detected].mean() - u.p_impact) < 4 * math.sqrt(0.24 / detected.sum())
    assert impact[~detected].all()
    for e in ev:
        assert e["impact_time_s"] == pytest.approx(e["alert_time_s"] + e["lead_s"])
        assert e["start_head_x_m"] == pytest.approx(
            e["impact_head_x_m"] - u.line_speed_m_s * e["impact_time_s"])
        assert 60.0 <= e["lead_s"] <= 240.0 and 20.0 <= e["peak_force_MN"] <= 40.0
        assert e["alert_time_s"] <= e["clear_time_s"] <= e["impact_time_s"]
    # options recompute what follows from them
    e = sur_env.reset(seed=0, options={"lead_s": 100.0, "alert_time_s": 10.0})[1]["event"]
    assert e["impact_time_s"] == 110.0
    assert e["start_head_x_m"] == pytest.approx(e["impact_head_x_m"] - 110.0 * u.line_speed_m_s)


def test_alert_observation_shrinks_and_clears(sur_env):
    u = sur_env.unwrapped
    i = u.observation_space.shape[0] - N_ALERT_OBS
    opts = {"detected": True, "impact": False, "alert_time_s": 5.0, "lead_s": 100.0,
            "clear_fraction": 0.5, "time_error_z": 1.0}
    obs, _ = sur_env.reset(seed=3, options=opts)
    seen = []
    for _ in range(70):
        obs, *_ = sur_env.step([0.0])
        seen.append(obs[i:i + 7].copy())
    seen = np.array(seen)
    t = np.arange(1, 71) * u.control_interval_s
    active = (t >= 5.0) & (t < 55.0)
    np.testing.assert_array_equal(seen[:, 0] > 0.5, active)
    tti, sig = seen[active, 1] * 60.0, seen[active, 2] * 60.0
    tau = 105.0 - t[active]
    np.testing.assert_allclose(sig, u.time_sigma_frac * tau + u.time_sigma_min_s, rtol=1e-5)
    np.testing.assert_allclose(tti, tau + sig, rtol=1e-5)          # z = 1
    assert np.all(np.diff(sig) < 0)
    np.testing.assert_array_equal(seen[:, 6] > 0.5, t >= 55.0)      # the all-clear


def test_fast_forward_hands_over_settled_before_the_bridge():
    env = _make()
    u = env.unwrapped
    obs, info = env.reset(seed=2, options={"impact": False, "detected": True, "lead_s": 60.0})
    first, last = None, info                 # last: the state the coupled run starts from
    done = False
    while not done:
        obs, r, term, trunc, step_info = env.step([1.0])
        if step_info["coupled"] and first is None:
            first = last
        last, info = step_info, step_info
        done = term or trunc
    assert first is not None and info["cleared"]
    # the coupled run started with at least settle_s to go before the head could reach
    # the bridge (full traction, up to line speed), and not much more
    head = first["head_x_m"]
    assert head + u._farthest_m(first["speed_m_s"], SETTLE_S) < 0.0
    assert head + u._farthest_m(first["speed_m_s"], SETTLE_S + 3 * u.control_interval_s) >= 0.0
    env.close()


def test_settle_time_covers_the_slowest_vehicle_mode():
    """SETTLE_S is ln(10) over the slowest decay rate of the case-A coaches at line speed
    (LinearStability): a start transient is down to 10 % when the head can reach the
    bridge."""
    from ttb_env.contact import named_table
    from ttb_env.vehicle import COACHES, TRAINS, build_coach
    from ttb_env.vehicle.stability import LinearStability

    sigma = []
    for name in sorted(set(TRAINS["case-a-double-deck"].coaches)):
        p = COACHES[name]
        ev = LinearStability(build_coach(p), named_table("new", r0=p.wheel_radius),
                             amplitude_m=3e-3).at(150 / 3.6).eigenvalues
        sigma.append(float(np.min(-ev.real[np.abs(ev) > 1e-3])))
    assert min(sigma) > 0.0
    assert math.log(10.0) / min(sigma) <= SETTLE_S <= 1.1 * math.log(10.0) / min(sigma)


def test_margin_cost():
    env = _make()
    u = env.unwrapped
    lim_d, lim_u = u.derailment_limit, u.unloading_limit
    assert u._margin({"derailment_coefficient": 0.5 * lim_d, "unloading_ratio": 0.1}) == 0.0
    assert u._margin({"derailment_coefficient": 0.1, "unloading_ratio": 0.75 * lim_u}) == \
        pytest.approx(0.5)
    assert u._margin({"derailment_coefficient": lim_d, "unloading_ratio": 0.0}) == \
        pytest.approx(1.0)
    env.close()
    with pytest.raises(ValueError, match="cost"):
        gym.make(ID, cost="dense")


def test_surrogate_fidelity_cost_is_the_exceedance_probability_at_the_onset(sur_env):
    u = sur_env.unwrapped
    opts = {"impact": True, "detected": True, "impact_type": "bulb", "peak_force_MN": 38.0,
            "pier": 3, "impact_head_x_m": 240.0, "alert_time_s": 5.0, "lead_s": 60.0}
    obs, _ = sur_env.reset(seed=4, options=opts)
    costs, states = [], []
    done = False
    while not done:
        obs, r, term, trunc, info = sur_env.step([0.0])
        costs.append(info["cost"])
        states.append(info["time_s"])
        done = term or trunc
    costs = np.array(costs)
    k = int(np.argmax(costs > 0))
    assert np.count_nonzero(costs) == 1 and states[k] >= 65.0 > states[k] - 1.0
    assert 0.0 < costs[k] <= 1.0
    # no impact: no cost; and a train far before the bridge at the onset: none either
    sur_env.reset(seed=4, options={**opts, "impact": False})
    total, done = 0.0, False
    while not done:
        _, _, term, trunc, info = sur_env.step([0.0])
        total += info["cost"]
        done = term or trunc
    assert total == 0.0
    assert u.exceedance_probability(40.0, -2000.0, 0.0, u.event)[0] == 0.0


def test_surrogate_fidelity_is_fast(sur_env):
    import time

    obs, _ = sur_env.reset(seed=0)
    n, t0 = 0, time.perf_counter()
    while n < 3000:
        obs, r, term, trunc, info = sur_env.step([0.0])
        n += 1
        if term or trunc:
            obs, _ = sur_env.reset(seed=n)
    # a loose floor (the benchmark measures it): a coupled step is ~1000x slower
    assert n / (time.perf_counter() - t0) > 1000.0


def test_rule_stops_on_an_alert_and_goes_at_the_all_clear(sur_env):
    u = sur_env.unwrapped
    rule = baseline("rule", ID, sur_env)
    opts = {"detected": True, "impact": False, "alert_time_s": 5.0, "lead_s": 200.0,
            "clear_fraction": 0.6, "impact_head_x_m": 100.0}
    obs, _ = sur_env.reset(seed=1, options=opts)
    speeds, heads, times = [], [], []
    done = False
    while not done:
        obs, r, term, trunc, info = sur_env.step(rule(obs))
        speeds.append(info["speed_m_s"])
        heads.append(info["head_x_m"])
        times.append(info["time_s"])
        done = term or trunc
    speeds, heads, times = map(np.array, (speeds, heads, times))
    stopped = speeds < 1e-6
    assert stopped.any() and np.all(heads[stopped] < 0.0)
    assert times[stopped].max() <= 5.0 + 0.6 * 200.0 + u.control_interval_s
    assert info["cleared"] and info["delay_s"] > 30.0


def test_planner_holds_line_speed_when_the_window_misses_the_train(sur_env):
    planner = baseline("planner", ID, sur_env)
    # the impact predicted long after the train has cleared the bridge at line speed
    opts = {"detected": True, "impact": False, "alert_time_s": 2.0, "lead_s": 200.0,
            "impact_head_x_m": -4000.0, "start_head_x_m": -2000.0, "time_error_z": 0.0}
    obs, _ = sur_env.reset(seed=1, options=opts)
    done = False
    while not done:
        obs, r, term, trunc, info = sur_env.step(planner(obs))
        done = term or trunc
    assert info["cleared"] and info["delay_s"] < 3.0


@pytest.mark.slow
def test_fast_forward_keeps_the_on_bridge_maxima():
    """The on-bridge maxima with the fast-forward and with the whole approach coupled,
    seed by seed (the same irregularity, event and command), 20 seeds with an impact and
    20 without (4 each reduced): a paired t-test (no shift) and a two-sample
    Kolmogorov-Smirnov test (the same distribution), neither of which may reject at 5 %;
    the paired relative differences are printed."""
    from scipy.stats import ks_2samp, ttest_rel

    n = 4 if SLOW_REDUCED else 20
    kw = {"coaches": 2, "lead_s": [60.0, 60.0], "alert_after_s": [2.0, 2.0]}
    fast, full = gym.make(ID, **kw), gym.make(ID, settle_s=None, **kw)
    import time

    res = {True: ([], []), False: ([], [])}
    wall = {id(fast): [], id(full): []}
    for impact in (True, False):
        for seed in range(n):
            opts = {"impact": impact, "detected": True}
            for env, out in ((fast, res[impact][0]), (full, res[impact][1])):
                obs, info = env.reset(seed=seed, options=opts)
                done, t0 = False, time.perf_counter()
                while not done:
                    obs, r, term, trunc, info = env.step(SpeedHold(1.0)(obs))
                    done = term or trunc
                wall[id(env)].append(time.perf_counter() - t0)
                out.append([info["y_q_max"], info["dq_q0_max"]])
    print(f"\nwall per episode, median: fast-forward {np.median(wall[id(fast)]):.2f} s, whole "
          f"approach {np.median(wall[id(full)]):.2f} s")
    for impact, (a, b) in res.items():
        a, b = np.array(a), np.array(b)
        rel = np.abs(a - b) / np.maximum(b, 1e-3)
        print(f"impact={impact}: median |rel diff| Y/Q {np.median(rel[:, 0]):.4f} dQ/Q0 "
              f"{np.median(rel[:, 1]):.4f}, max {rel.max():.4f}; KS p "
              f"{ks_2samp(a[:, 0], b[:, 0]).pvalue:.3f} / {ks_2samp(a[:, 1], b[:, 1]).pvalue:.3f}"
              f"; means {a.mean(0).round(3)} vs {b.mean(0).round(3)}")
        # The handover is >= 15 s before the bridge: a 10 % residual of a car-body
        # transient moves a wheel-force maximum by a few percent at most, so the
        # fast-forward must neither shift the maxima (paired t-test) nor change their
        # distribution (KS), neither rejecting at 5 %. The paired differences
        # themselves are not the criterion: these maxima are 1-2 ms flange impacts on
        # rigid rails, which any change of the numerics moves by 5-20 % (docs/case-a.md),
        # and with 4 seeds their median is a machine's round-off (0.108 at the starting
        # commit of issue 20 on one machine, below 0.05 on CI's); at full size it was
        # 0.9-3.5 % (docs/envs.md)
        for j in range(2):
            assert ttest_rel(a[:, j], b[:, j]).pvalue > 0.05, (impact, j, rel[:, j])
            assert ks_2samp(a[:, j], b[:, j]).pvalue > 0.05


def test_the_excitation_holds_the_sampled_impact_and_only_it():
    env = _make()
    u = env.unwrapped
    env.reset(seed=0, options={"impact": False, "detected": True})
    assert u.excitation.impact is None            # not the scenario's own event either
    _, info = env.reset(seed=0, options={"impact": True, "pier": 2, "impact_type": "bulb"})
    imp = u.excitation.impact
    assert imp.pier == 2 and imp.trigger == "time"
    assert imp.onset_time_s == pytest.approx(info["event"]["impact_time_s"])
    env.close()


def test_a_long_control_interval_ends_at_the_clearing_point():
    """The last coupled step stops where the tail has cleared the bridge (the track
    sample ends 50 m further on: a 5 s step at line speed runs 208 m)."""
    env = _make(control_interval_s=5.0)
    u = env.unwrapped
    obs, info = env.reset(seed=3, options={"impact": False, "detected": True})
    done = False
    while not done:
        obs, r, term, trunc, info = env.step([1.0])
        done = term or trunc
    assert info["cleared"] and not info["derailed"]
    clear_x = u.bridge_length_m + u.clear_margin_m + u.train_length_m
    assert clear_x <= info["head_x_m"] < clear_x + 0.02 * u.line_speed_m_s
    env.close()
