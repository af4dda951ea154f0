"""The bundled case-A surrogate: present after install, recorded against this solver, its
stored runs reproduced by the solver, and usable from the CLI."""
from __future__ import annotations

import csv
import json

import pytest

from surrogates.bundled import bundled, resolve
from ttb_env import __version__
from ttb_env.solver import SOLVER_VERSION

pytest.importorskip("torch")
REBUILD = "python scripts/build_case_a_surrogate.py (docs/surrogates.md)"


@pytest.fixture(scope="module")
def meta():
    assert "case-a" in bundled(), "the case-A surrogate is not bundled"
    return json.loads((resolve("case-a") / "metadata.json").read_text())


def test_bundled_model_records_its_solver_and_warns_under_another(meta):
    # a surrogate records the solver its campaign ran on; loaded under another (the
    # physics corrected since, the rebuild pending) it says so, naming both versions
    from surrogates.surrogate import Surrogate

    assert meta["campaign_solver_versions"] == [meta["solver_version"]]
    assert meta["package_version"] == __version__
    if meta["solver_version"] == SOLVER_VERSION:
        import warnings

        with warnings.catch_warnings():
            warnings.simplefilter("error")
            Surrogate.load(resolve("case-a"))
    else:
        with pytest.warns(UserWarning, match=f"solver {meta['solver_version']}.*"
                                             f"installed solver is {SOLVER_VERSION}"):
            Surrogate.load(resolve("case-a"))


def test_bundled_policies_warn_under_another_solver():
    import gymnasium as gym

    import ttb  # noqa: F401  (registers v1)
    from ttb.rl.cli import load_policy, policy_metadata

    for name in ("ship-impact-v1", "ship-impact-v1-exposed"):
        meta = policy_metadata(name)
        assert meta["solver_version"]
        if meta["solver_version"] != SOLVER_VERSION:
            env = gym.make(meta["env_id"], **meta["env_kwargs"])
            with pytest.warns(UserWarning, match=f"policy .*{meta['solver_version']}"):
                load_policy(name, env)


def test_bundled_model_covers_the_case_a_space(meta):
    ins = {d["key"]: d for d in meta["inputs"]}
    assert (ins["train.speed_kmh"]["low"], ins["train.speed_kmh"]["high"]) == (72.0, 216.0)
    assert (ins["event.peak_force_MN"]["low"], ins["event.peak_force_MN"]["high"]) == (5.0, 40.0)
    assert sorted(ins["event.type"]["levels"]) == ["barge", "bulb"]
    assert sorted(ins["contact.profile"]["levels"]) == ["new", "worn"]
    assert meta["scenario"] == "sea-bridge-ship-impact"


def test_a_stored_run_is_reproduced_by_the_solver(meta):
    """The fastest held-out run of the bundled campaign without flange contact, rerun now:
    the solver that made the training data is the solver installed (a change that moves
    results without a SOLVER_VERSION bump fails here). Tolerance 1e-6 relative: the same
    code on another CPU may round BLAS sums differently; the coupling iteration stops at
    1e-4 Q0, so such differences stay far below it -- unless a wheel meets its flange:
    those maxima are 1-2 ms impacts that amplify round-off (the fastest run of all, at
    215 km/h, moves from Y/Q 0.547 to 0.629 between two machines with the same code), so
    the run is taken among those with Y/Q < 0.2 (docs/verification.md)."""
    from ttb_env.simulation import run

    if meta["solver_version"] != SOLVER_VERSION:
        pytest.skip(f"the bundled surrogate's runs are of solver {meta['solver_version']}, not "
                    f"{SOLVER_VERSION}: they are rerun when it is rebuilt ({REBUILD})")
    with open(resolve("case-a") / "runs.csv") as fh:
        rows = [r for r in csv.DictReader(fh) if r["campaign"] == "heldout"
                and float(r["train.max_derailment_coefficient"]) < 0.2]
    r = min(rows, key=lambda r: float(r["run_time_s"]))
    sets = [f"train.speed_kmh={float(r['in.train.speed_kmh'])!r}",
            f"event.peak_force_MN={float(r['in.event.peak_force_MN'])!r}",
            f"event.type=\"{r['in.event.type']}\"", f"contact.profile=\"{r['in.contact.profile']}\"",
            f"seed={int(r['in.seed'])}"]
    s = run("sea-bridge-ship-impact", sets)["train"]
    assert s["max_derailment_coefficient"] == pytest.approx(
        float(r["train.max_derailment_coefficient"]), rel=1e-6), REBUILD
    assert s["max_unloading_ratio"] == pytest.approx(float(r["train.max_unloading_ratio"]),
                                                     rel=1e-6), REBUILD


def test_map_and_predict_case_a_from_the_cli(tmp_path, capsys):
    from ttb.cli import main

    assert main(["surrogate", "predict", "case-a", "--set", "train.speed_kmh=150", "--set",
                 "event.peak_force_MN=40", "--set", "event.type=bulb", "--set",
                 "contact.profile=new", "--json"]) == 0
    p = json.loads(capsys.readouterr().out)
    assert p["in_range"] is True
    for name in ("max_derailment_coefficient", "max_unloading_ratio"):
        assert p[name]["std"] > 0 and 0 < p[name]["mean"] < 2
    assert main(["map", "case-a", "--x", "train.speed_kmh=72:216:30", "--y",
                 "event.peak_force_MN=5:40:30", "--fix", "event.type=bulb", "--fix",
                 "contact.profile=worn", "--out", str(tmp_path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (tmp_path / "map.png").stat().st_size > 10_000
    assert len(out["map"]["limit_contours"]["max_unloading_ratio"]) == 30
    # outside the training ranges: refused, with the ranges named
    assert main(["map", "case-a", "--x", "train.speed_kmh=72:300:10", "--y",
                 "event.peak_force_MN=5:40:10", "--fix", "event.type=bulb", "--fix",
                 "contact.profile=worn", "--out", str(tmp_path / "x")]) == 2
    assert "train.speed_kmh 72..216" in capsys.readouterr().err
