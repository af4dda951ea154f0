"""The ``ttb`` command line: ``ttb scenarios``, ``ttb modes``, ``ttb run``, ``ttb contact``,
``ttb vehicle``.

Every command has ``--help``; ``--json`` prints machine-readable output on stdout.
Scenario problems exit with status 2 and a one-line message naming the key, before any
work or any file is written.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from surrogates.cli import add_parsers as add_surrogate_parsers
from ttb_env.cli_options import input_file, nonnegative_int, output_dir, positive_int, writable_dir
from ttb_env.registry import PROFILE_PAIRS, TRAINS
from ttb_env.scenario import ScenarioError, bundled_scenarios, load, read_raw, schema_rows
from ttb_env.solver.newmark import DivergenceError

from .rl.cli import add_parsers as add_rl_parsers


class OptionError(ValueError):
    """A command-line option outside its allowed range (exit status 2)."""


def _add_scenario_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("scenario", help="bundled scenario name (see 'ttb scenarios') or TOML path")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scenario key, e.g. --set event.peak_force_MN=20 (repeatable)")


def cmd_scenarios(args) -> int:
    if args.keys:
        rows = schema_rows()
        if args.json:
            print(json.dumps({"keys": rows}, indent=2, default=str))
        else:
            for r in rows:
                unit = f" [{r['unit']}]" if r["unit"] else ""
                allowed = f"  ({r['allowed']})" if r["allowed"] else ""
                print(f"{r['key']}{unit} = {r['default']!r}{allowed}  {r['doc']}")
        return 0
    items = []
    for name, path in sorted(bundled_scenarios().items()):
        raw, _ = read_raw(path)
        items.append({"name": name, "path": str(path),
                      "description": " ".join(str(raw.get("description", "")).split())})
    if args.json:
        print(json.dumps({"scenarios": items}, indent=2))
    else:
        for it in items:
            print(f"{it['name']}\n    {it['description']}")
    return 0


def cmd_modes(args) -> int:
    from rom import modal_analysis

    from ttb_env.simulation import compile_bridge

    scen = load(args.scenario, args.overrides)
    cb = compile_bridge(scen, "full")
    try:
        basis = modal_analysis(cb.fe, n_modes=args.n, cutoff_hz=scen.solver.cutoff_hz or None)
    except ValueError as exc:
        raise OptionError(f"--n = {args.n}: {exc}") from None
    table = basis.table()
    if args.plot:
        from ttb_env.output import plot_modes
        plot_modes(cb.fe, basis, Path(args.plot), args.plot_n, scen.name)
    if args.json:
        print(json.dumps({"scenario": scen.name, "n_dof": cb.fe.n_dof,
                          "cutoff_hz": basis.cutoff_hz, "modes": table}, indent=2))
    else:
        print(f"{scen.name}: {cb.fe.n_dof} dof, {basis.n_modes} modes"
              + (f" up to {basis.cutoff_hz:.2f} Hz" if basis.cutoff_hz else ""))
        cum = basis.cumulative_fraction
        print(f"{'mode':>4} {'f [Hz]':>9} {'dominant':>12} {'meff x':>7} {'meff y':>7} "
              f"{'meff z':>7} {'cum x':>6} {'cum y':>6} {'cum z':>6}")
        for row, c in zip(table, cum):
            e = row["effective_mass_fraction"]
            print(f"{row['index']:>4} {row['frequency_hz']:>9.4f} {row['dominant']:>12} "
                  f"{e['x']:>7.3f} {e['y']:>7.3f} {e['z']:>7.3f} {c[0]:>6.3f} {c[1]:>6.3f} {c[2]:>6.3f}")
    return 0


def _output_dir(value: str | None, option: str) -> Path | None:
    """An output directory option checked before any work: it may exist as a directory
    or be creatable in a writable one."""
    if not value:
        return None
    try:
        return writable_dir(value)
    except ValueError as exc:
        raise OptionError(f"{option} = {exc}") from None


def cmd_run(args) -> int:
    from ttb_env.simulation import run_bridge, run_train
    from ttb_env.solver.newmark import Interrupted

    overrides = list(args.overrides)
    if args.solver:
        overrides.append(f"solver.kind='{args.solver}'")
    scen = load(args.scenario, overrides)       # validation happens before any output
    if args.plot and not args.out:
        _output_dir("ttb-plots", "--plot (into ./ttb-plots)")
    progress = not args.quiet
    if scen.train.enabled:
        try:
            run = run_train(scen, progress=progress)
        except Interrupted as exc:
            return _interrupted(args, exc)
        return _run_train(args, scen, run)
    run = run_bridge(scen, progress=progress)
    out = Path(args.out) if args.out else None
    if out is not None:
        from ttb_env.output import write_histories, write_rail_profiles
        if run.result is not None:
            write_histories(run.result, out, run.summary)
        else:
            out.mkdir(parents=True, exist_ok=True)
            (out / "summary.json").write_text(json.dumps(run.summary, indent=2))
            write_rail_profiles(run.thermal["rail_profiles"], out)
    if args.plot:
        from ttb_env.output import plot_histories, plot_rail_profiles
        pdir = (out or Path("ttb-plots"))
        if run.result is not None:
            plot_histories(run.result, pdir, scen.name)
        else:
            plot_rail_profiles(run.thermal["rail_profiles"], pdir, scen.name)
    if args.json:
        print(json.dumps(run.summary, indent=2))
    elif run.result is None and "thermal" in run.summary:
        _print_thermal(run.summary)
    else:
        s = run.summary
        print(f"{s['scenario']}: {s['solver']} order, {s['simulated_time_s']:.3g} s simulated in "
              f"{s['wall_time_s']:.3g} s")
        for name, v in s["bridge"]["sensors"].items():
            d, a = v["peak_disp_m"], v["peak_acc_m_s2"]
            print(f"  {name:>14}: peak disp x/y/z = {d['x']*1e3:8.3f} {d['y']*1e3:8.3f} "
                  f"{d['z']*1e3:8.3f} mm   peak acc = {a['x']:7.3f} {a['y']:7.3f} {a['z']:7.3f} m/s2")
    return 0


def _print_thermal(s: dict) -> None:
    """The text of a thermal bridge-only run: the static deformed state (rails, supports,
    girder ends), not the all-zero peaks of a dynamic run that did not happen."""
    th, ev = s["thermal"], s["event"]
    names = {"delta_T_degC": "uniform", "tower_face_delta_T_degC": "tower faces",
             "gradient_delta_T_degC": "gradient"}
    what = ", ".join(f"{label} {ev[k]:+g} degC" for k, label in names.items()
                     if isinstance(ev.get(k), (int, float)) and ev.get(k))
    if ev.get("gradient", "none") != "none":
        what += f"{', ' if what else ''}{ev['gradient']} gradient"
    print(f"{s['scenario']}: thermal state (event.members = {ev.get('members')}: {what}; "
          f"static, no time stepping), built in {s['build_time_s']:.2g} s")
    print(f"  rails on the deformed deck: up {max(1e3 * th['rail_vertical_max_m'], 0) + 0:.2f} mm, "
          f"down {max(-1e3 * th['rail_vertical_min_m'], 0) + 0:.2f} mm, lateral at most "
          f"{1e3 * th['rail_lateral_max_abs_m']:.2f} mm")
    if th.get("support_rise_m"):
        rises = ", ".join(f"{k}: {1e3 * v:.1f}" for k, v in enumerate(th["support_rise_m"]))
        print(f"  support rise (mm, support 0 = start abutment): {rises}")
    for name, e in (th.get("beam_ends") or {}).items():
        print(f"  {name}: girder end moves {1e3 * e['longitudinal_m']:+.1f} mm along the bridge "
              f"at the rail, rotates {1e6 * e['rotation_rad']:+.1f} urad; the expansion device "
              f"uses {100 * e['device_utilisation']:.1f} % of its range")
    print("  (the train's response to this state: run without --set train.enabled=false)")


def cmd_vehicle(args) -> int:
    from ttb_env.vehicle import COACHES, TRAINS, build_coach
    from ttb_env.vehicle.modes import carbody_frequencies, vehicle_modes
    from ttb_env.vehicle.parameters import PUBLISHED_CARBODY_HZ

    if args.consist in TRAINS:
        names = list(dict.fromkeys(TRAINS[args.consist].coaches))
    elif args.consist in COACHES:
        names = [args.consist]
    else:
        raise OptionError(f"consist {args.consist!r}: must be a train ({', '.join(TRAINS)}) "
                            f"or a coach ({', '.join(COACHES)})")
    if args.n < 1:
        raise OptionError(f"--n = {args.n}: must be >= 1")
    if args.stability:
        return _vehicle_stability(args, names)
    if args.nonlinear:
        raise OptionError("--nonlinear: needs --stability")
    out = []
    for name in names:
        p = COACHES[name]
        coach = build_coach(p)
        item = {"coach": name, "source": p.source, "mass_kg": p.mass, "length_m": p.length,
                "static_wheel_load_N": p.static_wheel_load(), "assumed": list(p.assumed)}
        if args.modes:
            modes = vehicle_modes(coach, args.wheelsets)
            item["wheelsets"] = args.wheelsets
            item["modes"] = [m.as_dict() for m in modes[:args.n]]
            f = carbody_frequencies(modes)
            item["carbody_frequencies_hz"] = f
            if args.wheelsets == "fixed" and name in PUBLISHED_CARBODY_HZ:
                item["published_carbody_frequencies_hz"] = {
                    k: {"published": v, "model": f[k], "relative_error": f[k] / v - 1}
                    for k, v in PUBLISHED_CARBODY_HZ[name].items()}
        out.append(item)
    if args.json:
        print(json.dumps({"consist": args.consist, "coaches": out}, indent=2))
        return 0
    for item in out:
        print(f"{item['coach']}: {item['mass_kg'] / 1e3:.1f} t, {item['length_m']:g} m, "
              f"Q0 = {item['static_wheel_load_N'] / 1e3:.1f} kN\n  source: {item['source']}")
        if not args.modes:
            print(f"  assumed: {', '.join(item['assumed'])}")
            continue
        print(f"  modes, wheelsets {item['wheelsets']}:")
        print(f"  {'#':>3} {'f [Hz]':>8} {'zeta':>6}  mode")
        for i, m in enumerate(item["modes"], 1):
            print(f"  {i:>3} {m['frequency_hz']:>8.3f} {m['damping_ratio']:>6.3f}  {m['label']}")
        for k, v in item.get("published_carbody_frequencies_hz", {}).items():
            print(f"  car body {k:>8}: model {v['model']:.3f} Hz, published {v['published']:.3f} Hz "
                  f"({100 * v['relative_error']:+.1f} %)")
    return 0


def _speed_grid_kmh(text: str) -> np.ndarray:
    """``a:b:n`` km/h: n speeds from a to b."""
    try:
        a, b, n = text.split(":")
        a, b, n = float(a), float(b), int(n)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a:b:n (km/h, km/h, count)")
    if not (0 < a < b <= 1000 and 2 <= n <= 2000):
        raise argparse.ArgumentTypeError(f"{text!r}: need 0 < a < b <= 1000 km/h and "
                                         "2 <= n <= 2000")
    import numpy as np

    return np.linspace(a, b, n)


def _band_hz(text: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in text.split(":"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected lo:hi (Hz)")
    if not 0 <= lo < hi:
        raise argparse.ArgumentTypeError(f"{text!r}: need 0 <= lo < hi")
    return lo, hi


def _vehicle_stability(args, names) -> int:
    from ttb_env.contact import named_table
    from ttb_env.vehicle import COACHES, build_coach
    from ttb_env.vehicle.stability import LinearStability, plot_root_locus

    if args.profile == "train":
        # the pair of the line the train runs on (of the first train with this coach)
        trains = [t for t in TRAINS if t == args.consist or args.consist in TRAINS[t].coaches]
        args.profile = TRAINS[trains[0]].profile if trains else "new-0.05"
    if args.profile not in PROFILE_PAIRS:
        raise OptionError(f"--profile {args.profile!r}: must be one of "
                          f"{', '.join(PROFILE_PAIRS)} or train")
    if args.nonlinear and not 0 < args.y0_mm <= 12:
        raise OptionError(f"--y0-mm = {args.y0_mm:g}: must be in (0, 12] mm")
    amp = args.amplitude_mm * 1e-3
    speeds = args.speeds / 3.6
    out = []
    for name in names:
        p = COACHES[name]
        table = named_table(args.profile, r0=p.wheel_radius)
        try:
            ls = LinearStability(build_coach(p), table, amplitude_m=amp)
        except ValueError as exc:
            raise OptionError(f"--amplitude-mm = {args.amplitude_mm:g}: {exc}") from None
        r = ls.critical_speed(speeds, band_hz=args.band_hz)
        Vc = r["critical_speed_m_s"]
        item = {"coach": name, "profile": args.profile, "amplitude_mm": args.amplitude_mm,
                "speeds_kmh": [float(args.speeds[0]), float(args.speeds[-1])],
                "band_hz": list(args.band_hz) if args.band_hz else None,
                "critical_speed_kmh": None if Vc is None else Vc * 3.6,
                "unstable_from_start": r["unstable_from_start"],
                "mode": r["mode"], "frequency_hz": r["frequency_hz"],
                "contact": ls.contact(float(speeds[0])).info}
        if args.plot:
            Path(args.plot).mkdir(parents=True, exist_ok=True)
            f = Path(args.plot) / f"root_locus_{name}_{args.profile}.png"
            plot_root_locus(r["points"], f, f"{name} on '{args.profile}' "
                            f"(y_hat {args.amplitude_mm:g} mm)", Vc)
            item["plot"] = str(f)
        if args.nonlinear:
            item["nonlinear"] = _nonlinear(name, args)
        out.append(item)
    if args.json:
        print(json.dumps({"consist": args.consist, "coaches": out}, indent=2, default=float))
        return 0
    for it in out:
        vc = it["critical_speed_kmh"]
        txt = ("stable over the grid" if vc is None else
               f"{vc:.1f} km/h, {it['mode']} at {it['frequency_hz']:.2f} Hz"
               + (" (unstable from the first speed)" if it["unstable_from_start"] else ""))
        c = it["contact"]
        print(f"{it['coach']} on '{it['profile']}' (conicity {c['conicity']:.3f} at "
              f"{it['amplitude_mm']:g} mm): linear critical speed {txt}")
        nl = it.get("nonlinear")
        if nl:
            def kmh(v):
                return "none in range" if v is None else f"{v:.1f} km/h"
            print(f"  nonlinear, from {nl['y0_mm']:g} mm: {kmh(nl['critical_speed_kmh'])}; "
                  f"by ramp-down: {kmh(nl['ramp_down_kmh'])}")
            for run in nl["runs"]:
                print(f"    {run['speed_kmh']:7.1f} km/h  "
                      f"{'limit cycle' if run['unstable'] else 'decays':>11}  "
                      f"{run['amplitude_mm']:6.2f} mm  {run['frequency_hz']:5.2f} Hz")
        if "plot" in it:
            print(f"  root locus: {it['plot']}")
    return 0


def _nonlinear(name: str, args) -> dict:
    from ttb_env.critical_speed import nonlinear_critical_speed, ramp_down

    lo, hi = float(args.speeds[0]) / 3.6, float(args.speeds[-1]) / 3.6
    nl = nonlinear_critical_speed(name, args.profile, lo, hi, y0_m=args.y0_mm * 1e-3)
    Vb = nl["critical_speed_m_s"]
    res = {"y0_mm": args.y0_mm, "critical_speed_kmh": None if Vb is None else Vb * 3.6,
           "ramp_down_kmh": None, "runs": [r.as_dict() for r in nl["runs"]]}
    unstable = [r for r in nl["runs"] if r.unstable and not r.derailed]
    if unstable:
        step = max((hi - lo) / 200, 1 / 3.6)
        rd = ramp_down(name, args.profile, unstable[0].speed_m_s + step, step,
                       y0_m=args.y0_mm * 1e-3, hold_s=6.0, min_m_s=lo)
        Vr = rd["critical_speed_m_s"]
        res["ramp_down_kmh"] = None if Vr is None else Vr * 3.6
        res["ramp_down_runs"] = [r.as_dict() for r in rd["runs"]]
    return res


def _load_profile(path: Path, option: str):
    """A profile file of ``--wheel`` or ``--rail``; a file it cannot read is refused
    naming the option."""
    from ttb_env.contact.pairs import read_profile
    try:
        return read_profile(path)
    except (ValueError, UnicodeDecodeError, IndexError) as exc:
        raise OptionError(f"{option} = {path}: {exc}") from None


# half-width of the contact tables that ``ttb contact`` builds (named_table and
# contact_table default y_max = 0.015 m): an oscillation of amplitude y_hat needs 2 y_hat
# of it, so y_hat must stay below this
_CONTACT_HALF_WIDTH_MM = 15.0


def _contact_amplitude_mm(text: str) -> float:
    """argparse type of ``--amplitude-mm``: a finite number of mm, 0 < y_hat < 15."""
    import math

    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (0.0 < value < _CONTACT_HALF_WIDTH_MM):      # also rejects nan and inf
        raise argparse.ArgumentTypeError(
            f"must be a number of mm with 0 < amplitude < {_CONTACT_HALF_WIDTH_MM:g} (the "
            f"kinematic oscillation spans 2 x amplitude of the contact table, which covers "
            f"|y| <= {_CONTACT_HALF_WIDTH_MM:g} mm), got {text!r}")
    return value


def cmd_contact(args) -> int:
    import numpy as np

    from ttb_env.contact import contact_table, named_table, profile_pair

    try:
        if args.wheel or args.rail:
            base_wheel, base_rail = profile_pair(args.profile)
            wheel = _load_profile(args.wheel, "--wheel") if args.wheel else base_wheel
            rail = _load_profile(args.rail, "--rail") if args.rail else base_rail
            table = contact_table(wheel, rail, name=f"{wheel.name}/{rail.name}")
        else:
            table = named_table(args.profile)
    except OptionError:
        raise
    except ValueError as exc:
        raise ScenarioError(str(exc)) from None
    summary = table.summary(args.amplitude_mm * 1e-3)
    if not np.isfinite(summary["equivalent_conicity"]):
        # within the range but the oscillation still leaves the table (its centre shifts
        # for asymmetric profiles) or finds no restoring turning point: say so, before any
        # output, instead of printing nan
        raise OptionError(f"--amplitude-mm = {args.amplitude_mm:g}: no kinematic oscillation "
                          f"of that amplitude fits inside the contact table of {table.name} "
                          f"(y = {table.y[0] * 1e3:.1f} to {table.y[-1] * 1e3:.1f} mm); "
                          "choose a smaller amplitude")
    rows = []
    for y_mm in np.arange(-10.0, 10.01, 1.0):
        k = int(np.argmin(np.abs(table.y - y_mm * 1e-3)))
        rows.append({"y_mm": float(y_mm), "delta_r_mm": float(table.delta_r[k] * 1e3),
                     "contact_angle_left_rad": float(table.delta[k, 0, 0]),
                     "contact_angle_right_rad": float(table.delta[k, 1, 0]),
                     "contact_y_left_mm": float(table.Yc[k, 0, 0] * 1e3),
                     "contact_y_right_mm": float(table.Yc[k, 1, 0] * 1e3),
                     "roll_rad": float(table.phi0[k])})
    if args.plot:
        from ttb_env.output import plot_contact_table
        plot_contact_table(table, Path(args.plot))
    if args.json:
        print(json.dumps({"contact": summary, "table": rows}, indent=2))
    else:
        print(f"{table.name}: r0 = {table.r0 * 1e3:.2f} mm, 2 e0 = {2 * table.e0 * 1e3:.1f} mm, "
              f"equivalent conicity at {args.amplitude_mm:g} mm = {summary['equivalent_conicity']:.4f}, "
              f"flange contact from |y| = {summary['flange_contact_onset_m'] * 1e3:.2f} mm")
        print(f"{'y [mm]':>7} {'dr [mm]':>8} {'delta L':>8} {'delta R':>8} {'Y_L [mm]':>9} {'Y_R [mm]':>9}")
        for r in rows:
            print(f"{r['y_mm']:>7.1f} {r['delta_r_mm']:>8.3f} {r['contact_angle_left_rad']:>8.4f} "
                  f"{r['contact_angle_right_rad']:>8.4f} {r['contact_y_left_mm']:>9.2f} {r['contact_y_right_mm']:>9.2f}")
    return 0


def _interrupted(args, exc) -> int:
    """Ctrl-C during a train run: exit 130; what was computed goes where --out asks,
    its summary marked partial."""
    run = exc.run
    if run is None:
        print("ttb: interrupted before the first step; nothing written", file=sys.stderr)
        return 130
    t = float(run.result.time_s[-1])
    if args.out:
        from ttb_env.output import write_train_histories
        write_train_histories(run.result, Path(args.out), run.summary)
        print(f"ttb: interrupted at t = {t:.3f} s; the histories up to it are in {args.out} "
              "(summary.json: \"partial\": true)", file=sys.stderr)
    else:
        print(f"ttb: interrupted at t = {t:.3f} s (give --out DIR to keep what was computed)",
              file=sys.stderr)
    return 130


def _run_train(args, scen, run) -> int:
    out = Path(args.out) if args.out else None
    if out is not None:
        from ttb_env.output import write_train_histories
        write_train_histories(run.result, out, run.summary)
    if args.plot:
        from ttb_env.output import plot_train
        plot_train(run.result, run.summary, out or Path("ttb-plots"), scen.name,
                   piers_x_m=scen.bridge.pier_x_m)
    coupling = run.summary["train"]["coupling"]
    if coupling["unconverged_steps"] > 0:
        print(f"ttb: warning: {coupling['unconverged_steps']} step(s) ended with the wheel-rail "
              f"force residual above the tolerance ({coupling['tolerance_N']:.3g} N; largest "
              f"{coupling['max_force_residual_N']:.3g} N): reduce solver.dt_s or use "
              "track.support.model='elastic' for flange contact", file=sys.stderr)
    if args.json:
        print(json.dumps(run.summary, indent=2))
        return 0
    s, t = run.summary, run.summary["train"]
    print(f"{s['scenario']}: {t['consist']} ({t['n_coaches']} coaches) at {t['speed_kmh']:g} km/h, "
          f"{s['solver']} order, {s['simulated_time_s']:.3g} s simulated in {s['wall_time_s']:.3g} s "
          f"(real-time factor {s['real_time_factor']:.2g}: simulated / wall time; model built in "
          f"{s['startup_s']:.2g} s, engine ready in {s['engine_ready_s']:.2g} s)")
    if t.get("derailment"):
        d = t["derailment"]
        print(f"  DERAILMENT: wheelset {d['wheelset']} left the rail head at t = {d['time_s']:.3f} s "
              "(run stopped there)")
    if "impact_time_s" in s["event"]:
        print(f"  impact {s['event']['type']} {s['event']['peak_force_MN']:g} MN at "
              f"t = {s['event']['impact_time_s']:.3f} s")
    comfort = ("carbody_vertical_m_s2", "carbody_lateral_m_s2", "sperling")
    for key, v in t["exceedances"].items():
        flag = "EXCEEDED" if v["exceeded"] else "ok"
        val = "n/a" if v["max"] is None else f"{v['max']:.4g}"
        at = f"  (wheelset {v['wheelset']}, its own limit)" if "wheelset" in v else ""
        kind = "  (ride comfort)" if key in comfort else ""
        print(f"  {key:>24}: max {val:>9} limit {v['limit']:.4g}  {flag}{at}{kind}")
    print(f"  (maxima while on the bridge, processed as safety.filter = '{t['filter']}' says;\n"
          "   --json's 'raw' has them unprocessed, where 1-2 ms flange impacts on rigid rails "
          "show.\n   Y/Q, dQ/Q0, H and Q: running safety; car-body accelerations and "
          "Sperling: ride comfort)")
    for name, v in s["bridge"]["sensors"].items():
        d = v["peak_disp_m"]
        print(f"  {name:>24}: peak disp y/z = {d['y']*1e3:.3f} / {d['z']*1e3:.3f} mm")
    rc = s.get("rail_check")
    if rc:
        st, d = rc["stress_MPa"], rc["pier_top_displacement_mm"]
        parts = ", ".join(f"{k} {st[k]:.1f}" if st[k] is not None else f"{k} not computed"
                          for k in ("dynamic", "thermal", "interaction", "braking", "additional"))
        print(f"  rail stress ({st['grade']}): {parts}; total {st['total']:.1f} MPa against "
              f"{st['allowable']:.1f}  {'ok' if st['ok'] else 'EXCEEDED'}")
        if d["max"] is not None:
            print(f"  pier-top longitudinal displacement: {d['max']:.1f} mm at pier {d['pier']} "
                  f"against {d['limit']:g} mm  {'ok' if d['ok'] else 'EXCEEDED'}")
        print(f"  fastener uplift: {rc['fastener_uplift_kN']:.2f} kN")
        ps = rc["pier_stiffness"]
        own = ", ".join(f"{k}: {v:.0f}" for k, v in ps["per_pier_kN_cm"].items())
        print(f"  pier stiffness (pier and foundation, kN/cm): {own}")
        print(f"    GB/T 51234-2017 minimum for the span: below it "
              f"{', '.join(ps['below_minimum']) or 'none'}; beyond its 40 m table "
              f"{', '.join(ps['beyond_table']) or 'none'}")
        for part, why in rc["not_included"].items():
            print(f"    not included: {part}: {why}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ttb", description="Railway bridge runability toolkit.")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("scenarios", help="list the bundled scenarios",
                       description="List the bundled scenarios, or every scenario key.")
    s.add_argument("--keys", action="store_true", help="list every scenario key with unit, "
                   "default and allowed range instead")
    s.add_argument("--json", action="store_true", help="machine-readable output")
    s.set_defaults(func=cmd_scenarios)

    m = sub.add_parser("modes", help="natural modes of a scenario bridge",
                       description="Modal analysis: frequencies, dominant direction and "
                                   "effective modal mass of each kept mode.")
    _add_scenario_args(m)
    m.add_argument("--n", type=positive_int, default=None, help="number of modes (default: the "
                   "scenario's cutoff rule)")
    m.add_argument("--json", action="store_true", help="machine-readable output")
    m.add_argument("--plot", metavar="DIR", type=output_dir, help="write mode-shape PNGs into DIR")
    m.add_argument("--plot-n", type=nonnegative_int, default=6, help="how many modes to plot (default 6)")
    m.set_defaults(func=cmd_modes)

    c = sub.add_parser("contact", help="contact geometry and equivalent conicity of a profile pair",
                       description="Contact geometry of a wheel-rail profile pair (rigid, "
                                   "2D) and its equivalent conicity (EN 15302).")
    c.add_argument("profile", help=f"named pair: {', '.join(PROFILE_PAIRS)} (the base "
                                   "for --wheel/--rail)")
    c.add_argument("--wheel", metavar="FILE", type=input_file, help="wheel profile file (.prw or CSV)")
    c.add_argument("--rail", metavar="FILE", type=input_file, help="rail profile file (.prr or CSV)")
    c.add_argument("--amplitude-mm", type=_contact_amplitude_mm, default=3.0,
                   help="amplitude y_hat of the kinematic oscillation for the equivalent "
                        f"conicity, mm, 0 < y_hat < {_CONTACT_HALF_WIDTH_MM:g} (default 3, the "
                        "EN 15302 reporting amplitude)")
    c.add_argument("--json", action="store_true", help="machine-readable output")
    c.add_argument("--plot", metavar="DIR", type=output_dir, help="write contact_geometry.png into DIR")
    c.set_defaults(func=cmd_contact)

    v = sub.add_parser("vehicle", help="parameters and natural modes of a train or coach",
                       description="A bundled train's coach types (or one coach): mass, "
                                   "length, static wheel load, sources and assumed values; "
                                   "with --modes the natural frequencies, modal damping and "
                                   "dominant motion of each mode, and the published car-body "
                                   "frequencies where a source gives them.")
    v.add_argument("consist", help=f"bundled train ({', '.join(TRAINS.names())}) or coach "
                                   "name")
    v.add_argument("--modes", action="store_true", help="eigen-analysis of each coach type")
    v.add_argument("--wheelsets", choices=("fixed", "free"), default="fixed",
                   help="hold the wheelsets (default) or leave them free")
    v.add_argument("--n", type=positive_int, default=12, help="modes to list per coach (default 12)")
    v.add_argument("--stability", action="store_true", help="linear running stability on "
                   "tangent track: eigenvalues against speed, the linear critical speed and "
                   "the mode that goes unstable (docs/stability.md)")
    v.add_argument("--profile", default="train", help="profile pair for --stability: "
                   f"{', '.join(PROFILE_PAIRS)}, or train (the default): the pair of the "
                   "train's line (crh2: lma-60n, crh3: s1002cn-60n, case A: new-0.05)")
    v.add_argument("--speeds", type=_speed_grid_kmh, default="20:500:49",
                   metavar="A:B:N", help="speed grid for --stability, km/h (default 20:500:49)")
    v.add_argument("--amplitude-mm", type=float, default=3.0, help="amplitude of the "
                   "quasi-linearisation in y, mm (default 3, EN 15302)")
    v.add_argument("--band-hz", type=_band_hz, default=None, metavar="LO:HI",
                   help="only modes with a frequency in this band (e.g. 2:30 for bogie "
                        "hunting)")
    v.add_argument("--nonlinear", action="store_true", help="with --stability: the full "
                   "nonlinear model from a lateral perturbation, bisection on speed over "
                   "--speeds, then a ramp-down from the limit cycle (a few seconds per coach)")
    v.add_argument("--y0-mm", type=float, default=3.0, help="perturbation of every wheelset "
                   "for --nonlinear, mm (default 3)")
    v.add_argument("--plot", metavar="DIR", type=output_dir, help="with --stability: root-locus PNG per coach")
    v.add_argument("--json", action="store_true", help="machine-readable output")
    v.set_defaults(func=cmd_vehicle)

    r = sub.add_parser(
        "run", help="run a scenario", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Run a scenario: a train over the bridge under the event (runability "
                    "indices), or with train.enabled=false the bridge alone.",
        epilog="""what a train run writes:
  stdout        the indices against their limits (--json: the whole summary: maxima
                processed as safety.filter says and a 'raw' block, per-wheelset maxima,
                exceedances with the source of each limit, coupling statistics)
  --out DIR     summary.json, train_histories.npz (numpy arrays, no pickle) and
                train_histories.json (name, shape, unit and meaning of every array)
  --plot        critical_wheelset.png (Q, Y, Y/Q, dQ/Q0 along the bridge, processed over
                raw, limits, piers, impact onset), carbody_acc.png, per_wheelset_maxima.png
a bridge-only run (train.enabled=false) writes histories.csv/.json, summary.json and
disp_histories.png (thermal: rail_profiles.csv/.png).
exit status: 0 done, 2 bad scenario or option (nothing is run), 3 the integration diverged.""")
    _add_scenario_args(r)
    r.add_argument("--solver", choices=("reduced", "full"), help="structure operator "
                   "(default: the scenario's solver.kind)")
    r.add_argument("--out", metavar="DIR", type=output_dir, help="write histories.csv/.json and summary.json")
    r.add_argument("--json", action="store_true", help="print the JSON summary")
    r.add_argument("--plot", action="store_true", help="write PNG figures (into --out, or "
                   "./ttb-plots)")
    r.add_argument("--quiet", action="store_true", help="no progress lines on stderr (they "
                   "never go to stdout, so --json output stays clean)")
    r.set_defaults(func=cmd_run)

    add_rl_parsers(sub)
    add_surrogate_parsers(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except BrokenPipeError:
        # the reader closed stdout (| head): end quietly, without a second error when
        # Python flushes stdout on exit
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except KeyboardInterrupt:
        print("ttb: interrupted", file=sys.stderr)
        return 130
    except ScenarioError as exc:
        print(f"ttb: scenario error: {exc}", file=sys.stderr)
        return 2
    except OptionError as exc:
        print(f"ttb: error: {exc}", file=sys.stderr)
        return 2
    except DivergenceError as exc:
        print(f"ttb: {exc}", file=sys.stderr)
        return 3
    except (ValueError, TypeError, FileNotFoundError, ImportError) as exc:
        # the environment, RL, campaign and surrogate commands: bad arguments, a missing
        # policy, store or extra
        if args.command not in ("env", "rl", "sweep", "surrogate", "map"):
            raise
        hint = (" (install the rl extra: pip install -e '.[rl]')"
                if isinstance(exc, ImportError) else "")
        print(f"ttb: error: {exc}{hint}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
