"""Writing results: self-describing CSV time histories with a JSON sidecar, and PNG
figures (matplotlib, non-interactive backend)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .solver.bridge_only import BridgeResult

FORMAT_VERSION = 1


def write_histories(result: BridgeResult, out_dir: Path, summary: dict) -> list[Path]:
    """Write ``histories.csv`` (one column per sensor, quantity and axis, units in the
    header: ``<sensor>.<disp|vel|acc>_<x|y|z>_<unit>``), ``histories.json`` (column list
    with units and meaning) and ``summary.json``. Returns the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    units = {"disp": "m", "vel": "m_s", "acc": "m_s2"}
    cols = ["time_s"]
    data = [result.time_s]
    meta_cols = [{"name": "time_s", "unit": "s", "meaning": "simulation time"}]
    for i, name in enumerate(result.sensor_names):
        for q, arr in (("disp", result.disp), ("vel", result.vel), ("acc", result.acc)):
            for a, axis in enumerate("xyz"):
                col = f"{name}.{q}_{axis}_{units[q]}"
                cols.append(col)
                data.append(arr[:, i, a])
                meta_cols.append({"name": col, "unit": units[q].replace("_", "/"),
                                  "meaning": f"{q} of sensor {name} along global {axis}"})
    csv_path = out_dir / "histories.csv"
    np.savetxt(csv_path, np.column_stack(data), delimiter=",", header=",".join(cols),
               comments="", fmt="%.9e")
    meta = {"format": "ttb-histories", "format_version": FORMAT_VERSION,
            "file": csv_path.name, "axes": "global x longitudinal, y lateral, z vertical (up)",
            "solver": result.solver, "columns": meta_cols}
    meta_path = out_dir / "histories.json"
    meta_path.write_text(json.dumps(meta, indent=2))
    sum_path = out_dir / "summary.json"
    sum_path.write_text(json.dumps(summary, indent=2))
    return [csv_path, meta_path, sum_path]


def write_rail_profiles(profiles, out_dir: Path) -> Path:
    """Write thermal rail profiles as ``rail_profiles.csv`` (x and displacements in m)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    p = out_dir / "rail_profiles.csv"
    cols = ["x_m", "vertical_left_m", "vertical_right_m", "lateral_left_m", "lateral_right_m"]
    np.savetxt(p, np.column_stack([getattr(profiles, c) for c in cols]), delimiter=",",
               header=",".join(cols), comments="", fmt="%.9e")
    return p


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_histories(result: BridgeResult, out_dir: Path, title: str = "") -> list[Path]:
    """One figure of displacement and one of acceleration histories (y and z) per sensor."""
    plt = _plt()
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for q, arr, unit in (("disp", result.disp * 1e3, "mm"), ("acc", result.acc, "m/s$^2$")):
        fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
        for a, (axis, ax) in enumerate(zip("yz", axes), start=1):
            for i, name in enumerate(result.sensor_names):
                ax.plot(result.time_s, arr[:, i, a], lw=1, label=name)
            ax.set_ylabel(f"{q} {axis} [{unit}]")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=8, ncol=2)
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(f"{title} ({result.solver} order)")
        fig.tight_layout()
        p = out_dir / f"{q}_histories.png"
        fig.savefig(p, dpi=120)
        plt.close(fig)
        paths.append(p)
    return paths


def plot_rail_profiles(profiles, out_dir: Path, title: str = "") -> Path:
    plt = _plt()
    out_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    axes[0].plot(profiles.x_m, profiles.vertical_left_m * 1e3, label="left rail")
    axes[0].plot(profiles.x_m, profiles.vertical_right_m * 1e3, "--", label="right rail")
    axes[1].plot(profiles.x_m, profiles.lateral_left_m * 1e3)
    axes[0].set_ylabel("vertical [mm]"); axes[1].set_ylabel("lateral [mm]")
    axes[1].set_xlabel("x along the deck [m]"); axes[0].legend()
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: thermal rail deformation")
    fig.tight_layout()
    p = out_dir / "rail_profiles.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p


def plot_modes(fe, basis, out_dir: Path, n: int, title: str = "") -> list[Path]:
    """3D wire plot of the undeformed and deformed frame for the first ``n`` modes."""
    plt = _plt()
    out_dir.mkdir(parents=True, exist_ok=True)
    xyz = fe.coords
    span = np.ptp(xyz, axis=0).max()
    paths = []
    for m in range(min(n, basis.n_modes)):
        u = np.zeros((fe.n_nodes, 3))
        g = fe.free
        trans = (g % 6) < 3
        u[g[trans] // 6, g[trans] % 6] = basis.shapes[trans, m]
        scale = 0.08 * span / max(np.abs(u).max(), 1e-30)
        fig = plt.figure(figsize=(9, 4.5))
        ax = fig.add_subplot(projection="3d")
        for b in fe.beams:
            ax.plot(*xyz[[b.i, b.j]].T, color="0.75", lw=0.8)
            ax.plot(*(xyz[[b.i, b.j]] + scale * u[[b.i, b.j]]).T, color="C0", lw=1.4)
        ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
        ax.set_box_aspect((np.ptp(xyz[:, 0]) or 1, max(np.ptp(xyz[:, 1]), 0.15 * span),
                           max(np.ptp(xyz[:, 2]), 0.15 * span)))
        ax.set_title(f"{title} mode {m + 1}: {basis.frequencies_hz[m]:.3f} Hz, "
                     f"{basis.dominant[m]}")
        fig.tight_layout()
        p = out_dir / f"mode_{m + 1:02d}.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)
    return paths


def plot_contact_table(table, out_dir: Path) -> Path:
    """Rolling-radius difference, contact angles and contact positions against y."""
    plt = _plt()
    out_dir.mkdir(parents=True, exist_ok=True)
    y = table.y * 1e3
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    axes[0].plot(y, table.delta_r * 1e3)
    axes[0].set_ylabel("r_L - r_R [mm]")
    for side, name in ((0, "left"), (1, "right")):
        axes[1].plot(y, table.delta[:, side, 0], label=name)
        axes[2].plot(y, np.abs(table.Yc[:, side, 0]) * 1e3, label=name)
    axes[1].set_ylabel("contact angle [rad]")
    axes[2].set_ylabel("|contact Y| [mm]")
    axes[2].set_xlabel("wheelset lateral displacement y [mm] (+ towards the left rail)")
    axes[1].legend()
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"{table.name}: conicity {table.conicity():.3f} at 3 mm")
    fig.tight_layout()
    p = out_dir / "contact_geometry.png"
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p
