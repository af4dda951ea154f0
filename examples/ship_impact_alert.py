"""A vessel-collision alert and the train's speed: ``ttb_env/ShipImpactSpeedControl-v1``.

    python examples/ship_impact_alert.py

1. On the surrogate fidelity (no coupled solver, thousands of steps per second): the
   baselines and the bundled PPO-Lagrangian policy on the exposed configuration of
   docs/envs.md, 200 seeded episodes each.
2. On the full physics: one episode of the bundled policy with an impact, step by step
   (the fast-forward, then the coupled run from 15.0 s before the bridge).
"""
import gymnasium as gym

import ttb  # noqa: F401  (registers the v1 id)
from ttb.rl import run_episodes, summarise
from ttb.rl.baselines import baseline
from ttb.rl.cli import load_policy, policy_metadata

ID = "ttb_env/ShipImpactSpeedControl-v1"
NAME = "ship-impact-v1-exposed"
trained = policy_metadata(NAME)["env_kwargs"]          # the exposed configuration, 5 s steps
exposed = {k: v for k, v in trained.items() if k not in ("fidelity", "control_interval_s",
                                                        "observe_monitoring")}

for name in ("constant", "rule", "planner", NAME):
    kw = dict(trained) if name == NAME else {**exposed, "fidelity": "surrogate"}
    env = gym.make(ID, **kw)
    policy = (load_policy(NAME, env, ID, kw) if name == NAME else baseline(name, ID, env))
    res = summarise(run_episodes(lambda: gym.make(ID, **kw), policy, range(200), progress=False))
    print(f"{name:>24}: exceedance {res['exceedance_rate']:.3f}, delay mean "
          f"{res['mean_delay_s']:.1f} s (surrogate fidelity)")

kw = {k: v for k, v in trained.items() if k != "fidelity"}
env = gym.make(ID, **kw)
policy = load_policy(NAME, env, ID, kw)
obs, info = env.reset(seed=3, options={"impact": True, "detected": True, "lead_s": 90.0})
print("event:", {k: info["event"][k] for k in ("impact_type", "peak_force_MN", "pier",
                                              "impact_time_s", "lead_s")})
done = False
while not done:
    obs, reward, terminated, truncated, info = env.step(policy(obs))
    done = terminated or truncated
    print(f"t {info['time_s']:6.1f} s  head {info['head_x_m']:8.1f} m  "
          f"{3.6 * info['speed_m_s']:6.1f} km/h  coupled {info['coupled']!s:5}  "
          f"Y/Q {info['y_q_max']:.2f}  dQ/Q0 {info['dq_q0_max']:.2f}")
print("exceeded:", info["exceeded"], " delay:", round(info["delay_s"], 1), "s")
