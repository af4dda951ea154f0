"""Thermal deformation of the case-A bridge mapped to rail irregularity.

    python examples/thermal_rail_deformation.py [OUT_DIR]

A uniform +20 degC rise of the piers plus a linear +10 degC top-to-bottom gradient in the
deck; the deformed deck is mapped to vertical profiles of both rails (through the 2.5 m
rigid offset) and compared with the case-B rule (alpha h dT at the piers, linear between
supports), which ignores the deck's bending stiffness.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ttb_env.events import interpolated_support_profile, pier_top_rise  # noqa: E402
from ttb_env.scenario import load  # noqa: E402
from ttb_env.simulation import run_bridge  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples")
out.mkdir(parents=True, exist_ok=True)
fig, ax = plt.subplots(figsize=(10, 4))
for label, extra in (("piers +20 degC", []),
                     ("piers +20 degC, deck gradient +10 degC",
                      ["event.gradient='linear'", "event.gradient_delta_T_degC=10"])):
    s = load("sea-bridge-ship-impact", ["train.enabled=false", "event.type='thermal'", "event.members='piers'",
                                        "event.delta_T_degC=20", *extra])
    prof = run_bridge(s).thermal["rail_profiles"]
    ax.plot(prof.x_m, 1e3 * prof.vertical_m, label=f"FE: {label}")
b = s.bridge
xs = np.array([0.0, *b.pier_x_m, b.length_m])
h = np.array([0.0] + [b.deck_z_m - b.pier_base_z_m] * len(b.pier_x_m) + [0.0])
rule = interpolated_support_profile(xs, pier_top_rise(h, 20.0, b.pier.alpha_T_1_degC), prof.x_m)
ax.plot(prof.x_m, 1e3 * rule, "k--", label="case-B rule (alpha h dT, linear)")
ax.set_xlabel("x [m]"); ax.set_ylabel("vertical rail deformation [mm]")
ax.grid(alpha=0.3); ax.legend()
fig.tight_layout()
fig.savefig(out / "thermal_rail_deformation.png", dpi=120)
print(f"max FE rise {1e3 * prof.vertical_m.max():.2f} mm, rule {1e3 * rule.max():.2f} mm; "
      f"wrote {out / 'thermal_rail_deformation.png'}")
