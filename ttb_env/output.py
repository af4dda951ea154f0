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


def _save(fig, path: Path, dpi: int = 120) -> Path:
    """Lay out, write and close a figure."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    _plt().close(fig)
    return path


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
        p = _save(fig, out_dir / f"{q}_histories.png", 120)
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
    p = _save(fig, out_dir / "rail_profiles.png")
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
        p = _save(fig, out_dir / f"mode_{m + 1:02d}.png", 110)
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
    p = _save(fig, out_dir / "contact_geometry.png")
    return p


def write_train_histories(res, out_dir: Path, summary: dict) -> list[Path]:
    """``train_histories.npz`` (arrays with units in their names; numpy format, no
    pickle), ``train_histories.json`` (the array list, shapes, units, meaning) and
    ``summary.json``."""
    out_dir.mkdir(parents=True, exist_ok=True)
    arrays = {
        "time_s": (res.time_s, "s", "time"),
        "head_x_m": (res.head_x_m, "m", "position of the train head"),
        "speed_m_s": (res.speed_m_s, "m/s", "train speed"),
        "wheelset_offset_m": (res.ws_offsets, "m", "wheelset position relative to the head"),
        "Q_N": (res.Q, "N", "vertical wheel-rail force on the rail [t, wheelset, left/right]"),
        "Y_N": (res.Y, "N", "lateral force on the rail, positive outwards [t, wheelset, side]"),
        "Q0_N": (res.Q0, "N", "static wheel load per wheelset"),
        "carbody_acc_m_s2": (res.carbody_acc, "m/s2",
                             "car body acceleration above the bogies [t, coach, bogie, lat/vert]"),
        "wheelset_lateral_m": (res.wheelset_lateral, "m", "wheelset lateral relative to the track"),
        "sensor_disp_m": (res.sensor_disp, "m", "bridge sensor displacement [t, sensor, xyz]"),
        "sensor_acc_m_s2": (res.sensor_acc, "m/s2", "bridge sensor acceleration [t, sensor, xyz]"),
        "impact_force_N": (res.impact_N, "N", "vessel impact force"),
    }
    p = out_dir / "train_histories.npz"
    np.savez_compressed(p, **{k: v[0] for k, v in arrays.items()})
    meta = {"format": "ttb-train-histories", "format_version": FORMAT_VERSION, "file": p.name,
            "sensors": list(res.sensor_names), "solver": res.solver,
            "arrays": [{"name": k, "shape": list(np.shape(v[0])), "unit": v[1], "meaning": v[2]}
                       for k, v in arrays.items()]}
    m = out_dir / "train_histories.json"
    m.write_text(json.dumps(meta, indent=2))
    sp = out_dir / "summary.json"
    sp.write_text(json.dumps(summary, indent=2))
    return [p, m, sp]


def plot_train(res, summary: dict, out_dir: Path, title: str = "") -> list[Path]:
    """Q, Y, Y/Q and dQ/Q0 along the bridge for the critical wheelset, and the
    per-wheelset maxima."""
    from .safety import derailment_coefficient, unloading_ratio

    plt = _plt()
    out_dir.mkdir(parents=True, exist_ok=True)
    t = summary["train"]
    w = (t.get("critical_wheelset") or 1) - 1
    x = res.wheel_x[:, w]
    on = (x >= 0) & (x <= res.bridge_length_m)
    Q0 = res.Q0[w]
    fig, axes = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    for side, name in ((0, "left"), (1, "right")):
        axes[0].plot(x[on], res.Q[on, w, side] / 1e3, label=name)
        axes[1].plot(x[on], res.Y[on, w, side] / 1e3, label=name)
        axes[2].plot(x[on], derailment_coefficient(res.Y[on, w, side], res.Q[on, w, side], Q0))
        axes[3].plot(x[on], unloading_ratio(res.Q[on, w, side], Q0))
    lim = t["exceedances"]
    axes[2].axhline(lim["derailment_coefficient"]["limit"], color="r", ls="--", lw=1)
    axes[3].axhline(lim["unloading_ratio"]["limit"], color="r", ls="--", lw=1)
    for ax, lab in zip(axes, ("Q [kN]", "Y [kN]", "Y/Q [-]", "dQ/Q0 [-]")):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].legend()
    axes[-1].set_xlabel("position of the wheelset on the bridge [m]")
    fig.suptitle(f"{title}: wheelset {w + 1} (critical), {summary['solver']} order\n"
                 f"raw signals; the summary's maxima use filter = '{t['filter']}'")
    p1 = _save(fig, out_dir / "critical_wheelset.png")
    per = t["per_wheelset"]
    fig, ax = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    idx = [r["wheelset"] for r in per]
    ax[0].bar(idx, [r["max_derailment_coefficient"] or 0 for r in per])
    ax[1].bar(idx, [r["max_unloading_ratio"] or 0 for r in per])
    ax[0].set_ylabel("max Y/Q")
    ax[1].set_ylabel("max dQ/Q0")
    ax[1].set_xlabel("wheelset")
    for a in ax:
        a.grid(alpha=0.3, axis="y")
    fig.suptitle(f"{title}: maxima per wheelset")
    p2 = _save(fig, out_dir / "per_wheelset_maxima.png")
    return [p1, p2]
