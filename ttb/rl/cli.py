"""``ttb env info`` and ``ttb rl train|evaluate``: the environments from the command line.

Policies are stored as a directory: ``policy.pt`` (the SB3 policy's ``state_dict``,
read back with ``torch.load(..., weights_only=True)``: no pickle) and ``metadata.json``
(algorithm, environment id and arguments, steps done, the Lagrange multiplier, package
version). Training rewrites ``OUT/latest`` every ``--checkpoint-steps`` (a new
directory renamed over the old, so a crash leaves one whole) and resumes from it
(the optimiser's moments restart; the environments are reseeded from ``--seed`` plus
the steps done).
"""
from __future__ import annotations

import inspect
import json
import time
from pathlib import Path

import numpy as np

from ttb_env import __version__
from ttb_env.checks import warn_solver_version
from ttb_env.solver import SOLVER_VERSION
from ttb_env.cli_options import input_file, nonnegative_int, output_dir, positive_int

from ..envs import ENTRY_POINTS, ENV_IDS

#: evaluation seeds start here; training episodes use seeds below it
EVAL_SEED_BASE = 1_000_000


def env_parameters(env_id: str) -> list[str]:
    """The keyword arguments environment ``env_id`` takes (its class and its bases)."""
    import importlib
    import inspect

    _check_id(env_id)
    module, name = ENTRY_POINTS[env_id].split(":")
    cls = getattr(importlib.import_module(module), name)
    out = set()
    for c in cls.__mro__:
        init = c.__dict__.get("__init__")
        if init is None or not c.__module__.startswith(("ttb_env.", "ttb.")):
            continue
        out |= {p.name for p in inspect.signature(init).parameters.values()
                if p.name != "self" and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}
    return sorted(out)


def _env_kwargs(args) -> dict:
    """The environment arguments of ``--coaches``, ``--set`` and ``--env-arg``; an
    argument the environment does not take is refused with the ones it does (their
    values are checked by the environment itself, naming the argument)."""
    kw = {}
    if getattr(args, "coaches", None) is not None:
        kw["coaches"] = int(args.coaches)
    if getattr(args, "set", None):
        kw["overrides"] = list(args.set)
    for item in getattr(args, "env_arg", None) or []:
        key, _, val = item.partition("=")
        if not key or not _:
            raise ValueError(f"--env-arg {item!r}: expected key=value (value as JSON)")
        try:
            kw[key] = json.loads(val)
        except json.JSONDecodeError:
            kw[key] = val
    env_id = getattr(args, "id", None)
    if env_id is not None:
        allowed = env_parameters(env_id)
        for key in kw:
            if key not in allowed:
                raise ValueError(f"--env-arg {key}: not an argument of {env_id}; it takes "
                                 f"{', '.join(a for a in allowed if a not in ('coaches', 'overrides'))}"
                                 " (and --coaches, --set)")
    return kw


def _check_id(env_id: str) -> None:
    if env_id not in ENV_IDS:
        raise ValueError(f"environment {env_id!r}: must be one of {', '.join(ENV_IDS)}")


def make_env(env_id: str, **kwargs):
    import gymnasium as gym

    _check_id(env_id)
    return gym.make(env_id, **kwargs)


# ------------------------------------------------------------------ env info
def cmd_env_info(args) -> int:
    _check_id(args.id)
    env = make_env(args.id, **_env_kwargs(args))
    u = env.unwrapped
    sig = inspect.signature(type(u).__init__)
    base = inspect.signature(type(u).__mro__[1].__init__)
    defaults = {k: p.default for s in (base, sig) for k, p in s.parameters.items()
                if p.default is not inspect.Parameter.empty}
    defaults.update(getattr(type(u), "DEFAULTS", {}))       # a subclass's own values
    for key in getattr(type(u), "REFUSED", ()):
        defaults.pop(key, None)
    info = {"id": args.id, "entry_point": f"{type(u).__module__}:{type(u).__name__}",
            "action_space": str(env.action_space), "observation_space": str(env.observation_space),
            "observation_size": int(env.observation_space.shape[0]),
            "control_interval_s": u.control_interval_s, "line_speed_kmh": u.line_speed_m_s * 3.6,
            "bridge_length_m": u.bridge_length_m, "train_length_m": u.train_length_m,
            "coaches": u.model.n_coaches, "max_episode_s": u.max_episode_s,
            "derailment_limit": u.derailment_limit, "unloading_limit": u.unloading_limit,
            "defaults": {k: (list(v) if isinstance(v, tuple) else v) for k, v in defaults.items()
                         if isinstance(v, (int, float, str, bool, tuple, type(None)))}}
    env.close()
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    for k, v in info.items():
        if k != "defaults":
            print(f"{k:>20}: {v}")
    print("            defaults:")
    for k, v in info["defaults"].items():
        print(f"{'':>22}{k} = {v!r}")
    return 0


# ------------------------------------------------------------------ policies on disk
def save_policy(model, out: Path, meta: dict) -> None:
    """``policy.pt`` and ``metadata.json`` as the directory ``out``: written into a new
    directory that then replaces ``out`` (the old one is kept as ``out.old`` until the
    new one is in place, and read by :func:`_latest` if a crash came in between)."""
    import shutil

    import torch

    tmp, old = out.with_name(out.name + ".tmp"), out.with_name(out.name + ".old")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    torch.save(model.policy.state_dict(), tmp / "policy.pt")
    meta = dict(meta, num_timesteps=int(model.num_timesteps), package_version=__version__,
                solver_version=SOLVER_VERSION,
                saved_unix=time.time())
    if hasattr(model, "lagrangian_multiplier"):
        meta["lagrangian_multiplier"] = float(model.lagrangian_multiplier)
    (tmp / "metadata.json").write_text(json.dumps(meta, indent=2))
    shutil.rmtree(old, ignore_errors=True)
    if out.exists():
        out.rename(old)
    tmp.rename(out)
    shutil.rmtree(old, ignore_errors=True)


def _latest(out: Path) -> Path | None:
    """The checkpoint directory to resume from (``latest``, or ``latest.old`` left by a
    crash while saving), or None."""
    for d in (out / "latest", out / "latest.old"):
        if (d / "metadata.json").exists() and (d / "policy.pt").exists():
            return d
    return None


#: environment arguments a stored policy may be evaluated with other values of: a policy
#: trained on the surrogate fidelity is evaluated on the full physics
EVALUATION_FREE = ("fidelity",)


def _same_env(meta: dict, env_id: str, kw: dict, what: str, free: tuple = ()) -> None:
    """Refuse a policy made for another environment or other environment arguments
    (``free``: arguments that may differ)."""
    if meta["env_id"] != env_id:
        raise ValueError(f"{what}: made for {meta['env_id']}, not {env_id}")
    old = meta.get("env_kwargs", {})
    for key in sorted((set(old) | set(kw)) - set(free)):
        if old.get(key) != kw.get(key):
            raise ValueError(f"{what}: environment argument {key} = {kw.get(key)!r} here but "
                             f"{old.get(key)!r} when it was trained")


def _new_model(algo: str, env, seed: int, meta: dict):
    from stable_baselines3 import PPO

    from .ppo_lagrangian import PPOLagrangian

    common = dict(n_steps=meta.get("n_steps", 512), batch_size=meta.get("batch_size", 64),
                  gamma=meta.get("gamma", 0.99), ent_coef=meta.get("ent_coef", 0.0), seed=seed,
                  verbose=0, device="cpu")
    if algo == "ppo":
        return PPO("MlpPolicy", env, **common)
    if algo == "ppo-lag":
        return PPOLagrangian("MlpPolicy", env, cost_limit=meta.get("cost_limit", 0.0),
                             lagrangian_lr=meta.get("lagrangian_lr", 0.05),
                             lagrangian_init=meta.get("lagrangian_multiplier", 0.0), **common)
    raise ValueError(f"--algo {algo!r}: must be 'ppo' or 'ppo-lag'")


def resolve_policy(policy: str | Path) -> Path:
    """A bundled policy's folder (``ttb_env/policies``) by name, or the path."""
    from ttb_env.policies import resolve

    return resolve(str(policy))


def policy_metadata(policy: str | Path) -> dict:
    """The ``metadata.json`` of a stored policy (a folder or a bundled name)."""
    path = resolve_policy(policy)
    if not (path / "metadata.json").exists() or not (path / "policy.pt").exists():
        from ttb_env.policies import bundled

        raise ValueError(f"policy {str(policy)!r}: no policy.pt and metadata.json there (not "
                         f"a bundled name either: {', '.join(sorted(bundled())) or 'none'})")
    return json.loads((path / "metadata.json").read_text())


def load_policy(path: str | Path, env, env_id: str | None = None, kw: dict | None = None):
    """A stored policy as a callable ``obs -> action`` (deterministic); with ``env_id``
    and ``kw`` it must have been trained on that environment with those arguments."""
    import torch

    meta = policy_metadata(path)
    path = resolve_policy(path)
    if env_id is not None:
        _same_env(meta, env_id, kw or {}, f"policy {path}", EVALUATION_FREE)
    model = _new_model(meta["algo"], env, 0, meta)
    model.policy.load_state_dict(torch.load(path / "policy.pt", weights_only=True))

    def act(obs):
        return model.predict(obs, deterministic=True)[0]

    warn_solver_version(f"policy {path}", meta.get("solver_version"),
                        meta.get("trained_by", "'ttb rl train'"))
    act.metadata = meta
    return act


# ------------------------------------------------------------------ train
def cmd_rl_train(args) -> int:
    import torch
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    _check_id(args.id)
    torch.set_num_threads(1)
    kw = _env_kwargs(args)
    if not 0.0 < args.gamma <= 1.0:
        raise ValueError(f"--gamma = {args.gamma}: must be in (0, 1]")
    if not args.ent_coef >= 0.0:
        raise ValueError(f"--ent-coef = {args.ent_coef}: must be >= 0")
    out = Path(args.out)
    last = out / "latest"
    meta = {"algo": args.algo, "env_id": args.id, "env_kwargs": kw, "seed": args.seed,
            "n_steps": args.n_steps, "batch_size": args.batch_size, "gamma": args.gamma,
            "ent_coef": args.ent_coef,
            "cost_limit": args.cost_limit, "lagrangian_lr": args.lagrangian_lr,
            "lagrangian_multiplier": args.lagrangian_init}
    done = 0
    src = _latest(out)
    if src is not None:
        old = json.loads((src / "metadata.json").read_text())
        if old["algo"] != args.algo:
            raise ValueError(f"--out {out}: holds a {old['algo']} run; use another directory")
        _same_env(old, args.id, kw, f"--out {out}")
        done = int(old["num_timesteps"])
        meta["lagrangian_multiplier"] = old.get("lagrangian_multiplier", 0.0)
    vec_cls = SubprocVecEnv if args.n_envs > 1 else DummyVecEnv
    venv = make_vec_env(lambda: make_env(args.id, **kw), n_envs=args.n_envs,
                        seed=args.seed + done, vec_env_cls=vec_cls)
    # SB3 seeds the environments again from the model's seed: the resumed part gets new ones
    model = _new_model(args.algo, venv, args.seed + done, meta)
    if done:
        model.policy.load_state_dict(torch.load(src / "policy.pt", weights_only=True))
        model.num_timesteps = done

    class Progress(BaseCallback):
        def __init__(self):
            super().__init__()
            from ttb_env.progress import Counter

            self.bar = Counter(args.steps, f"{args.algo} {args.id}", "step",
                               enabled=not args.quiet, initial=done)
            self.next_ckpt = done + args.checkpoint_steps

        def _on_step(self) -> bool:
            self.bar.update(self.training_env.num_envs)
            if self.num_timesteps >= self.next_ckpt:
                save_policy(self.model, last, meta)
                self.next_ckpt += args.checkpoint_steps
            return True

        def _on_training_end(self) -> None:
            self.bar.close()

    t0 = time.perf_counter()
    remaining = max(args.steps - done, 0)
    if remaining:
        model.learn(remaining, callback=Progress(), reset_num_timesteps=False)
    save_policy(model, last, meta)
    venv.close()
    wall = time.perf_counter() - t0
    res = {"out": str(last), "num_timesteps": int(model.num_timesteps), "wall_s": wall,
           "steps_per_s": remaining / wall if wall > 0 and remaining else None}
    if hasattr(model, "lagrangian_multiplier"):
        res["lagrangian_multiplier"] = float(model.lagrangian_multiplier)
    print(json.dumps(res, indent=2) if args.json else
          f"trained {res['num_timesteps']} steps in {wall:.0f} s -> {last}")
    return 0


# ------------------------------------------------------------------ evaluate
def _seeds(args) -> list[int]:
    if args.seed_file:
        text = Path(args.seed_file).read_text()
        try:
            seeds = json.loads(text)
        except json.JSONDecodeError:
            seeds = [int(x) for x in text.split()]
        seeds = [int(s) for s in seeds][: args.episodes]
        if len(seeds) < args.episodes:
            raise ValueError(f"--seed-file {args.seed_file}: {len(seeds)} seeds for "
                             f"--episodes {args.episodes}")
        return seeds
    return list(range(EVAL_SEED_BASE, EVAL_SEED_BASE + args.episodes))


def cmd_rl_evaluate(args) -> int:
    from .baselines import baseline
    from .evaluation import run_episodes, summarise

    _check_id(args.id)
    if args.episodes < 1:
        raise ValueError(f"--episodes = {args.episodes}: must be >= 1")
    kw = _env_kwargs(args)
    named = args.policy in ("constant", "rule", "planner") or args.policy.startswith("hold:")
    if not named:
        # a stored policy runs on the arguments it was trained with, unless given here
        # (the fidelity excepted: the default, full physics, unless given)
        trained = policy_metadata(args.policy).get("env_kwargs", {})
        kw = {**{k: v for k, v in trained.items() if k not in EVALUATION_FREE}, **kw}
    probe = make_env(args.id, **kw)
    if named:
        policy = baseline(args.policy, args.id, probe)
    else:
        policy = load_policy(args.policy, probe, args.id, kw)
    probe.close()
    seeds = _seeds(args)
    eps = run_episodes(lambda: make_env(args.id, **kw), policy, seeds, progress=not args.quiet)
    res = {"id": args.id, "policy": args.policy, "env_kwargs": kw, "n_seeds": len(seeds),
           "first_seeds": seeds[:3], **summarise(eps)}
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "evaluation.json").write_text(json.dumps({**res, "episodes_detail": eps}, indent=2))
        _plot(eps, res, out / "evaluation.png")
    if args.json:
        print(json.dumps(res, indent=2))
    else:
        lo, hi = res["exceedance_ci95"]
        print(f"{args.policy} on {args.id}: {res['episodes']} episodes, exceedance "
              f"{res['exceedance_rate']:.3f} [{lo:.3f}, {hi:.3f}], delay mean "
              f"{res['mean_delay_s']:.1f} s p95 {res['p95_delay_s']:.1f} s, Y/Q max mean {res['y_q_max']['mean']:.3f} "
              f"p95 {res['y_q_max']['p95']:.3f}, dQ/Q0 max mean {res['dq_q0_max']['mean']:.3f} "
              f"p95 {res['dq_q0_max']['p95']:.3f}")
    return 0


def _plot(eps: list[dict], res: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    d = np.array([e["delay_s"] for e in eps])
    for k, (key, lab) in enumerate((("y_q_max", "max Y/Q"), ("dq_q0_max", "max dQ/Q0"))):
        v = np.array([e[key] for e in eps])
        exc = np.array([e["exceeded"] for e in eps])
        ax[k].scatter(d[~exc], v[~exc], s=10, label="within limits")
        ax[k].scatter(d[exc], v[exc], s=10, color="tab:red", label="exceeded")
        ax[k].set_xlabel("delay (s)")
        ax[k].set_ylabel(lab)
    ax[0].legend(fontsize=7)
    fig.suptitle(f"{res['policy']}: exceedance {res['exceedance_rate']:.3f}, "
                 f"mean delay {res['mean_delay_s']:.1f} s ({res['episodes']} episodes)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ------------------------------------------------------------------ parsers
def _env_args(p) -> None:
    p.add_argument("id", help=f"environment id ({', '.join(ENV_IDS)})")
    p.add_argument("--coaches", type=positive_int, help="train length in coaches (default: the env's)")
    p.add_argument("--set", action="append", metavar="KEY=VALUE", help="scenario override")
    p.add_argument("--env-arg", action="append", metavar="KEY=VALUE",
                   help="environment argument (value as JSON, e.g. approach_m=300)")


def add_parsers(sub) -> None:
    """``env`` and ``rl`` command groups of ``ttb``."""
    e = sub.add_parser("env", help="the Gymnasium environments",
                       description="Information on the speed-control environments.")
    esub = e.add_subparsers(dest="env_command", required=True)
    i = esub.add_parser("info", help="spaces and defaults of an environment",
                        description="Build the environment and print its action and "
                                    "observation spaces, line speed, limits and defaults.")
    _env_args(i)
    i.add_argument("--json", action="store_true", help="machine-readable output")
    i.set_defaults(func=cmd_env_info)

    r = sub.add_parser("rl", help="train and evaluate speed-control policies",
                       description="PPO / PPO-Lagrangian training and seeded evaluation.")
    rsub = r.add_subparsers(dest="rl_command", required=True)
    t = rsub.add_parser("train", help="train a policy (resumable)",
                        description="Train PPO or PPO-Lagrangian (dual ascent on the episode "
                                    "cost) on Stable-Baselines3; checkpoints in OUT/latest.")
    _env_args(t)
    t.add_argument("--algo", choices=("ppo", "ppo-lag"), default="ppo-lag")
    t.add_argument("--steps", type=positive_int, required=True, help="total environment steps")
    t.add_argument("--out", required=True, type=output_dir, help="output directory")
    t.add_argument("--n-envs", type=positive_int, default=2, help="parallel environments (default 2)")
    t.add_argument("--seed", type=nonnegative_int, default=0)
    t.add_argument("--n-steps", type=positive_int, default=256, help="PPO rollout length per env")
    t.add_argument("--batch-size", type=positive_int, default=64)
    t.add_argument("--gamma", type=float, default=0.99,
                   help="discount per control step (default 0.99)")
    t.add_argument("--ent-coef", type=float, default=0.0,
                   help="PPO entropy bonus (default 0)")
    t.add_argument("--cost-limit", type=float, default=0.0,
                   help="PPO-Lagrangian: allowed episode cost (default 0: no exceedance)")
    t.add_argument("--lagrangian-lr", type=float, default=0.05)
    t.add_argument("--lagrangian-init", type=float, default=0.0,
                   help="PPO-Lagrangian: the multiplier to start from (default 0)")
    t.add_argument("--checkpoint-steps", type=positive_int, default=2048)
    t.add_argument("--json", action="store_true")
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.set_defaults(func=cmd_rl_train)

    v = rsub.add_parser("evaluate", help="evaluate a policy on fixed seeds",
                        description="Run a policy (a trained policy's directory or a bundled "
                                    "name such as ship-impact-v1, 'constant': hold line speed, "
                                    "'rule': the operator's rule, 'planner' (v1): braking "
                                    "kinematics and the surrogate, or 'hold:F': hold F x line "
                                    "speed) on a fixed seed set disjoint from training: "
                                    "exceedance rate with a Wilson 95 % interval, Y/Q and dQ/Q0 "
                                    "maxima (mean, p95), delay (mean, p95). A stored policy "
                                    "runs on the environment arguments it was trained with "
                                    "(the fidelity excepted) unless given.")
    _env_args(v)
    v.add_argument("policy", help="policy directory or bundled name, constant, rule, planner "
                                  "or hold:F")
    v.add_argument("--episodes", type=positive_int, default=300)
    v.add_argument("--seed-file", type=input_file, help="seeds (JSON list or whitespace-separated); default "
                   f"{EVAL_SEED_BASE} upwards")
    v.add_argument("--out", type=output_dir, help="write evaluation.json and evaluation.png here")
    v.add_argument("--json", action="store_true")
    v.add_argument("--quiet", action="store_true", help="no progress bar")
    v.set_defaults(func=cmd_rl_evaluate)
