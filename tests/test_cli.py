"""The ``ttb`` command line."""
import json

import pytest

from ttb.cli import main


@pytest.mark.parametrize("cmd", [[], ["scenarios"], ["modes"], ["run"], ["contact"], ["vehicle"]])
def test_every_command_has_help(cmd, capsys):
    with pytest.raises(SystemExit) as exc:
        main([*cmd, "--help"])
    assert exc.value.code == 0
    assert "usage: ttb" in capsys.readouterr().out


def test_scenarios_json(capsys):
    assert main(["scenarios", "--json"]) == 0
    names = [s["name"] for s in json.loads(capsys.readouterr().out)["scenarios"]]
    assert "sea-bridge-ship-impact" in names
    assert main(["scenarios", "--keys", "--json"]) == 0
    assert any(r["key"] == "event.peak_force_MN" and r["unit"] == "MN"
               for r in json.loads(capsys.readouterr().out)["keys"])


def test_modes_json_and_plot(tmp_path, capsys):
    assert main(["modes", "sea-bridge-ship-impact", "--n", "6", "--json", "--plot",
                 str(tmp_path), "--plot-n", "2"]) == 0
    modes = json.loads(capsys.readouterr().out)["modes"]
    assert len(modes) == 6
    assert set(modes[0]) == {"index", "frequency_hz", "dominant", "effective_mass_fraction"}
    assert set(modes[0]["effective_mass_fraction"]) == {"x", "y", "z"}
    assert sorted(p.name for p in tmp_path.glob("*.png")) == ["mode_01.png", "mode_02.png"]


@pytest.mark.parametrize("n", ["0", "-3", "x"])
def test_modes_rejects_a_bad_mode_count_when_parsing(n, capsys):
    with pytest.raises(SystemExit) as e:              # argparse: before any work
        main(["modes", "sea-bridge-ship-impact", "--n", n])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "argument --n:" in err and "must be an integer >= 1" in err


def test_modes_rejects_more_modes_than_the_bridge_has(capsys):
    assert main(["modes", "sea-bridge-ship-impact", "--n", "100000"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ttb: error: --n = ") and "Traceback" not in err


def test_vehicle_modes_json_against_published(capsys):
    assert main(["vehicle", "case-a-double-deck", "--modes", "--n", "5", "--json"]) == 0
    coaches = json.loads(capsys.readouterr().out)["coaches"]
    assert [c["coach"] for c in coaches] == ["case-a-motor", "case-a-trailer"]
    for c in coaches:
        assert len(c["modes"]) == 5 and c["modes"][0]["label"].startswith("car body lateral")
        for v in c["published_carbody_frequencies_hz"].values():
            assert abs(v["relative_error"]) < 0.05
    assert main(["vehicle", "manchester-benchmark"]) == 0
    assert "assumed:" in capsys.readouterr().out
    assert main(["vehicle", "nonsense"]) == 2
    assert "must be a train" in capsys.readouterr().err


def test_run_json_out_and_plot(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["run", "sea-bridge-ship-impact", "--solver", "full", "--set", "train.enabled=false",
                 "--set", "solver.duration_s=2", "--out", str(out), "--json", "--plot"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert {"scenario", "solver", "simulated_time_s", "wall_time_s", "bridge"} <= set(s)
    assert s["solver"] == "full" and s["simulated_time_s"] == pytest.approx(2.0)
    sensors = s["bridge"]["sensors"]
    assert set(sensors) == {"deck_x240", "impact_point", "foundation", "deck_x200", "deck_x280"}
    assert set(sensors["deck_x240"]) == {"peak_disp_m", "peak_acc_m_s2"}
    meta = json.loads((out / "histories.json").read_text())
    header = (out / "histories.csv").read_text().splitlines()[0].split(",")
    assert header == [c["name"] for c in meta["columns"]]
    assert "deck_x240.disp_y_m" in header
    assert (out / "disp_histories.png").stat().st_size > 0
    assert json.loads((out / "summary.json").read_text())["bridge"] == s["bridge"]


def test_run_thermal_writes_rail_profiles(tmp_path, capsys):
    out = tmp_path / "th"
    assert main(["run", "sea-bridge-ship-impact", "--set", "train.enabled=false", "--set",
                 "event.type='thermal'", "--set",
                 "event.delta_T_degC=20", "--set", "event.members='piers'", "--out", str(out),
                 "--plot"]) == 0
    assert "sea-bridge-ship-impact" in capsys.readouterr().out
    assert (out / "rail_profiles.csv").exists() and (out / "rail_profiles.png").exists()


def test_contact_command(tmp_path, capsys):
    assert main(["contact", "worn", "--json", "--plot", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert 0.13 < out["contact"]["equivalent_conicity"] < 0.17
    assert len(out["table"]) == 21 and (tmp_path / "contact_geometry.png").exists()
    assert main(["contact", "nonsense"]) == 2


@pytest.mark.parametrize("amp", ["-2", "0", "50", "15", "nan", "abc"])
def test_contact_rejects_a_bad_amplitude_before_any_work(amp, capsys):
    # outside 0 < y_hat < 15 mm the oscillation cannot fit the +-15 mm table: argparse
    # stops with exit status 2 and a message naming the option and the range
    with pytest.raises(SystemExit) as exc:
        main(["contact", "new", "--amplitude-mm", amp])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "--amplitude-mm" in err and "0 < amplitude < 15" in err and "Traceback" not in err


def test_contact_amplitude_that_leaves_a_smaller_table_exits_2(monkeypatch, capsys):
    # inside the range but wider than the table actually built: a clean message, no nan
    import ttb_env.contact as contact

    small = contact.contact_table(contact.cone_wheel(0.05), contact.rail_60e1(1 / 40),
                                  y_max=0.004, dy=2e-4, name="cone")
    monkeypatch.setattr(contact, "named_table", lambda name: small)
    assert main(["contact", "new", "--amplitude-mm", "6", "--json"]) == 2
    out = capsys.readouterr()
    assert out.out == "" and "--amplitude-mm" in out.err and "nan" not in out.err
    assert main(["contact", "new", "--amplitude-mm", "2", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["contact"]["equivalent_conicity"] > 0


SHORT_TRAIN = ["--set", "train.n_coaches=1", "--set", "train.until='duration'",
               "--set", "solver.duration_s=1.0", "--set", "event.trigger='time'",
               "--set", "event.start_time_s=0.2"]


def test_run_train_on_elastic_rails_reports_the_support(capsys):
    assert main(["run", "sea-bridge-ship-impact", *SHORT_TRAIN, "--set",
                 "track.support.model='elastic'", "--set", "contact.normal_damping_Ns_m=0",
                 "--json"]) == 0
    sup = json.loads(capsys.readouterr().out)["train"]["rail_support"]
    assert sup["model"] == "elastic"
    assert 200 < sup["frequency_hz_vertical"] < 300 and sup["mass_kg_lateral"] > 0


def test_run_train_json_out_and_plot(tmp_path, capsys):
    out = tmp_path / "train"
    assert main(["run", "sea-bridge-ship-impact", *SHORT_TRAIN, "--out", str(out), "--json",
                 "--plot"]) == 0
    s = json.loads(capsys.readouterr().out)
    t = s["train"]
    for key in ("max_derailment_coefficient", "max_unloading_ratio", "max_lateral_axle_force_N",
                "max_carbody_acc_m_s2", "sperling", "per_wheelset", "exceedances"):
        assert key in t
    assert set(t["max_carbody_acc_m_s2"]) == {"vertical", "lateral"}
    assert len(t["per_wheelset"]) == 4 and t["coupling"]["max_iterations"] >= 1
    assert t["coupling"]["unconverged_steps"] == 0 and "tangent_updates" in t["coupling"]
    assert t["rail_support"] == {"model": "rigid"}
    assert t["exceedances"]["derailment_coefficient"]["limit"] == 1.2
    # time accounting: stepping alone, the model build before it
    assert s["simulated_time_s"] == pytest.approx(1.0, abs=1e-3)
    assert 0 < s["wall_time_s"] and 0 < s["startup_s"] == s["build_time_s"]
    meta = json.loads((out / "train_histories.json").read_text())
    import numpy as np
    data = np.load(out / "train_histories.npz")
    for a in meta["arrays"]:
        assert list(data[a["name"]].shape) == a["shape"]
    assert (out / "critical_wheelset.png").exists() and (out / "per_wheelset_maxima.png").exists()


def test_vehicle_stability_json_reports_the_critical_speed_and_mode(capsys, tmp_path):
    from ttb.cli import main

    # Table A1's yaw damping as a dashpot (the what-if coach) hunts on the worn pair
    # (92 km/h, docs/stability.md)
    rc = main(["vehicle", "case-a-motor-table-a1", "--stability", "--profile", "worn",
               "--speeds", "40:200:9", "--json", "--plot", str(tmp_path)])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    (item,) = out["coaches"]
    assert 40 < item["critical_speed_kmh"] < 200 and "bogie" in item["mode"]
    assert item["contact"]["conicity"] > 0.1
    assert item["contact"]["effective_conicity"] == pytest.approx(item["contact"]["conicity"],
                                                                  rel=1e-4)
    assert (tmp_path / "root_locus_case-a-motor-table-a1_worn.png").stat().st_size > 0


@pytest.mark.parametrize("argv, needle", [
    (["--stability", "--profile", "steel"], "--profile"),
    (["--nonlinear"], "--nonlinear"),
    (["--stability", "--amplitude-mm", "40"], "--amplitude-mm"),
    (["--stability", "--nonlinear", "--y0-mm", "0"], "--y0-mm"),
])
def test_vehicle_stability_bad_options_exit_2_naming_the_option(capsys, argv, needle):
    from ttb.cli import main

    assert main(["vehicle", "case-a-motor", *argv]) == 2
    assert needle in capsys.readouterr().err
