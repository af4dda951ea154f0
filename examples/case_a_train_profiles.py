"""Case A with a train: new against worn wheel-rail profiles under a 20 MN barge impact.

    python examples/case_a_train_profiles.py [OUT_DIR] [N_COACHES]

Runs the first ``N_COACHES`` (default 2) of the double-deck train at 150 km/h for both
profile pairs with the reduced solver, prints the runability indices against their
limits and writes ``train_profiles.png`` (per-wheelset maxima of Y/Q and dQ/Q0).
At the scenario's dt = 1 ms the maxima are converged to < 2 % (docs/verification.md).
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ttb_env.scenario import load  # noqa: E402
from ttb_env.simulation import run_train  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples")
n = int(sys.argv[2]) if len(sys.argv) > 2 else 2
out.mkdir(parents=True, exist_ok=True)
fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
for k, profile in enumerate(("new", "worn")):
    s = load("sea-bridge-ship-impact", [f"contact.profile='{profile}'", f"train.n_coaches={n}",
                                        "event.peak_force_MN=20"])
    t = run_train(s).summary["train"]
    print(f"{profile:>5}: Y/Q {t['max_derailment_coefficient']:.3f}, dQ/Q0 "
          f"{t['max_unloading_ratio']:.3f}, H {t['max_lateral_axle_force_N'] / 1e3:.1f} kN, "
          f"car body lat {t['max_carbody_acc_m_s2']['lateral']:.2f} m/s2")
    ws = np.array([r["wheelset"] for r in t["per_wheelset"]])
    for ax, key in zip(axes, ("max_derailment_coefficient", "max_unloading_ratio")):
        ax.bar(ws + (k - 0.5) * 0.35, [r[key] or 0.0 for r in t["per_wheelset"]], 0.35,
               label=profile)
axes[0].set_ylabel("max Y/Q")
axes[1].set_ylabel("max dQ/Q0")
axes[1].set_xlabel("wheelset")
axes[0].legend()
fig.suptitle("Case A, 150 km/h, 20 MN barge: new vs worn profiles")
fig.tight_layout()
fig.savefig(out / "train_profiles.png", dpi=120)
print(f"wrote {out / 'train_profiles.png'}")
