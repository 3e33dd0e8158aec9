#!/usr/bin/env python3
"""The `make demo` run: the whole system on a simulated scenario, with a table and figures.

Runs tag_amcl_sim_run (simulator -> tag localizer -> particle filter, one
process, no ROS, faster than real time) on the scenario (default
factory_kidnap: the factory world with a kidnap in the middle), then prints
time to first fix, the error while tracking, the particles used and the
kidnap detection and recovery times, and writes two PNGs:
  demo_map.png       the map with the true and the estimated path
  demo_timeline.png  pose error, particle count and state over time
Exit code 2 on a missing input, 1 when the run itself fails.
"""

import argparse
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.paths import ROOT  # noqa: E402
from tag_amcl_tools.plots import draw_map, load_map, pyplot, save_figure  # noqa: E402
from tag_amcl_tools.programs import SIM_RUN, program_path  # noqa: E402
from tag_amcl_tools.sim_run import (kidnap_timings, load_run, percentile, state_changes,  # noqa: E402
                                    teleport_times)

plt = pyplot()
STATE_COLOURS = {"UNINITIALIZED": "0.6", "GLOBAL": "tab:purple", "CONVERGING": "tab:orange",
                 "TRACKING": "tab:green", "KIDNAPPED": "tab:red"}


def parse_args():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--program", default=program_path(SIM_RUN))
    parser.add_argument("--scenario", default="factory_kidnap", help="scenarios/NAME.yaml")
    parser.add_argument("--tag-map", help="default: config/tags/<world>.yaml")
    parser.add_argument("--params", default=os.path.join(ROOT, "config", "robotino.yaml"))
    parser.add_argument("--tag-params", default=os.path.join(ROOT, "config", "tag_localizer.yaml"))
    parser.add_argument("--camera-rate", type=float, default=10.0,
                        help="Hz of camera frames through the tag localizer (default %(default)s)")
    parser.add_argument("--seed", type=int, help="simulator noise seed (default: the scenario's)")
    parser.add_argument("--output-dir", default=os.path.join(ROOT, "build", "demo"))
    parser.add_argument("--csv", help="score this CSV instead of running the program")
    return parser.parse_args()


def world_of(scenario_path):
    """The scenario's map (its world's map: key) and the world's name (the map's file name)."""
    with open(scenario_path) as handle:
        for line in handle:
            m = re.match(r"\s*map:\s*(\S+)", line)
            if m:
                map_path = os.path.normpath(os.path.join(os.path.dirname(scenario_path), m.group(1)))
                return map_path, os.path.splitext(os.path.basename(map_path))[0]
    return None, None


def run_program(args, scenario_path, tag_map, csv_path):
    command = [args.program, "--scenario", scenario_path, "--params", args.params,
               "--tag-params", args.tag_params, "--tag-map", tag_map, "--method", "proposed",
               "--camera-rate", str(args.camera_rate), "--output", csv_path]
    if args.seed is not None:
        command += ["--seed", str(args.seed)]
    print("demo: " + " ".join(os.path.relpath(c, ROOT) if c.startswith(ROOT) else c for c in command))
    done = subprocess.run(command, capture_output=True, text=True)
    sys.stderr.write(done.stderr)
    if done.returncode != 0:
        raise RuntimeError(f"tag_amcl_sim_run failed (exit {done.returncode})")
    return done.stdout.strip()


def excluded_after_kidnap(rows):
    """Rows from each teleport until the filter tracks again: not 'while tracking'."""
    kidnaps = teleport_times(rows)
    out = set()
    for t in kidnaps:
        recovered = None
        for r in rows:
            if r["t"] >= t and r["state"] == "TRACKING" and r["pos_err"] < 0.2:
                recovered = r["t"]
                break
        out.add((t, recovered if recovered is not None else math.inf))
    return out


def summary(rows):
    fix = next((r for r in rows if r["has_estimate"] and r["state"] == "TRACKING"), None)
    gaps = excluded_after_kidnap(rows)
    tracking = [r for r in rows if r["state"] == "TRACKING" and r["has_estimate"]
                and not any(a <= r["t"] < b for a, b in gaps)]
    return {
        "fix": fix,
        "tracking": tracking,
        "pos": [r["pos_err"] for r in tracking],
        "yaw": [math.degrees(r["yaw_err"]) for r in tracking],
        "particles": [r["particles"] for r in tracking],
        "kidnaps": kidnap_timings(rows),
        "final": rows[-1],
    }


def ms(seconds):
    return "—" if math.isnan(seconds) else f"{seconds:.2f} s"


def print_table(s, program_line):
    fix = s["fix"]
    lines = ["", "| | |", "|---|---|"]
    if fix is None:
        lines.append("| first fix | **none** (no tag pair seen) |")
    else:
        lines.append(f"| first fix (UNINITIALIZED → TRACKING) | t = {fix['t']:.2f} s, error "
                     f"{100 * fix['pos_err']:.1f} cm / {math.degrees(fix['yaw_err']):.2f}°, "
                     f"{fix['particles']} particles |")
    if s["pos"]:
        lines.append(f"| error while tracking (median / p95 / max) | {100 * percentile(s['pos'], 50):.1f} / "
                     f"{100 * percentile(s['pos'], 95):.1f} / {100 * max(s['pos']):.1f} cm; "
                     f"{percentile(s['yaw'], 50):.2f} / {percentile(s['yaw'], 95):.2f} / "
                     f"{max(s['yaw']):.2f}° ({len(s['pos'])} scans) |")
        lines.append(f"| particles while tracking (median / max) | {percentile(s['particles'], 50):.0f} / "
                     f"{max(s['particles'])} |")
    for k, kid in enumerate(s["kidnaps"], start=1):
        lines.append(f"| kidnap {k} at t = {kid['t']:.2f} s: detected | {ms(kid['detected_after'])} later "
                     f"({kid['detected_as'] or 'not detected'}) |")
        lines.append(f"| kidnap {k}: TRACKING again | {ms(kid['tracking_after_detection'])} after detection; "
                     f"within 5 cm / 1° {ms(kid['accurate_after'])} after the kidnap |")
    final = s["final"]
    lines.append(f"| final error (t = {final['t']:.1f} s) | {100 * final['pos_err']:.1f} cm / "
                 f"{math.degrees(final['yaw_err']):.2f}°, state {final['state']} |")
    if program_line:
        lines.append(f"| run | {program_line.replace('tag_amcl_sim_run: ', '')} |")
    print("\n".join(lines))


def plot_map(rows, map_path, path, title):
    grey, res, ox, oy, oyaw = load_map(map_path)
    fig, ax = plt.subplots(figsize=(8, 6))
    draw_map(ax, grey, res, ox, oy, oyaw)
    kidnaps = teleport_times(rows)
    cuts = [0] + [i for i, (a, b) in enumerate(zip(rows, rows[1:]), start=1) if b["t"] in kidnaps] + [len(rows)]
    for k, (a, b) in enumerate(zip(cuts, cuts[1:])):
        part = rows[a:b]
        ax.plot([r["truth_x"] for r in part], [r["truth_y"] for r in part], color="k", lw=2.5, alpha=0.35,
                label="truth" if k == 0 else None)
        est = [r for r in part if r["has_estimate"]]
        ax.plot([r["x"] for r in est], [r["y"] for r in est], color="tab:blue", lw=1.0,
                label="estimate (map → odom ∘ odom)" if k == 0 else None)
    for k, t in enumerate(kidnaps):
        before = max((r for r in rows if r["t"] < t), key=lambda r: r["t"])
        after = next(r for r in rows if r["t"] >= t)
        ax.annotate("", xy=(after["truth_x"], after["truth_y"]), xytext=(before["truth_x"], before["truth_y"]),
                    arrowprops=dict(arrowstyle="->", color="tab:red", ls="--", lw=1.5))
        ax.plot([], [], color="tab:red", ls="--", label="kidnap" if k == 0 else None)
    xs = [r["truth_x"] for r in rows]
    ys = [r["truth_y"] for r in rows]
    ax.set_xlim(min(xs) - 2.5, max(xs) + 2.5)
    ax.set_ylim(min(ys) - 2.5, max(ys) + 2.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8)
    save_figure(fig, path, dpi=130)


def plot_timeline(rows, path, title):
    t = [r["t"] for r in rows]
    fig, axes = plt.subplots(3, 1, figsize=(9, 6.5), sharex=True,
                             gridspec_kw={"height_ratios": [3, 2, 0.6]})
    pos = [max(r["pos_err"], 1e-4) if r["has_estimate"] else float("nan") for r in rows]
    yaw = [math.degrees(max(r["yaw_err"], 1e-5)) if r["has_estimate"] else float("nan") for r in rows]
    axes[0].semilogy(t, pos, color="tab:blue", lw=1, label="position error (m)")
    axes[0].semilogy(t, yaw, color="tab:orange", lw=1, label="yaw error (°)")
    axes[0].axhline(0.05, color="tab:blue", ls=":", lw=1)
    axes[0].axhline(1.0, color="tab:orange", ls=":", lw=1)
    axes[0].set_ylabel("error")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[1].plot(t, [r["particles"] for r in rows], color="k", lw=1)
    axes[1].set_ylabel("particles")
    for t_k in teleport_times(rows):
        for ax in axes[:2]:
            ax.axvline(t_k, color="tab:red", ls="--", lw=1)
    changes = state_changes(rows) + [(rows[-1]["t"], None, None)]
    for (t0, state, _), (t1, _, _) in zip(changes, changes[1:]):
        axes[2].axvspan(t0, max(t1, t0 + 0.05), color=STATE_COLOURS.get(state, "0.3"), lw=0)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in STATE_COLOURS.values()]
    axes[2].legend(handles, STATE_COLOURS.keys(), loc="upper center", bbox_to_anchor=(0.5, -0.9),
                   ncol=5, fontsize=8, frameon=False)
    axes[2].set_yticks([])
    axes[2].set_ylabel("state")
    axes[2].set_xlabel("simulated time (s)")
    axes[0].set_title(title)
    save_figure(fig, path, dpi=130)


def main():
    args = parse_args()
    scenario_path = os.path.join(ROOT, "scenarios", args.scenario + ".yaml")
    try:
        if not os.path.isfile(scenario_path):
            raise InputFileError(f"{scenario_path}: no such scenario")
        map_path, world = world_of(scenario_path)
        if map_path is None:
            raise InputFileError(f"{scenario_path}: no map: key")
        tag_map = args.tag_map or os.path.join(ROOT, "config", "tags", f"{world or args.scenario}.yaml")
        os.makedirs(args.output_dir, exist_ok=True)
        program_line = ""
        csv_path = args.csv
        if csv_path is None:
            if not os.access(args.program, os.X_OK):
                raise InputFileError(f"{args.program}: not built (scripts/build.sh)")
            csv_path = os.path.join(args.output_dir, "demo_run.csv")
            program_line = run_program(args, scenario_path, tag_map, csv_path)
        rows = load_run(csv_path)
    except InputFileError as error:
        print(f"demo: {error}", file=sys.stderr)
        return 2
    except RuntimeError as error:
        print(f"demo: {error}", file=sys.stderr)
        return 1
    s = summary(rows)
    print(f"demo: {args.scenario}: {len(rows)} scans; state changes:")
    for t, state, reason in state_changes(rows):
        print(f"  t = {t:6.2f} s  {state:13s} {reason}")
    print_table(s, program_line)
    title = f"{args.scenario}: dual-tag seeding + kidnap monitor (tag_amcl_sim_run)"
    map_png = os.path.join(args.output_dir, "demo_map.png")
    timeline_png = os.path.join(args.output_dir, "demo_timeline.png")
    plot_map(rows, map_path, map_png, title)
    plot_timeline(rows, timeline_png, title)
    print(f"\ndemo: wrote {os.path.relpath(csv_path, ROOT)}, {os.path.relpath(map_png, ROOT)}, "
          f"{os.path.relpath(timeline_png, ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
