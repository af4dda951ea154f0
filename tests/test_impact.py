"""Vessel-impact force models and CSV input."""
import numpy as np
import pytest

from conftest import BRIDGE_ONLY

from ttb_env.events import barge_shape, bulb_shape, default_impact, read_impact_csv
from ttb_env.scenario import load
from ttb_env.simulation import run_bridge


def test_barge_shape_definition():
    assert barge_shape(np.array([0.0, 0.05, 0.10]))[1:] == pytest.approx([0.5, 1.0])
    assert barge_shape(0.35) == pytest.approx(np.exp(-1.0))
    assert barge_shape(1.6) == 0.0 and barge_shape(-0.1) == 0.0


def test_bulb_shape_has_two_maxima_and_plateau():
    t = np.linspace(0, 1.3, 13001)
    f = bulb_shape(t)
    assert f.max() == pytest.approx(1.0) and t[np.argmax(f)] == pytest.approx(0.25)
    late = t > 0.5
    assert f[late].max() == pytest.approx(0.9, abs=1e-4)
    assert t[late][np.argmax(f[late])] == pytest.approx(0.75, abs=1e-3)
    assert f[(t > 0.45) & (t < 0.55)].min() >= 0.5
    assert bulb_shape(1.25) == 0.0


def test_default_impact_is_sampled_at_50_hz_and_scaled():
    imp = default_impact("barge", 40e6, start_time_s=1.0)
    assert np.allclose(np.diff(imp.t_s), 0.02)
    assert imp.peak_N == pytest.approx(40e6)
    assert imp(1.0 + 0.10) == pytest.approx(40e6)
    assert imp(0.5) == 0.0 and imp(3.0) == 0.0
    with pytest.raises(ValueError, match="shape"):
        default_impact("tanker", 1e6)


def test_csv_series_reproduces_the_default_barge(tmp_path):
    imp = default_impact("barge", 1.0)
    p = tmp_path / "barge.csv"
    np.savetxt(p, np.column_stack([imp.t_s, imp.force_N]), delimiter=",", header="t_s,force_norm",
               comments="")
    a = run_bridge(load("sea-bridge-ship-impact", [*BRIDGE_ONLY, "event.type='barge'", "solver.duration_s=3"]))
    b = run_bridge(load("sea-bridge-ship-impact", [*BRIDGE_ONLY, "event.type='csv'", f"event.csv='{p}'",
                                                   "solver.duration_s=3"]))
    # same samples, normalised and re-scaled: equal up to round-off
    np.testing.assert_allclose(b.result.disp, a.result.disp, rtol=0,
                               atol=1e-9 * np.abs(a.result.disp).max())


@pytest.mark.parametrize("content,match", [
    ("time,force_N\n0,1\n1,2\n", "header"),
    ("t_s,force_N\n0,1\n", "at least 2"),
    ("t_s,force_N\n0,1\n0.5,x\n", "two numbers"),
    ("t_s,force_N\n0,1\n0.5,2\n0.5,3\n", "increase strictly"),
    ("t_s,force_N\n0,1\n0.5,-2\n", ">= 0"),
    ("t_s,force_N\n0,1\n0.5,nan\n", "non-finite"),
])
def test_csv_validation(tmp_path, content, match):
    p = tmp_path / "f.csv"
    p.write_text(content)
    with pytest.raises(ValueError, match=match):
        read_impact_csv(p)


def test_csv_units_are_converted(tmp_path):
    p = tmp_path / "f.csv"
    p.write_text("# a comment\nt_s,force_MN\n0,0\n0.1,12.5\n0.3,0\n")
    imp = read_impact_csv(p)
    assert imp.peak_N == pytest.approx(12.5e6)
