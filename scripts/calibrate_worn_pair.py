"""Case A's worn pair: the slope of the hollow-worn S1002's running band that gives the
study's worn conicity, 0.15 at 3 mm (EN 15302), on case A's track (issue 31).

    python scripts/calibrate_worn_pair.py [--json]

The track is the calibrated new pair's (``new-0.05``: 60E1 at 1:40, gauge 1440.3 mm,
flange back 1360 mm): a track keeps its rail, inclination and gauge when the wheels
wear. The band's end and edge (:func:`ttb_env.contact.profiles.worn_wheel`) are ASSUMED;
the slope is the one value fitted, to that one target, by bisection on full tables
(dy = 0.02 mm, as the runs use). Prints the conicity at 1-5 mm, the band's depth and
both pairs' flange clearance (the smallest displacement to flange contact); the slope
goes into ``ttb_env/contact/profiles.py`` as ``WORN_CONE``.
"""
from __future__ import annotations

import argparse
import json

import numpy as np
from scipy.optimize import brentq

from ttb_env.contact.geometry import contact_table
from ttb_env.contact.pairs import PROFILE_PAIRS
from ttb_env.contact.profiles import rail_60e1, s1002_wheel, worn_wheel

TARGET, AMPLITUDE_M = 0.15, 3e-3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    track = PROFILE_PAIRS["new-0.05"]
    g, fb = track.gauge_mm * 1e-3, track.back_to_back_mm * 1e-3
    rail = rail_60e1(1 / 40, gauge=g)

    def table(cone):
        return contact_table(worn_wheel(0.46, fb, cone=cone), rail)

    cone = brentq(lambda c: table(c).conicity(AMPLITUDE_M) - TARGET, 0.12, 0.15, xtol=1e-5)
    cone = round(cone, 4)
    t = table(cone)
    w = worn_wheel(0.46, fb, cone=cone)
    new = s1002_wheel(0.46, fb)
    t_new = contact_table(new, rail)
    out = {"cone": cone, "track": {"rail": "60E1 1:40", "gauge_mm": track.gauge_mm,
                                   "back_to_back_mm": track.back_to_back_mm},
           "conicity": {f"{a:g} mm": t.conicity(a * 1e-3) for a in (1, 2, 3, 4, 5)},
           "band_depth_mm": float(np.max(new.value - w.value) * 1e3),
           "flange_contact_mm": {"worn": t.flange_contact_onset() * 1e3,
                                 "new-0.05": t_new.flange_contact_onset() * 1e3},
           "conicity_new_0.05": t_new.conicity(AMPLITUDE_M)}
    if args.json:
        print(json.dumps(out, indent=2))
        return
    print(f"worn band slope {cone:.4f}: EN 15302 "
          + ", ".join(f"{k} {v:.4f}" for k, v in out["conicity"].items()))
    print(f"band depth {out['band_depth_mm']:.3f} mm; flange contact from "
          f"{out['flange_contact_mm']['worn']:.2f} mm (worn) and "
          f"{out['flange_contact_mm']['new-0.05']:.2f} mm (new-0.05, conicity "
          f"{out['conicity_new_0.05']:.4f})")


if __name__ == "__main__":
    main()
