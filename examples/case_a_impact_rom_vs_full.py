"""Case A: 40 MN barge and bulb impacts on pier 3, full order against the modal ROM.

    python examples/case_a_impact_rom_vs_full.py [OUT_DIR]

Writes ``impact_rom_vs_full.png`` (lateral displacement of the deck above the pier and
of the impact point) and prints the peaks.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ttb_env.scenario import load  # noqa: E402
from ttb_env.simulation import run_bridge  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples")
out.mkdir(parents=True, exist_ok=True)
fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
for col, shape in enumerate(("barge", "bulb")):
    s = load("sea-bridge-ship-impact", ["train.enabled=false", "solver.dt_s=0.005",
                                        f"event.type='{shape}'", "event.peak_force_MN=40"])
    runs = {kind: run_bridge(s, kind) for kind in ("full", "reduced")}
    for row, sensor in enumerate(("deck_x240", "impact_point")):
        ax = axes[row, col]
        for kind, style in (("full", "-"), ("reduced", "--")):
            r = runs[kind].result
            ax.plot(r.time_s, 1e3 * r.sensor(sensor)["disp"][:, 1], style, label=kind)
        pf, pr = (np.abs(runs[k].result.sensor(sensor)["disp"][:, 1]).max() for k in ("full", "reduced"))
        print(f"{shape:5s} {sensor:12s} peak lateral: full {pf*1e3:7.3f} mm, reduced "
              f"{pr*1e3:7.3f} mm ({(pr/pf-1)*100:+.3f} %)")
        ax.set_title(f"{shape}: {sensor}")
        ax.set_ylabel("lateral disp. [mm]")
        ax.grid(alpha=0.3)
    n_modes = runs["reduced"].summary["structure"]["n_modes"]
    axes[0, col].legend(title=f"{n_modes} modes vs {runs['full'].summary['structure']['n_dof']} dof")
for ax in axes[-1]:
    ax.set_xlabel("time [s]")
fig.tight_layout()
fig.savefig(out / "impact_rom_vs_full.png", dpi=120)
print(f"wrote {out / 'impact_rom_vs_full.png'}")
