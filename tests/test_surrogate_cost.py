"""The surrogate cost of the ship-impact environment: the probability formula, one value
at the onset, the solver's cost kept, and a train that differs from the campaign's
refused."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import norm

from surrogates import Parameter
from surrogates.models import GaussianProcess
from surrogates.surrogate import Surrogate
from ttb_env.envs.ship_impact import ShipImpactSpeedControlEnv
from ttb.rl.surrogate_cost import SurrogateCost

pytest.importorskip("torch")


@pytest.fixture(scope="module")
def sur():
    """dQ/Q0 = 0.02 F and Y/Q = 0.3, known exactly (no scatter)."""
    params = [Parameter("train.speed_kmh", 72, 216), Parameter("event.peak_force_MN", 5, 40),
              Parameter("event.type", levels=("barge", "bulb")),
              Parameter("contact.profile", levels=("new", "worn"))]
    outs = [{"name": "max_derailment_coefficient", "unit": "-", "limit": 1.2},
            {"name": "max_unloading_ratio", "unit": "-", "limit": 0.9}]
    s = Surrogate(params, outs, None, {"scenario_train": None})
    rng = np.random.default_rng(0)
    pts = [{"train.speed_kmh": rng.uniform(72, 216), "event.peak_force_MN": rng.uniform(5, 40),
            "event.type": rng.choice(["barge", "bulb"]), "contact.profile": rng.choice(["new", "worn"])}
           for _ in range(60)]
    X, _ = s.encode(pts)
    Y = np.column_stack([np.full(60, 0.3), [0.02 * p["event.peak_force_MN"] for p in pts]])
    s.estimator = GaussianProcess(n_restarts_optimizer=0).fit(X, Y)
    return s


@pytest.fixture(scope="module")
def env():
    return ShipImpactSpeedControlEnv(coaches=1, approach_m=20.0, piers=(1,), profiles=("new",),
                                     onset_head_x_m=(10.0, 10.0), peak_force_MN=(38.0, 40.0),
                                     unloading_limit=0.79)     # near 0.02 F: p about 1/2


def test_probability_is_the_gaussian_tail(env, sur):
    w = SurrogateCost(env, sur)
    ev = {"peak_force_MN": 40.0, "impact_type": "bulb", "profile": "new"}
    p, inr = w.probability(150.0, ev)
    pred = sur.predict([{"train.speed_kmh": 150.0, "event.peak_force_MN": 40.0,
                         "event.type": "bulb", "contact.profile": "new"}])
    safe = 1.0
    for name, lim in (("max_derailment_coefficient", env.derailment_limit),
                      ("max_unloading_ratio", env.unloading_limit)):
        safe *= norm.cdf((lim - pred[name]["mean"][0]) / pred[name]["std"][0])
    assert p == pytest.approx(1 - safe, rel=1e-12) and inr
    assert w.probability(150.0, {**ev, "peak_force_MN": 5.0})[0] < 1e-3
    assert not w.probability(300.0, ev)[1]                      # outside the speed range


@pytest.mark.parametrize("replace", [False, True])
def test_one_value_at_the_onset_beside_the_solver(env, sur, replace):
    w = SurrogateCost(env, sur, replace=replace)
    _, info = w.reset(seed=3)
    assert info["cost_surrogate"] == 0.0
    onset = w.unwrapped.event["onset_time_s"]
    values, seen = [], False
    while True:
        _, _, term, trunc, info = w.step(np.zeros(1, np.float32))
        values.append(info["cost_surrogate"])
        if "surrogate_applicable" in info:
            seen = True
            assert info["time_s"] >= onset and info["surrogate_in_range"] is True
        assert info["cost_source"] == ("surrogate" if replace else "solver")
        if replace:
            assert info["cost"] == info["cost_surrogate"] and "cost_solver" in info
        if term or trunc or info["time_s"] > onset + 1.0:
            break
    assert seen and sum(v > 0 for v in values) == 1


def test_a_train_unlike_the_campaigns_is_refused(env, sur):
    other = Surrogate(sur.parameters, sur.outputs, sur.estimator,
                      {"scenario_train": {"consist": "case-a-double-deck", "n_coaches": 8}})
    with pytest.raises(ValueError, match="8 coaches"):
        SurrogateCost(env, other)


def test_levels_the_surrogate_never_saw_are_refused(sur):
    env = ShipImpactSpeedControlEnv(coaches=1, approach_m=20.0, profiles=("new", "mbench"))
    with pytest.raises(ValueError, match="mbench"):
        SurrogateCost(env, sur)
