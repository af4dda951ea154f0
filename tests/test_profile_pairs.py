"""Contact pairs as data (``ttb_env.contact.pairs``): the named pairs, a scenario's
changes of their parts with the standards' ranges, profile files, and the calibrated
``new-0.05`` pair (issue 22)."""
from __future__ import annotations

import pytest

from ttb_env.contact.geometry import contact_table
from ttb_env.contact.pairs import ProfilePair, pair_for, pair_table, profile_pair
from ttb_env.scenario import ScenarioError, load

COARSE = 2e-4     # table step of the quick checks (the runs use 2e-5)


def _conicity(pair, dy=COARSE):
    w, r = pair.profiles()
    return contact_table(w, r, dy=dy).conicity(3e-3)


@pytest.mark.parametrize("override, key", [
    ("contact.gauge_mm=1420", "contact.gauge_mm = 1420.0: must be >= 1430 and <= 1470"),
    ("contact.back_to_back_mm=1350", "contact.back_to_back_mm = 1350.0: must be >= 1357"),
    ("contact.back_to_back_mm=1365", "contact.back_to_back_mm = 1365"),
    ("contact.rail_inclination='1:10'", "contact.rail_inclination = '1:10': must be one of"),
    ("contact.wheel_file='no/such.prw'", "contact.wheel_file = 'no/such.prw': one of S1002"),
])
def test_a_pair_outside_the_standards_is_refused_naming_the_key(override, key):
    with pytest.raises(ScenarioError, match=key.replace("(", r"\(")):
        load("sea-bridge-ship-impact", [override])


def test_a_scenario_changes_the_parts_of_its_named_pair():
    s = load("sea-bridge-ship-impact", ["contact.profile='mbench'", "contact.gauge_mm=1440"])
    name, pair = pair_for(s.contact)
    assert name == "mbench[gauge_mm=1440.0]"
    assert (pair.wheel, pair.rail, pair.inclination, pair.gauge_mm, pair.back_to_back_mm) == (
        "S1002", "60E1", "1:40", 1440.0, 1360.0)
    assert pair_for(load("sea-bridge-ship-impact").contact)[0] == "new-0.05"   # case A's
    # "train": the consist's own pair (case B's CRH2 on LMA / 60N, CRH3 on S1002CN / 60N)
    b = load("rigid-frame-pier-thermal")
    assert b.contact.profile == "train"
    assert pair_for(b.contact, b.train.consist)[0] == "lma-60n"
    assert pair_for(b.contact, "crh3")[0] == "s1002cn-60n"
    with pytest.raises(ValueError, match="consist"):
        pair_for(b.contact)


def test_the_conicity_depends_on_the_gauge_minus_the_back_to_back():
    a = _conicity(ProfilePair("S1002", "60E1", "1:40", 1438.0, 1358.0))
    b = _conicity(ProfilePair("S1002", "60E1", "1:40", 1440.0, 1360.0))
    assert a == pytest.approx(b, rel=1e-6)


def test_a_profile_file_stands_for_the_built_profile(tmp_path):
    # the bundled S1002 written as the CSV 'ttb contact' reads: the same table
    wheel, _ = profile_pair("new")
    f = tmp_path / "s1002.csv"
    f.write_text("# kind = wheel\ns_mm,value_mm\n" + "\n".join(
        f"{s * 1e3:.6f},{v * 1e3:.6f}" for s, v in zip(wheel.s[::5], wheel.value[::5])))
    s = load("sea-bridge-ship-impact", ["contact.profile='new'", f"contact.wheel_file='{f}'"])
    name, pair = pair_for(s.contact)
    assert pair.wheel == str(f) and name.startswith("new[wheel=")
    assert _conicity(pair) == pytest.approx(_conicity(ProfilePair("S1002", "60E1", "1:20")),
                                            abs=2e-4)


def test_the_calibrated_pair_gives_the_study_conicity_and_1_20_cannot():
    # new-0.05: the gauge fitted to 0.05 at 3 mm on the full table (scripts/
    # calibrate_new_pair.py: 0.051); 5 % is the flank's 0.006 per 0.1 mm of gauge
    from ttb_env.registry import PROFILE_PAIRS
    t = pair_table("new-0.05", PROFILE_PAIRS["new-0.05"])
    assert t.conicity(3e-3) == pytest.approx(0.05, rel=0.05)
    # 1:20 over the standards' gauge range: nowhere near 0.05
    for g in (1430.0, 1435.0, 1450.0, 1470.0):
        assert _conicity(ProfilePair("S1002", "60E1", "1:20", g, 1360.0)) < 0.015


def test_a_profile_file_is_found_next_to_its_scenario_file(tmp_path):
    # a TOML scenario names its wheel file relative to itself, as event.csv
    from ttb_env.scenario import read_raw
    wheel, _ = profile_pair("new")
    (tmp_path / "w.csv").write_text("# kind = wheel\ns_mm,value_mm\n" + "\n".join(
        f"{s * 1e3:.6f},{v * 1e3:.6f}" for s, v in zip(wheel.s[::5], wheel.value[::5])))
    _, bundled = read_raw("sea-bridge-ship-impact")
    toml = tmp_path / "case.toml"
    toml.write_text(bundled.read_text() + '\n[contact]\nwheel_file = "w.csv"\n'
                    if "[contact]" not in bundled.read_text() else
                    bundled.read_text().replace("[contact]", '[contact]\nwheel_file = "w.csv"', 1))
    s = load(toml)
    assert s.contact.wheel_file == str((tmp_path / "w.csv").resolve())
