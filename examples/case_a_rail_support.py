"""Case A, first two coaches, 20 MN barge: rigid against elastic rails.

    python examples/case_a_rail_support.py [OUT_DIR]

On rigid rails (as published) the leading wheelset's flange hit near x = 293 m is a
~120 Hz impact on the Hertz contact, not resolved at dt = 1 ms; on elastic rails (a
co-moving rail mass on the fastening under every wheel, ``track.support.model``) the
lateral fastening in series makes it longer and resolvable. The script runs both at
1 ms, prints the indices and the coupling statistics, and writes ``rail_support.png``:
the lateral force Y on the leading wheelset around the hit.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ttb_env.scenario import load  # noqa: E402
from ttb_env.simulation import run_train  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/examples")
out.mkdir(parents=True, exist_ok=True)
fig, ax = plt.subplots(figsize=(9, 4))
for support, damping in (("rigid", 7.5e4), ("elastic", 0.0)):
    # elastic rails carry the pad damping themselves: no extra contact damping
    s = load("sea-bridge-ship-impact", ["train.n_coaches=2", "event.peak_force_MN=20",
                                        f"track.support.model='{support}'",
                                        f"contact.normal_damping_Ns_m={damping}"])
    run = run_train(s)
    t, r = run.summary["train"], run.result
    c = t["coupling"]
    print(f"{support:>7}: Y/Q {t['max_derailment_coefficient']:.3f}, dQ/Q0 "
          f"{t['max_unloading_ratio']:.3f}, H {t['max_lateral_axle_force_N'] / 1e3:.1f} kN; "
          f"coupling: {c['tangent_updates']} re-linearisations, "
          f"{c['unconverged_steps']} steps above tolerance")
    x = r.wheel_x[:, 0]
    keep = (x > 280.0) & (x < 305.0)
    ax.plot(x[keep], r.Y[keep, 0, 0] / 1e3, label=f"{support} rails, left wheel", lw=0.8)
ax.set_xlabel("position of the leading wheelset [m]")
ax.set_ylabel("Y [kN] (raw)")
ax.set_title("case A, 2 coaches, 20 MN barge: flange hit of the leading wheelset")
ax.legend()
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(out / "rail_support.png", dpi=120)
print(f"wrote {out / 'rail_support.png'}")
