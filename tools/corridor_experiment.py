#!/usr/bin/env python3
"""The landmark plugin's corridor experiment (issue 6, "What it must show").

scenarios/corridor.yaml: a 40 m corridor whose walls look the same all along
(the laser never sees its ends), closed doors painted flush on the walls (the
door frames are vertical edges only the omnicamera sees). Every run is
tag_amcl_sim_run (no ROS master), started at the true pose (--method
tracking), config/robotino.yaml, kidnap detection off (its fallback to global
localization would replace the drift being measured by a jump), scenario seed
= filter seed = the run's seed.

  A. LiDAR only vs LiDAR + plugin (--landmarks default): the along-corridor
     error (x - truth x) over 20 seeds: its spread over time (figure), at the
     end of the straight drive (t = 45 s) and over the whole run (table).
  B. Particles needed with and without the main-direction heading correction
     (both with the plugin; landmarks.heading_correction true / false), on
     the corridor with a noisy odometry heading (`noisy_heading` below:
     amcl-style alpha odometry, rotation noise from translation alpha2 =
     NOISY_ALPHA2 rad^2/m, about 8 deg after 1 m and 34 deg over the 18 m drive,
     the paper's "> 20 deg"; the filter's odom_alpha2 raised to match): a
     fixed particle count (min = max = N) for each N in PARTICLES, 20 seeds;
     the accuracy is the RMS position error of each run; "needed" is the
     smallest N whose runs reach a target (median RMS and worst RMS).

Writes OUTPUT_DIR/runs/*.csv (one per run), OUTPUT_DIR/summary.json,
OUTPUT_DIR/summary.md (the tables), and the figures
docs/figures/corridor_along_error.png, corridor_particles.png (--figures DIR).
--from-runs reuses the CSVs already in OUTPUT_DIR/runs (no simulation).
"""

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.paths import ROOT  # noqa: E402
from tag_amcl_tools.plots import pyplot, save_figure  # noqa: E402
from tag_amcl_tools.programs import SIM_RUN, program_path  # noqa: E402
from tag_amcl_tools.sim_run import load_run, percentile  # noqa: E402

GOAL_ALONG_M = 0.10        # the issue: along-corridor error with the plugin
GOAL_PARTICLE_RATIO = 0.5  # with the heading correction: at most half the particles
STRAIGHT_END_S = 45.0      # the drive along the corridor ends here (then turns, strafe)
SEEDS = list(range(1, 21))
PARTICLES = [25, 50, 100, 200, 400, 800]
TARGETS_M = [0.04, 0.045, 0.05]  # accuracy targets for part B (RMS position error of a run)
LOST_M = 0.5               # a run whose position error ever exceeds this is lost
NOISY_ALPHA2 = 0.02        # rad^2/m, the noisy odometry's rotation noise from translation
NOISY_FILTER_ALPHA2 = 0.4  # the filter's odom_alpha2 for it (sd = sqrt(a2) * d per update)
COMMON_SETS = ["kidnap_detection=false"]


# --- scenarios -----------------------------------------------------------------------

def absolute_paths(scenario, scenario_dir):
    """The scenario's file references made absolute (it is written elsewhere)."""
    world = scenario.get("world", {})
    if "map" in world and not os.path.isabs(world["map"]):
        world["map"] = os.path.normpath(os.path.join(scenario_dir, world["map"]))
    for sensor in scenario.get("sensors", {}).values():
        if isinstance(sensor, dict) and "calibration" in sensor and not os.path.isabs(sensor["calibration"]):
            sensor["calibration"] = os.path.normpath(os.path.join(scenario_dir, sensor["calibration"]))
    return scenario


def noisy_heading_scenario(source, directory, alpha2=NOISY_ALPHA2):
    """corridor.yaml with amcl-style alpha odometry whose heading wanders (written to directory)."""
    with open(source) as f:
        scenario = yaml.safe_load(f)
    absolute_paths(scenario, os.path.dirname(os.path.abspath(source)))
    odometry = scenario["sensors"]["odometry"]
    odometry["model"] = "alpha"
    odometry.pop("wheel_slip_variance", None)
    odometry.pop("wheel_scale", None)
    odometry.update({"alpha1": 0.005, "alpha2": alpha2, "alpha3": 0.005, "alpha4": 0.005, "alpha5": 0.005})
    scenario["name"] = "corridor_noisy_heading"
    path = os.path.join(directory, "corridor_noisy_heading.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(scenario, f, sort_keys=False)
    return path


# --- runs ---------------------------------------------------------------------------

def run_name(part, variant, seed, particles=None):
    return "%s_%s%s_seed%02d" % (part, variant, "" if particles is None else "_n%d" % particles, seed)


def run_command(program, scenario, seed, output, landmarks=False, heading=True, particles=None, extra_sets=()):
    command = [program, "--scenario", scenario, "--params", os.path.join(ROOT, "config", "robotino.yaml"),
               "--method", "tracking", "--seed", str(seed), "--filter-seed", str(seed), "--output", output]
    sets = list(COMMON_SETS) + list(extra_sets)
    if particles is not None:
        sets += ["min_particles=%d" % particles, "max_particles=%d" % particles]
    if landmarks:
        command += ["--landmarks", "default"]
        if not heading:
            sets.append("landmarks.heading_correction=false")
    for s in sets:
        command += ["--set", s]
    return command


def run_metrics(rows, straight_end=STRAIGHT_END_S):
    """Along-corridor (x) and position errors of one run (rows of sim_run.load_run)."""
    along = [r["x"] - r["truth_x"] for r in rows if r["has_estimate"]]
    position = [math.hypot(r["x"] - r["truth_x"], r["y"] - r["truth_y"]) for r in rows if r["has_estimate"]]
    straight = [r for r in rows if r["has_estimate"] and r["t"] <= straight_end]
    at_end = straight[-1] if straight else rows[-1]
    hints = [r for r in rows if "heading_hint" in r and r["updated"]]  # runs with the plugin
    return {
        "along_at_straight_end": at_end["x"] - at_end["truth_x"],
        "along_final": along[-1],
        "along_max_abs": max(abs(a) for a in along),
        "along_rms": math.sqrt(sum(a * a for a in along) / len(along)),
        "position_rms": math.sqrt(sum(p * p for p in position) / len(position)),
        "position_max": max(position),
        "lost": max(position) > LOST_M,
        "heading_hint_fraction": (sum(r["heading_hint"] for r in hints) / len(hints)) if hints else 0.0,
    }


def summarise_along(metrics):
    """Part A statistics over seeds of one variant."""
    end = [m["along_at_straight_end"] for m in metrics]
    end_abs = [abs(e) for e in end]
    return {
        "runs": len(metrics),
        "along_end_mean": statistics.mean(end),
        "along_end_sd": statistics.pstdev(end) if len(end) > 1 else 0.0,
        "along_end_abs_median": statistics.median(end_abs),
        "along_end_abs_max": max(end_abs),
        "along_max_abs_median": statistics.median(m["along_max_abs"] for m in metrics),
        "along_max_abs_max": max(m["along_max_abs"] for m in metrics),
        "along_rms_median": statistics.median(m["along_rms"] for m in metrics),
        "lost": sum(1 for m in metrics if m["lost"]),
    }


def summarise_particles(metrics_by_n):
    """Part B: per particle count, the median / worst RMS position error and the lost runs."""
    out = {}
    for n, metrics in sorted(metrics_by_n.items()):
        rms = [m["position_rms"] for m in metrics]
        out[n] = {"runs": len(metrics), "rms_median": statistics.median(rms), "rms_p90": percentile(rms, 90),
                  "rms_max": max(rms), "lost": sum(1 for m in metrics if m["lost"]),
                  "heading_hint_fraction": statistics.mean(m["heading_hint_fraction"] for m in metrics)}
    return out


def particles_needed(summary, target, key="rms_median"):
    """The smallest N from which on every larger N meets target with no lost run (None: never)."""
    ns = sorted(summary)
    needed = None
    for n in reversed(ns):
        s = summary[n]
        if s[key] <= target and s["lost"] == 0:
            needed = n
        else:
            break
    return needed


# --- figures -------------------------------------------------------------------------

def along_series(runs):
    """(t list, per-run along error lists) on the common time grid of the runs."""
    t = [r["t"] for r in runs[0]]
    series = []
    for rows in runs:
        series.append([r["x"] - r["truth_x"] for r in rows[:len(t)]])
    n = min(len(s) for s in series)
    return t[:n], [s[:n] for s in series]


def plot_along(runs_by_variant, path):
    plt = pyplot()
    fig, (ax, box) = plt.subplots(1, 2, figsize=(12, 4.5), gridspec_kw={"width_ratios": [3, 1]})
    colors = {"lidar": "tab:red", "plugin": "tab:blue"}
    labels = {"lidar": "LiDAR only", "plugin": "LiDAR + landmark plugin"}
    ends = []
    for variant, runs in runs_by_variant.items():
        t, series = along_series(runs)
        for s in series:
            ax.plot(t, s, color=colors[variant], alpha=0.15, linewidth=0.8)
        median = [statistics.median(col) for col in zip(*series)]
        lo = [percentile(list(col), 10) for col in zip(*series)]
        hi = [percentile(list(col), 90) for col in zip(*series)]
        ax.fill_between(t, lo, hi, color=colors[variant], alpha=0.25)
        ax.plot(t, median, color=colors[variant], linewidth=2, label="%s (median, 10-90 %%, %d seeds)" %
                (labels[variant], len(series)))
        ends.append((labels[variant], [abs(run_metrics(r)["along_at_straight_end"]) for r in runs],
                     colors[variant]))
    ax.axvline(STRAIGHT_END_S, color="gray", linestyle=":", linewidth=1)
    ax.text(STRAIGHT_END_S + 0.5, ax.get_ylim()[1] * 0.9, "turn, strafe", color="gray", fontsize=8)
    for g in (GOAL_ALONG_M, -GOAL_ALONG_M):
        ax.axhline(g, color="black", linestyle="--", linewidth=0.8)
    ax.set_xlabel("time (s); the robot drives along the corridor at 0.4 m/s")
    ax.set_ylabel("along-corridor error x - x_true (m)")
    ax.set_title("corridor: along-corridor error, tracking from the true pose")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    bp = box.boxplot([e[1] for e in ends], labels=[e[0].replace(" + ", "\n+ ") for e in ends], patch_artist=True)
    for patch, e in zip(bp["boxes"], ends):
        patch.set_facecolor(e[2])
        patch.set_alpha(0.4)
    box.axhline(GOAL_ALONG_M, color="black", linestyle="--", linewidth=0.8, label="goal 0.10 m")
    box.set_yscale("log")
    box.set_ylabel("|along error| at t = %.0f s (m)" % STRAIGHT_END_S)
    box.legend(fontsize=8)
    box.grid(alpha=0.3, which="both")
    save_figure(fig, path, dpi=110)


def plot_particles(summary_by_variant, path, targets=TARGETS_M):
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.8))
    styles = {"heading_on": ("tab:green", "with heading correction"),
              "heading_off": ("tab:purple", "without heading correction")}
    for variant, summary in summary_by_variant.items():
        color, label = styles[variant]
        ns = sorted(summary)
        ax.plot(ns, [summary[n]["rms_median"] for n in ns], "o-", color=color, label=label + " (median)")
        ax.fill_between(ns, [summary[n]["rms_median"] for n in ns], [summary[n]["rms_max"] for n in ns],
                        color=color, alpha=0.15)
        ax.plot(ns, [summary[n]["rms_max"] for n in ns], ":", color=color, linewidth=1,
                label=label + " (worst of %d)" % summary[ns[0]]["runs"])
        for n in ns:
            if summary[n]["lost"]:
                ax.annotate("%d lost" % summary[n]["lost"], (n, summary[n]["rms_median"]), fontsize=7,
                            color=color, xytext=(3, 6), textcoords="offset points")
    for t in targets:
        ax.axhline(t, color="black", linestyle="--", linewidth=0.8)
        ax.annotate("target %.3f m" % t, (PARTICLES[-1], t), fontsize=7, xytext=(-60, 2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks(PARTICLES)
    ax.set_xticklabels([str(n) for n in PARTICLES])
    ax.set_xlabel("particles (fixed: min_particles = max_particles)")
    ax.set_ylabel("RMS position error of a run (m)")
    ax.set_title("corridor, noisy odometry heading (alpha2 = %g rad$^2$/m): LiDAR + plugin" % NOISY_ALPHA2)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    save_figure(fig, path, dpi=110)


# --- tables --------------------------------------------------------------------------

def needed_cells(with_n, without_n, tested, goal=GOAL_PARTICLE_RATIO):
    """Table cells (with, without, ratio, verdict) of one target. The smallest
    count tested bounds what can be said: reached there means "<= it"; never
    reached means "> the largest"."""
    def cell(n):
        if n is None:
            return "> %d" % tested[-1]
        return ("≤ %d" % n) if n == tested[0] else str(n)
    if with_n is None:
        return cell(with_n), cell(without_n), "-", "FAIL"
    if without_n is None:
        bound = with_n / tested[-1]
        return cell(with_n), cell(without_n), "< %.2f" % bound, "PASS" if bound <= goal else "not resolved"
    ratio = with_n / without_n
    if with_n == tested[0] and without_n == tested[0]:
        return cell(with_n), cell(without_n), "-", "not resolved (both at the smallest count tested)"
    bound = "≤ " if with_n == tested[0] else ""
    verdict = "PASS" if ratio <= goal else ("not resolved" if bound else "FAIL")
    return cell(with_n), cell(without_n), bound + "%.2f" % ratio, verdict


def markdown(summary):
    a, b = summary["along"], summary["particles"]
    lines = ["### A. Along-corridor error, %d seeds (t = %.0f s: end of the straight drive)" %
             (a["lidar"]["runs"], STRAIGHT_END_S), "",
             "| | along error at %.0f s, mean ± sd | \\|along\\| at %.0f s, median / worst | max \\|along\\| over the run, median / worst | lost (> %.1f m) |" %
             (STRAIGHT_END_S, STRAIGHT_END_S, LOST_M),
             "|---|---|---|---|---|"]
    for variant, label in (("lidar", "LiDAR only"), ("plugin", "LiDAR + landmark plugin")):
        s = a[variant]
        lines.append("| %s | %+.3f ± %.3f m | %.3f / %.3f m | %.3f / %.3f m | %d |" % (
            label, s["along_end_mean"], s["along_end_sd"], s["along_end_abs_median"], s["along_end_abs_max"],
            s["along_max_abs_median"], s["along_max_abs_max"], s["lost"]))
    lines += ["", "Goal: with the plugin ≤ %.2f m along the corridor where LiDAR drifts: %s (worst over the run %.3f m)." % (
        GOAL_ALONG_M, "PASS" if a["plugin"]["along_max_abs_max"] <= GOAL_ALONG_M else "FAIL",
        a["plugin"]["along_max_abs_max"]), ""]
    lines += ["### B. Particles for a given accuracy, noisy odometry heading (alpha2 = %g rad²/m), %d seeds" %
              (NOISY_ALPHA2, b["heading_on"][min(b["heading_on"])]["runs"]), "",
              "RMS position error of a run: median / worst, (lost runs); hint = fraction of updates with a heading hint.", "",
              "| particles | with heading correction | hint | without heading correction |", "|---|---|---|---|"]
    for n in sorted(b["heading_on"]):
        on, off = b["heading_on"][n], b["heading_off"][n]
        lines.append("| %d | %.3f / %.3f m (%d) | %.0f %% | %.3f / %.3f m (%d) |" % (
            n, on["rms_median"], on["rms_max"], on["lost"], 100 * on["heading_hint_fraction"],
            off["rms_median"], off["rms_max"], off["lost"]))
    lines += ["", "| target (RMS position error) | particles needed with | without | ratio | goal ≤ %.1f |" %
              GOAL_PARTICLE_RATIO, "|---|---|---|---|---|"]
    tested = sorted(b["heading_on"])
    for row in summary["needed"]:
        lines.append("| %s ≤ %.3f m | %s | %s | %s | %s |" % ((row["statistic"], row["target"]) + needed_cells(
            row["with"], row["without"], tested)))
    return "\n".join(lines) + "\n"


# --- main ----------------------------------------------------------------------------

def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--output", default=os.path.join(ROOT, "build", "corridor_experiment"))
    parser.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    parser.add_argument("--program", default=program_path(SIM_RUN))
    parser.add_argument("--seeds", type=int, default=len(SEEDS))
    parser.add_argument("--particles", default=",".join(str(n) for n in PARTICLES))
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--from-runs", action="store_true", help="reuse OUTPUT/runs/*.csv")
    parser.add_argument("--skip-particles", action="store_true", help="part A only")
    args = parser.parse_args(argv)
    seeds = list(range(1, args.seeds + 1))
    particles = [int(n) for n in args.particles.split(",")]
    runs_dir = os.path.join(args.output, "runs")
    os.makedirs(runs_dir, exist_ok=True)
    os.makedirs(args.figures, exist_ok=True)
    if not args.from_runs and not os.access(args.program, os.X_OK):
        print("corridor_experiment: %s is not built (scripts/build.sh tag_amcl_sim_run)" % args.program,
              file=sys.stderr)
        return 2
    corridor = os.path.join(ROOT, "scenarios", "corridor.yaml")
    scratch = tempfile.mkdtemp(prefix="corridor_experiment_")
    noisy = noisy_heading_scenario(corridor, scratch)

    jobs = []  # (name, command)
    for seed in seeds:
        jobs.append((run_name("a", "lidar", seed), run_command(args.program, corridor, seed, None)))
        jobs.append((run_name("a", "plugin", seed), run_command(args.program, corridor, seed, None, landmarks=True)))
    if not args.skip_particles:
        alpha = ["odom_alpha2=%g" % NOISY_FILTER_ALPHA2]
        for n in particles:
            for seed in seeds:
                for variant, heading in (("heading_on", True), ("heading_off", False)):
                    jobs.append((run_name("b", variant, seed, n),
                                 run_command(args.program, noisy, seed, None, landmarks=True, heading=heading,
                                             particles=n, extra_sets=alpha)))
    for k, (name, command) in enumerate(jobs):
        command[command.index("--output") + 1] = os.path.join(runs_dir, name + ".csv")

    if not args.from_runs:
        started = time.monotonic()

        def run(job):
            name, command = job
            done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            if done.returncode != 0:
                raise RuntimeError("%s failed: %s" % (" ".join(command), done.stderr.strip()))
            return done.stdout

        with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            for k, _ in enumerate(pool.map(run, jobs)):
                if (k + 1) % 20 == 0 or k + 1 == len(jobs):
                    print("corridor_experiment: %d / %d runs (%.0f s)" % (k + 1, len(jobs), time.monotonic() - started),
                          flush=True)

    runs = {name: load_run(os.path.join(runs_dir, name + ".csv")) for name, _ in jobs}
    summary = {"seeds": len(seeds), "straight_end_s": STRAIGHT_END_S, "noisy_alpha2": NOISY_ALPHA2,
               "noisy_filter_alpha2": NOISY_FILTER_ALPHA2, "along": {}, "particles": {}, "needed": []}
    along_runs = {}
    for variant in ("lidar", "plugin"):
        along_runs[variant] = [runs[run_name("a", variant, s)] for s in seeds]
        summary["along"][variant] = summarise_along([run_metrics(r) for r in along_runs[variant]])
    plot_along(along_runs, os.path.join(args.figures, "corridor_along_error.png"))
    if not args.skip_particles:
        for variant in ("heading_on", "heading_off"):
            summary["particles"][variant] = summarise_particles(
                {n: [run_metrics(runs[run_name("b", variant, s, n)]) for s in seeds] for n in particles})
        for target in TARGETS_M:
            for statistic, key in (("median", "rms_median"), ("worst", "rms_max")):
                summary["needed"].append({
                    "target": target, "statistic": statistic,
                    "with": particles_needed(summary["particles"]["heading_on"], target, key),
                    "without": particles_needed(summary["particles"]["heading_off"], target, key)})
        plot_particles(summary["particles"], os.path.join(args.figures, "corridor_particles.png"))
    with open(os.path.join(args.output, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2, default=str)
    if not args.skip_particles:
        text = markdown(summary)
        with open(os.path.join(args.output, "summary.md"), "w") as f:
            f.write(text)
        print(text)
    else:
        print(json.dumps(summary["along"], indent=2))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except InputFileError as e:
        print("corridor_experiment: %s" % e, file=sys.stderr)
        sys.exit(2)
