#!/usr/bin/env python3
"""Tag seeds under real camera timing (issue 12, item 4).

Runs scenarios/factory_latency.yaml (six closed laps at 1 m/s and 1.5 rad/s
with full turns on the spot; the camera stamped 100 +- 20 ms after the
exposure, 30 ms rolling shutter) through tag_amcl_sim_run with the tag
localizer, several simulator seeds, in two configurations:

  fixed     the defaults: camera_time_offset estimated from the seeds while
            TRACKING, seed covariance grown by the motion over the stamp's
            uncertainty (seed_stamp_sigma 0.03 s, camera_time_offset_sigma
            0.1 s until the estimate reports), the position by
            seed_yaw_rate_sigma_xy 0.04 m per rad/s (rolling shutter)
  baseline  the localizer before item 4: estimate_camera_time_offset false,
            seed_stamp_sigma 0, camera_time_offset_sigma 0,
            seed_yaw_rate_sigma_xy 0 (an ideal camera assumed)

The scenario has no kidnap, so every KIDNAPPED is false. Reports the false
KIDNAPPED (from tag seeds and from the scan), the inconsistent seeds, the
estimated camera_time_offset against the simulated one (the seeds' mean
exposure - stamp, printed by --camera-timing), and writes a PNG.

Usage: tools/camera_timing_experiment.py [--seeds 1,2,3,4,5,6,7] [--baseline-seeds 1]
         [--duration 295] [--camera-rate 10] [--out DIR] [--png docs/figures/camera_timing.png]
"""

import argparse
import csv
import math
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import programs  # noqa: E402
from tag_amcl_tools.paths import ROOT  # noqa: E402
from tag_amcl_tools.plots import pyplot, save_figure  # noqa: E402
from tag_amcl_tools.sim_runner import single_thread_tag_params  # noqa: E402

SCENARIO = os.path.join(ROOT, "scenarios", "factory_latency.yaml")
CONFIGS = {
    "fixed": {},
    "baseline": {"estimate_camera_time_offset": "false", "seed_stamp_sigma": "0",
                 "camera_time_offset_sigma": "0", "seed_yaw_rate_sigma_xy": "0"},
}
TRUE_OFFSET = re.compile(r"true offset \(mean exposure - stamp of the seeds\) (-?[0-9.]+) s")


def summarize(rows, true_offset):
    """Counts of one run's CSV rows (dicts of strings, --camera-timing columns)."""
    kidnaps = [r for r in rows if r["kidnap_declared"] == "1"]
    by_seeds = [r for r in kidnaps if "tag seeds in a row" in r["reason"]]
    seeds = [r["seed"] for r in rows if r["seed"]]
    last = rows[-1] if rows else None
    first_report = next((float(r["t"]) for r in rows if r.get("offset_estimated") == "1"), None)
    estimated = last is not None and last.get("offset_estimated") == "1"
    estimate = float(last["offset_estimate"]) if estimated else None
    tracked = [r for r in rows if r["has_estimate"] == "1"]
    errors = [math.hypot(float(r["x"]) - float(r["truth_x"]), float(r["y"]) - float(r["truth_y"])) for r in tracked]
    return {
        "minutes": (float(rows[-1]["t"]) - float(rows[0]["t"])) / 60.0 if rows else 0.0,
        "kidnapped": len(kidnaps),
        "kidnapped_by_seeds": len(by_seeds),
        "kidnapped_by_scan": len(kidnaps) - len(by_seeds),
        "seeds": len(seeds),
        "inconsistent": sum(1 for s in seeds if s == "inconsistent"),
        "true_offset": true_offset,
        "estimate": estimate,
        "estimate_sigma": float(last["offset_sigma"]) if estimated else None,
        "samples": int(last["offset_samples"]) if last else 0,
        "first_report": first_report,
        "error": None if estimate is None or true_offset is None else estimate - true_offset,
        "max_position_error": max(errors) if errors else None,
    }


def run(program, tag_params, config, seed, args):
    out_csv = os.path.join(args.out, "%s_seed%d.csv" % (config, seed))
    cmd = [program, "--scenario", SCENARIO, "--params", os.path.join(ROOT, "config", "robotino.yaml"),
           "--method", "proposed", "--seed", str(seed), "--filter-seed", str(seed),
           "--tag-params", tag_params, "--tag-map", os.path.join(ROOT, "config", "tags", "factory.yaml"),
           "--camera-rate", "%g" % args.camera_rate, "--duration", "%g" % args.duration,
           "--camera-timing", "--output", out_csv]
    for key, value in sorted(CONFIGS[config].items()):
        cmd += ["--set", "%s=%s" % (key, value)]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("camera_timing_experiment: %s failed:\n%s" % (" ".join(cmd), result.stderr.strip()))
    match = TRUE_OFFSET.search(result.stdout)
    with open(out_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    s = summarize(rows, float(match.group(1)) if match else None)
    s.update(config=config, seed=seed, csv=out_csv)
    print("%-8s seed %d: %.1f min, %d false KIDNAPPED (%d from seeds), %d of %d seeds inconsistent, "
          "offset %s (true %.4f s)" % (config, seed, s["minutes"], s["kidnapped"], s["kidnapped_by_seeds"],
                                       s["inconsistent"], s["seeds"],
                                       "-" if s["estimate"] is None else "%.4f s" % s["estimate"],
                                       s["true_offset"] or 0.0), flush=True)
    return s, rows


def plot(results, path):
    plt = pyplot()
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.2), dpi=90, gridspec_kw={"width_ratios": [2, 1]})
    for s, rows in results:
        if s["config"] != "fixed":
            continue
        t = [float(r["t"]) for r in rows if r["offset_estimated"] == "1"]
        e = [1e3 * float(r["offset_estimate"]) for r in rows if r["offset_estimated"] == "1"]
        line, = ax0.plot(t, e, lw=1, label="seed %d" % s["seed"])
        ax0.axhline(1e3 * s["true_offset"], color=line.get_color(), lw=0.6, ls=":")
    true_mean = [s["true_offset"] for s, _ in results if s["config"] == "fixed"]
    if true_mean:
        m = 1e3 * sum(true_mean) / len(true_mean)
        ax0.axhspan(m - 10, m + 10, color="tab:green", alpha=0.12, label="simulated +- 10 ms")
    ax0.set_xlabel("simulated time (s)")
    ax0.set_ylabel("estimated camera_time_offset (ms)")
    ax0.set_title("offset estimate while TRACKING (dotted: simulated)")
    ax0.legend(fontsize=7, ncol=2)
    configs = ["baseline", "fixed"]
    per_min = []
    for c in configs:
        k = sum(s["kidnapped"] for s, _ in results if s["config"] == c)
        minutes = sum(s["minutes"] for s, _ in results if s["config"] == c)
        per_min.append((k, minutes))
    bars = ax1.bar(range(2), [k for k, _ in per_min], color=["tab:red", "tab:green"])
    for b, (k, minutes) in zip(bars, per_min):
        ax1.annotate("%d in %.0f min" % (k, minutes), (b.get_x() + b.get_width() / 2, b.get_height()),
                     ha="center", va="bottom", fontsize=8)
    ax1.set_xticks(range(2))
    ax1.set_xticklabels(["before (ideal camera\nassumed)", "estimate + inflation\n(defaults)"], fontsize=8)
    ax1.set_ylabel("false KIDNAPPED")
    ax1.set_title("latency 100 +- 20 ms, rolling shutter 30 ms", fontsize=9)
    save_figure(fig, path)


def parse_seeds(text):
    try:
        return [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError("expected comma-separated integers, got %r" % text)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=parse_seeds, default=[1, 2, 3, 4, 5, 6, 7])
    parser.add_argument("--baseline-seeds", type=parse_seeds, default=[1])
    parser.add_argument("--duration", type=float, default=295.0)  # six laps: 294.6 s
    parser.add_argument("--camera-rate", type=float, default=10.0)
    parser.add_argument("--out", default="/tmp/camera_timing_experiment")
    parser.add_argument("--png", default=os.path.join(ROOT, "docs", "figures", "camera_timing.png"))
    parser.add_argument("--bin", help="directory of tag_amcl_sim_run")
    args = parser.parse_args()
    if args.duration <= 0 or args.camera_rate <= 0:
        parser.error("--duration and --camera-rate must be > 0")
    os.makedirs(args.out, exist_ok=True)
    program = (os.path.join(args.bin, programs.SIM_RUN) if args.bin
               else programs.find_program(programs.SIM_RUN))
    tag_params = single_thread_tag_params(args.out)
    results = []
    for config, seeds in (("baseline", args.baseline_seeds), ("fixed", args.seeds)):
        for seed in seeds:
            results.append(run(program, tag_params, config, seed, args))
    print("\n| configuration | simulated min | false KIDNAPPED (from seeds / scan) | inconsistent seeds | "
          "offset estimate - simulated (ms), per seed |")
    print("|---|---|---|---|---|")
    for config in ("baseline", "fixed"):
        rs = [s for s, _ in results if s["config"] == config]
        if not rs:
            continue
        errs = ", ".join("-" if s["error"] is None else "%+.1f" % (1e3 * s["error"]) for s in rs)
        print("| %s | %.1f | %d (%d / %d) | %d of %d | %s |" % (
            config, sum(s["minutes"] for s in rs), sum(s["kidnapped"] for s in rs),
            sum(s["kidnapped_by_seeds"] for s in rs), sum(s["kidnapped_by_scan"] for s in rs),
            sum(s["inconsistent"] for s in rs), sum(s["seeds"] for s in rs), errs))
    fixed = [s for s, _ in results if s["config"] == "fixed"]
    if fixed:
        print("\nfixed: simulated offsets %s s; estimates %s s; first report at %s s" % (
            ", ".join("%.4f" % s["true_offset"] for s in fixed),
            ", ".join("-" if s["estimate"] is None else "%.4f +- %.4f" % (s["estimate"], s["estimate_sigma"])
                      for s in fixed),
            ", ".join("-" if s["first_report"] is None else "%.1f" % s["first_report"] for s in fixed)))
    os.makedirs(os.path.dirname(os.path.abspath(args.png)), exist_ok=True)
    plot(results, args.png)
    print("wrote " + args.png)


if __name__ == "__main__":
    main()
