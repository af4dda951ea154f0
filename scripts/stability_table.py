"""The running-stability table of docs/stability.md: every bundled coach type on every
profile pair its scenarios and environments use, linear critical speed (3 mm
quasi-linearisation on the pair's equivalent geometry) and nonlinear critical speed
(bisection from a 3 mm perturbation of every wheelset, 12 s on tangent track, then a
ramp-down from the limit cycle where one is found), against 1.1 times the highest speed
used. Each row is printed as it finishes.

    python scripts/stability_table.py [--out docs/stability_table.json] [--no-nonlinear]
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from ttb_env.contact import named_table
from ttb_env.critical_speed import nonlinear_critical_speed, ramp_down
from ttb_env.vehicle import COACHES, TRAINS, build_coach
from ttb_env.vehicle.stability import LinearStability

# train, profile pairs used, highest bundled speed (km/h) and where it is used
REQUIRED = [
    ("case-a-double-deck", ("new-0.05", "worn"), 216.0, "case A run matrix and ship-impact env"),
    ("case-a-double-deck", ("new",), 216.0, "ship-impact-v1 (its bundled surrogate's pair)"),
    ("crh2", ("lma-60n",), 300.0, "case B"),
    ("crh3", ("s1002cn-60n",), 300.0, "case B"),
    ("metro-a", ("lma-60n",), 160.0, "cases C and E"),
    ("metro-b-case-d", ("lma-60n",), 90.0, "case D"),
    ("case-a-double-deck-table-a1", ("new-0.05", "worn"), 216.0,
     "what-if: Table A1's yaw damping as a dashpot"),
    ("manchester-benchmark", ("mbench",), None, "reference vehicle (no scenario)"),
    ("high-speed-mpe2019", ("new",), None, "no bundled scenario uses it"),
]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/stability_table.json")
    ap.add_argument("--no-nonlinear", action="store_true")
    args = ap.parse_args(argv)
    rows = []
    for train, pairs, v_max, where in REQUIRED:
        for coach in dict.fromkeys(TRAINS[train].coaches):
            p = COACHES[coach]
            for pair in pairs:
                t0 = time.time()
                table = named_table(pair, r0=p.wheel_radius)
                lin = LinearStability(build_coach(p), table).critical_speed(
                    np.linspace(5.0, 150.0, 59))
                v_req = 1.1 * v_max if v_max else None
                row = {"train": train, "coach": coach, "profile": pair, "used_in": where,
                       "required_kmh": v_req,
                       "linear_kmh": (lin["critical_speed_m_s"] or np.nan) * 3.6,
                       "linear_mode": lin["mode"], "linear_frequency_hz": lin["frequency_hz"]}
                if not args.no_nonlinear:
                    hi = max(1.2 * (v_req or 300.0), 1.2 * row["linear_kmh"]
                             if np.isfinite(row["linear_kmh"]) else 0.0) / 3.6
                    hi = min(hi, 150.0)
                    nl = nonlinear_critical_speed(coach, pair, 30 / 3.6, hi, tol_m_s=0.5,
                                                  n_grid=25)
                    above = [r for r in nl["runs"] if r.unstable]
                    row.update(nonlinear_kmh=(nl["critical_speed_m_s"] or np.nan) * 3.6,
                               nonlinear_upper_kmh=hi * 3.6,
                               limit_cycle_mm=(above[0].amplitude_m * 1e3 if above else None),
                               limit_cycle_hz=(above[0].frequency_hz if above else None))
                    if above and not above[0].derailed:
                        # the cycle's own existence: ramp down from it (2 km/h steps)
                        rd = ramp_down(coach, pair, above[0].speed_m_s + 10 / 3.6, 2 / 3.6,
                                       hold_s=6.0)
                        v_rd = rd["critical_speed_m_s"]
                        row["ramp_down_kmh"] = v_rd * 3.6 if v_rd else None
                        if rd.get("message"):
                            row["ramp_down_note"] = rd["message"]
                crit = [row["linear_kmh"]] + [row[k] for k in ("nonlinear_kmh", "ramp_down_kmh")
                                              if row.get(k) is not None]
                crit = [c if np.isfinite(c) else np.inf for c in crit]
                row["pass"] = None if v_req is None else bool(min(crit) >= v_req)
                rows.append(row)
                print(json.dumps(row), f"({time.time() - t0:.0f} s)", file=sys.stderr, flush=True)
    with open(args.out, "w") as f:
        json.dump(rows, f, indent=1, default=float)
    return 0


if __name__ == "__main__":
    sys.exit(main())
