"""Track-bridge longitudinal interaction on the UIC 774-3 E1-3 geometry, and on case B's
rigid frame, with figures.

    python examples/track_bridge_interaction.py [--out out/interaction]

1. E1-3: 300 m embankment + a 60 m deck on a fixed bearing (600,000 kN/m) + 300 m
   embankment, two UIC60 rails on ballast (20 / 60 kN/m at 2 mm). The deck warms by
   35 degC, then a train brakes at 20 kN/m over 300 m with its head at several
   positions. The figure shows the rail's interaction stress along the line per
   position, and the envelope.
2. Case B's rigid frame (`rigid-frame-pier-thermal`, the toolkit's FE bridge with its
   piers, bearings and joints): ballastless track at case E's fastener resistance, the
   deck at +30 degC. The figure shows the rail stress and the deck's rail-level
   displacement, and the frame piers' tops are printed.

The deck section of E1-3 is ASSUMED (docs/case-e.md): 0.74 m2, 2.59 m4, rails at its
neutral axis.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ttb_env.safety.rail_check import deck_joints
from ttb_env.safety.rail_stress import RAILS
from ttb_env.track.interaction import (DeckSupport, FrameInteraction, InteractionDeck,
                                       StageLoads, TrackBridge, TrackBridgeInteraction,
                                       TrackResistance, solve_stage)

A_UIC60 = 76.70e-4


def e13(out: Path) -> None:
    import matplotlib.pyplot as plt

    deck = InteractionDeck(0.0, 60.0, 2.1e11 * 0.74, 2.1e11 * 2.59, 0.0, 1.2e-5,
                           (DeckSupport(0.0, 600_000e3), DeckSupport(60.0, 0.0)))
    res = TrackResistance.uic_ballasted()
    m = TrackBridgeInteraction(TrackBridge((deck,), 2.1e11 * 2 * A_UIC60, 1.2e-5, res, res,
                                           embankment_m=300.0, element_m=1.0))
    thermal = solve_stage(m, m.initial_state(), StageLoads(deck_dT_degC=35.0), name="deck +35 degC")
    r0 = m.result(thermal)
    area = 2 * A_UIC60
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(r0.x_elem_m, r0.rail_force_N / area / 1e6, "k", lw=2, label="deck +35 degC")
    env = r0.rail_force_N.copy(), r0.rail_force_N.copy()
    for head in (30.0, 60.0, 120.0, 240.0, 330.0):
        st = solve_stage(m, thermal, StageLoads(braking_N_m=20e3, train_m=(head - 300.0, head)),
                         name=f"braking, head at {head:g} m")
        r = m.result(st)
        env = np.minimum(env[0], r.rail_force_N), np.maximum(env[1], r.rail_force_N)
        ax.plot(r.x_elem_m, r.rail_force_N / area / 1e6, lw=1, label=f"+ braking, head {head:g} m")
        print(f"E1-3, head at {head:5.0f} m: rail stress {r.rail_force_N.min() / area / 1e6:6.1f} / "
              f"{r.rail_force_N.max() / area / 1e6:5.1f} MPa, deck end "
              f"{1e3 * r.deck_disp_m[0][-1, 0]:5.2f} mm")
    ax.axvspan(0, 60, color="0.9", zorder=0)
    ax.set(xlim=(-150, 210), xlabel="x along the line (m); deck shaded",
           ylabel="rail stress from interaction (MPa, tension +)",
           title="UIC 774-3 E1-3 geometry: deck +35 degC, then braking 20 kN/m over 300 m")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "e13_rail_stress.png", dpi=150)
    print(f"E1-3 envelope: {env[0].min() / area / 1e6:.1f} / {env[1].max() / area / 1e6:.1f} MPa")


def case_b(out: Path) -> None:
    import matplotlib.pyplot as plt

    from ttb_env.scenario import load
    from ttb_env.simulation import compile_bridge

    s = load("rigid-frame-pier-thermal")
    cb = compile_bridge(s, "full")
    rf = s.bridge.rigid_frame
    joints = deck_joints(cb.fe)                 # the approach spans' ends
    rail = RAILS["CHN60"]
    m = FrameInteraction(cb.fe, length_m=s.bridge.length_m,
                         rail_offset_m=(0.0, s.track.lateral_offset_m, s.track.rail_height_m),
                         joints_m=joints, rail_EA_N=2 * rail.E_Pa * rail.area_m2,
                         rail_alpha_1_degC=rail.alpha_1_degC,
                         deck_resistance=TrackResistance.from_fasteners(7e3, 0.595),
                         embankment_resistance=TrackResistance.uic_ballasted(), element_m=1.0)
    st = solve_stage(m, m.initial_state(), StageLoads(deck_dT_degC=30.0), name="deck +30 degC")
    r = m.result(st)
    u = m.frame_displacement(st)
    for k in rf.frame_piers:
        top = cb.fe.named_nodes[f"pier{k}_top"]
        print(f"case B, deck +30 degC: frame pier {k} top moves "
              f"{1e3 * float((cb.fe.node_matrix(top)[0] @ u)[0]):6.2f} mm")
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    a1.plot(r.x_elem_m, r.rail_force_N / (2 * rail.area_m2) / 1e6, "k")
    a1.set(ylabel="rail stress (MPa)", title="case B rigid frame, deck +30 degC, ballastless track")
    a2.plot(r.x_m, 1e3 * r.deck_top_disp_m, "C0", label="deck at rail level")
    a2.plot(r.x_m, 1e3 * r.rail_disp_m, "C1", lw=0.8, label="rail")
    a2.set(xlabel="x along the line (m)", ylabel="longitudinal displacement (mm)")
    a2.legend()
    for ax in (a1, a2):
        for j in joints:
            ax.axvline(j, color="0.85", lw=0.6, zorder=0)
    fig.tight_layout()
    fig.savefig(out / "case_b_rail_stress.png", dpi=150)
    print(f"case B rail stress: {r.rail_force_N.min() / (2 * rail.area_m2) / 1e6:.1f} / "
          f"{r.rail_force_N.max() / (2 * rail.area_m2) / 1e6:.1f} MPa")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/interaction"))
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    e13(args.out)
    case_b(args.out)
    print(f"figures in {args.out}")


if __name__ == "__main__":
    main()
