"""Why case A's coach needs its yaw dampers: the linear stability of the case-A motor
coach on the study's worn pair (0.15) with Zhai's Maxwell yaw dampers and with Table A1's
yaw damping read as a rotational dashpot (the what-if), and the bundled dampers' laws.

    python examples/coach_stability.py [OUT_DIR]

Writes the root loci (``root_locus_*.png``) and ``damper_laws.png`` into OUT_DIR
(default ``out/examples``) and prints each critical speed (docs/stability.md,
docs/vehicles.md). About 20 s.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ttb_env.contact import named_table  # noqa: E402
from ttb_env.vehicle import COACHES, build_coach  # noqa: E402
from ttb_env.vehicle.stability import LinearStability, plot_root_locus  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("out", nargs="?", default="out/examples")
args = ap.parse_args()
out = Path(args.out)
out.mkdir(parents=True, exist_ok=True)

table = named_table("worn")
speeds = np.linspace(10.0, 100.0, 46)          # m/s
for name in ("case-a-motor", "case-a-motor-table-a1"):
    ls = LinearStability(build_coach(COACHES[name]), table)
    r = ls.critical_speed(speeds)
    v = r["critical_speed_m_s"]
    txt = "stable to 360 km/h" if v is None else (
        f"{v * 3.6:.0f} km/h, {r['mode']} at {r['frequency_hz']:.2f} Hz")
    print(f"{name} on 'worn' (conicity {table.conicity(3e-3):.3f}): {txt}")
    plot_root_locus(r["points"], out / f"root_locus_{name}.png", f"{name} on 'worn'", v)

fig, ax = plt.subplots(figsize=(7, 4.5))
w = np.linspace(0.0, 0.3, 301)
for name in ("case-a-motor", "crh2-motor", "high-speed-mpe2019"):
    for d in COACHES[name].dampers:
        kind = "yaw" if d.axis == "x" else "lateral"
        label = f"{name}: {kind} ({d.series_stiffness_N_m / 1e6:g} MN/m in series)"
        ax.plot(w, d.force(w) / 1e3, label=label)
ax.set_xlabel("dashpot velocity [m/s]")
ax.set_ylabel("force per damper [kN]")
ax.set_title("bundled hydraulic dampers: force-velocity laws")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(out / "damper_laws.png", dpi=120)
print(f"figures in {out}/")
