"""Case A safety map from the bundled surrogate, checked by three coupled runs.

    python examples/case_a_safety_map.py [--out out/example-map]

1. the bundled case-A surrogate (deep ensemble) draws max Y/Q and max dQ/Q0 over train
   speed x impact peak force for a bulb impact with worn profiles (100 x 100 points,
   well under a second) with the limit contour and the predicted std;
2. the speed at which dQ/Q0 reaches its limit is read off at 35 MN;
3. three coupled runs (about 10 s each) on that force line are compared with the
   surrogate's mean +- 2 std: a single run is one irregularity sample, so about 95 % of
   such runs should fall in the band.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from surrogates.bundled import resolve
from surrogates.maps import limit_contour, plot_map, surrogate_map, write_map
from surrogates.surrogate import Surrogate
from ttb_env.simulation import run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/example-map")
    args = ap.parse_args()
    sur = Surrogate.load(resolve("case-a"))
    fixed = {"event.type": "bulb", "contact.profile": "worn"}
    t0 = time.perf_counter()
    m = surrogate_map(sur, "train.speed_kmh=72:216:100", "event.peak_force_MN=5:40:100", fixed)
    print(f"10,000-point map in {time.perf_counter() - t0:.2f} s")
    out = Path(args.out)
    write_map(m, out)
    print("figure:", plot_map(m, out / "map.png", "case A, bulb, worn"))

    row = int(np.argmin(np.abs(m.y - 35.0)))
    v_lim = limit_contour(m, "max_unloading_ratio")[row]
    print(f"at {m.y[row]:.1f} MN, dQ/Q0 reaches {sur.limits['max_unloading_ratio']} at "
          + (f"{v_lim:.0f} km/h" if v_lim is not None else "no speed in 72-216 km/h"))

    for v in (90.0, 150.0, 210.0):
        p = {"train.speed_kmh": v, "event.peak_force_MN": 35.0, **fixed}
        pred = sur.predict([p])
        s = run("sea-bridge-ship-impact", [f"train.speed_kmh={v}", "event.peak_force_MN=35.0",
                                           'event.type="bulb"', 'contact.profile="worn"'])["train"]
        for name in ("max_derailment_coefficient", "max_unloading_ratio"):
            mu, sd = pred[name]["mean"][0], pred[name]["std"][0]
            inside = abs(s[name] - mu) <= 2 * sd
            print(f"{v:5.0f} km/h {name:>27}: run {s[name]:.3f}, surrogate {mu:.3f} +- {sd:.3f} "
                  f"({'inside' if inside else 'OUTSIDE'} 2 std)")


if __name__ == "__main__":
    main()
