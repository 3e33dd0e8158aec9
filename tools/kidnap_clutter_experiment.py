#!/usr/bin/env python3
"""False kidnap alarms against clutter on the real logs (issue 12, item 5).

For each benchmark case (../shared/data/benchmark2d/<case>) and each clutter
level, writes a cluttered copy of the bag (tools/add_scan_clutter.py), runs
tag_amcl_offline over it with the shared amcl parameters from the true start,
over several random seeds, in three configurations:

  off      kidnap_detection: false (the plain filter, what amcl does)
  default  today's defaults (scan-conflict test, recovery hypotheses)
  legacy   the monitor before issue 12: kidnap_min_scan_fit 0.6, no conflict
           test, uniform global localization 10 s after a kidnap

and records the kidnaps declared and the relations error (Kümmerle et al.
2009). Writes OUT/kidnap_clutter.csv, OUT/kidnap_clutter.png and prints a
markdown table.

--drift instead corrupts the odometry (tools/corrupt_odometry.py: 5 % scale,
0.03 rad of heading bias per metre) and runs off / default with the shared
alphas and with alphas set too small (0.01): where plain MCL loses the
robot, the recovery hypotheses' local share brings it back.

    kidnap_clutter_experiment.py [--cases intel aces] [--fractions 0 0.1 ...]
        [--seeds 0 1 2 3] [--out build/kidnap_clutter] [--drift]
"""

import argparse
import csv
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools.benchmark_case import load_case  # noqa: E402
from tag_amcl_tools.paths import BENCHMARK_DATA, ROOT, TOOLS  # noqa: E402
from tag_amcl_tools.plots import pyplot, save_figure  # noqa: E402
from tag_amcl_tools.programs import OFFLINE, program_path  # noqa: E402
from tag_amcl_tools.relations import load_relations, score  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402

CONFIGS = {
    "off": ["kidnap_detection=false"],
    "default": [],
    "legacy": ["kidnap_min_scan_fit=0.6", "kidnap_max_scan_conflict=1", "kidnap_recovery_particles=0",
               "kidnap_fallback_timeout=10", "kidnap_persistence_distance=0"],
}


def run_case(case_dir, bag, seed, config, out_csv, extra=()):
    case = load_case(case_dir)
    cmd = [program_path(OFFLINE), "--bag", bag, "--params", os.path.join(BENCHMARK_DATA, "params_diff.yaml"),
           "--map", os.path.join(case_dir, case["map"]), "--output", out_csv,
           "--initial-pose"] + [str(v) for v in case["initial_pose"]] + ["--set", f"random_seed={seed}"]
    for kv in list(CONFIGS[config]) + list(extra):
        cmd += ["--set", kv]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    kidnaps = int(re.search(r"kidnaps declared: (\d+)", out).group(1))
    recovered = re.search(r"recovered by hypotheses (\d+), cleared (\d+)", out)
    relations = load_relations(os.path.join(case_dir, case["relations"]))
    stamps, xs, ys, yaws = load_trajectory(out_csv)
    s = score(stamps, xs, ys, yaws, relations, max_dt=0.0005).as_dict()
    return {"kidnaps": kidnaps, "recovered": int(recovered.group(1)) if recovered else 0,
            "cleared": int(recovered.group(2)) if recovered else 0,
            "trans": s["trans_mean"], "rot": s["rot_mean_deg"]}


def cluttered_bag(case_dir, name, fraction, out_dir):
    bag = os.path.join(case_dir, load_case(case_dir)["bag"])
    if fraction == 0.0:
        return bag, 0.0
    path = os.path.join(out_dir, f"{name}_clutter{fraction:g}.bag")
    out = subprocess.run([sys.executable, os.path.join(TOOLS, "add_scan_clutter.py"), bag, path,
                          "--fraction", str(fraction)], check=True, capture_output=True, text=True).stdout
    share = float(re.search(r"([\d.]+) % of the beams shortened", out).group(1)) / 100.0
    return path, share


def drift(args):
    """Biased odometry, alphas right and too small: off vs default."""
    os.makedirs(args.out, exist_ok=True)
    print("| case | odom_alpha1-4 | `kidnap_detection: false` | default: kidnaps (recovered) per seed; error |")
    print("|---|---:|---|---|")
    for name in args.cases:
        case_dir = os.path.join(BENCHMARK_DATA, name)
        case = load_case(case_dir)
        bag = os.path.join(args.out, f"{name}_biased.bag")
        subprocess.run([sys.executable, os.path.join(TOOLS, "corrupt_odometry.py"), os.path.join(case_dir, case["bag"]),
                        bag, "--scale", "1.05", "--yaw-per-m", "0.03"], check=True, capture_output=True)
        for alpha in (0.05, 0.01):
            alphas = [f"odom_alpha{i}={alpha}" for i in range(1, 5)]
            cells = {}
            for config in ("off", "default"):
                rs = [run_case(case_dir, bag, seed, config,
                               os.path.join(args.out, f"{name}_drift_{alpha:g}_{config}_{seed}.csv"), alphas)
                      for seed in args.seeds]
                cells[config] = rs
            off, on = cells["off"], cells["default"]
            mean = lambda rs, k: sum(r[k] for r in rs) / len(rs)  # noqa: E731
            print(f"| {name} | {alpha:g} | {mean(off, 'trans'):.3f} m / {mean(off, 'rot'):.2f}° | "
                  f"{' '.join(str(r['kidnaps']) + ' (' + str(r['recovered']) + ')' for r in on)}; "
                  f"{mean(on, 'trans'):.3f} m / {mean(on, 'rot'):.2f}° |", flush=True)
        os.remove(bag)
    return 0


def plot(rows, path):
    plt = pyplot()
    cases = sorted({r["case"] for r in rows})
    fig, axes = plt.subplots(2, len(cases), figsize=(5.5 * len(cases), 7), squeeze=False)
    styles = {"off": ("k", "o", "kidnap_detection: false"), "default": ("tab:green", "s", "default (issue 12)"),
              "legacy": ("tab:red", "^", "before: scan fit 0.6 + global fallback")}
    for col, case in enumerate(cases):
        for config, (color, marker, label) in styles.items():
            sel = [r for r in rows if r["case"] == case and r["config"] == config]
            shares = sorted({r["share"] for r in sel})
            mean_k = [sum(r["kidnaps"] for r in sel if r["share"] == s) / max(1, sum(1 for r in sel if r["share"] == s))
                      for s in shares]
            mean_t = [sum(r["trans"] for r in sel if r["share"] == s) / max(1, sum(1 for r in sel if r["share"] == s))
                      for s in shares]
            x = [100 * s for s in shares]
            if config != "off":
                axes[0][col].plot(x, mean_k, color=color, marker=marker, label=label)
            axes[1][col].plot(x, mean_t, color=color, marker=marker, label=label)
        axes[0][col].set_title(f"{case}: KIDNAPPED declared (mean over seeds)")
        axes[0][col].set_ylabel("kidnaps per log")
        axes[1][col].set_title(f"{case}: relations error")
        axes[1][col].set_ylabel("translation error, mean (m)")
        axes[1][col].set_yscale("log")
        for ax in axes[:, col]:
            ax.set_xlabel("beams shortened by synthetic clutter (%)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    save_figure(fig, path, dpi=90)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", nargs="+", default=["intel", "aces"])
    ap.add_argument("--fractions", nargs="+", type=float, default=[0.0, 0.1, 0.2, 0.3, 0.4])
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2, 3])
    ap.add_argument("--configs", nargs="+", default=list(CONFIGS))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "kidnap_clutter"))
    ap.add_argument("--drift", action="store_true", help="biased odometry, alphas right and too small")
    args = ap.parse_args(argv)
    if not os.path.isdir(BENCHMARK_DATA):
        print(f"kidnap_clutter_experiment: {BENCHMARK_DATA} is missing (the shared benchmark data)", file=sys.stderr)
        return 2
    if args.drift:
        return drift(args)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for name in args.cases:
        case_dir = os.path.join(BENCHMARK_DATA, name)
        for fraction in args.fractions:
            bag, share = cluttered_bag(case_dir, name, fraction, args.out)
            for config in args.configs:
                for seed in args.seeds:
                    r = run_case(case_dir, bag, seed, config,
                                 os.path.join(args.out, f"{name}_{fraction:g}_{config}_{seed}.csv"))
                    r.update(case=name, fraction=fraction, share=share, config=config, seed=seed)
                    rows.append(r)
                    print(f"{name} clutter {100 * share:4.1f} % {config:8s} seed {seed}: {r['kidnaps']} kidnaps "
                          f"({r['recovered']} recovered, {r['cleared']} cleared), "
                          f"{r['trans']:.4f} m / {r['rot']:.2f} deg", flush=True)
            if bag.startswith(args.out):
                os.remove(bag)
    with open(os.path.join(args.out, "kidnap_clutter.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    plot(rows, os.path.join(args.out, "kidnap_clutter.png"))
    print("\n| case | beams shortened | config | kidnaps (seeds) | translation error | rotation error |")
    print("|---|---:|---|---|---:|---:|")
    for name in args.cases:
        for fraction in args.fractions:
            for config in args.configs:
                sel = [r for r in rows if r["case"] == name and r["fraction"] == fraction and r["config"] == config]
                if not sel:
                    continue
                k = " ".join(str(r["kidnaps"]) for r in sel)
                t = sum(r["trans"] for r in sel) / len(sel)
                rot = sum(r["rot"] for r in sel) / len(sel)
                print(f"| {name} | {100 * sel[0]['share']:.0f} % | {config} | {k} | {t:.4f} m | {rot:.2f}° |")
    print(f"\n{os.path.join(args.out, 'kidnap_clutter.png')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
