#!/usr/bin/env python3
"""Localize one benchmark case (a folder with case.yaml, its bag, map and
relations, see ../shared/data/README.md) with tag_amcl_offline, score it with
the relative-pose metric of Kümmerle et al. 2009 and draw the trajectory.

Writes OUTPUT_DIR/<case>_trajectory.csv, <case>_trajectory.png and
<case>_summary.json, and prints a short summary. Exit 2 on bad input.
"""

import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.benchmark_case import load_case  # noqa: E402
from tag_amcl_tools.paths import ROOT, TOOLS  # noqa: E402
from tag_amcl_tools.programs import OFFLINE, program_path  # noqa: E402
from tag_amcl_tools.relations import load_relations, score  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402


def parse_offline_summary(text):
    """The numbers tag_amcl_offline prints (scans, updates, final spread)."""
    summary = {}
    for line in text.splitlines():
        words = line.replace(",", " ").split()
        if line.startswith("scans:"):
            summary["scans"] = int(words[1])
        elif line.startswith("filter updates:"):
            summary["filter_updates"] = int(words[2])
            summary["seconds_in_filter"] = float(words[6])
        elif line.startswith("final:"):
            summary["final_particles"] = int(words[1])
            summary["final_sigma_x"] = float(words[5])
            summary["final_sigma_y"] = float(words[8])
            summary["final_sigma_yaw_deg"] = float(words[11])
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case_dir")
    parser.add_argument("--params", help="parameter YAML (default: CASE_DIR/../params_diff.yaml)")
    parser.add_argument("--output-dir", default=os.path.join(ROOT, "build", "demo"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a parameter (repeatable)")
    parser.add_argument("--offline", default=program_path(OFFLINE), help="tag_amcl_offline binary")
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args()

    try:
        case = load_case(args.case_dir)
        params = args.params or os.path.join(args.case_dir, "..", "params_diff.yaml")
        if not os.path.exists(args.offline):
            raise InputFileError(f"{args.offline}: not built (run scripts/build.sh)")
        os.makedirs(args.output_dir, exist_ok=True)
        name = case["name"]
        trajectory_csv = os.path.join(args.output_dir, f"{name}_trajectory.csv")
        command = [args.offline, "--bag", os.path.join(args.case_dir, case["bag"]),
                   "--params", params, "--map", os.path.join(args.case_dir, case["map"]),
                   "--initial-pose", *(str(v) for v in case["initial_pose"]),
                   "--output", trajectory_csv, "--set", f"random_seed={args.seed}"]
        for override in args.set:
            command += ["--set", override]
        started = time.time()
        run = subprocess.run(command, capture_output=True, text=True)
        wall = time.time() - started
        if run.returncode != 0:
            sys.stderr.write(run.stderr)
            return 1
        summary = {"case": name, "params": os.path.abspath(params), "seed": args.seed,
                   "overrides": args.set, "wall_seconds": round(wall, 2)}
        summary.update(parse_offline_summary(run.stdout))

        stamps, xs, ys, yaws = load_trajectory(trajectory_csv)
        result = score(stamps, xs, ys, yaws, load_relations(os.path.join(args.case_dir, case["relations"])),
                       max_dt=0.0005).as_dict()
        summary["relations"] = result
        with open(os.path.join(args.output_dir, f"{name}_summary.json"), "w") as out:
            json.dump(summary, out, indent=2)

        print(f"case {name}: {summary.get('scans')} scans, {summary.get('filter_updates')} filter updates, "
              f"{summary.get('seconds_in_filter', 0):.2f} s in the filter ({wall:.1f} s wall)")
        print(f"  final spread: sigma x {summary.get('final_sigma_x', 0):.3f} m, "
              f"y {summary.get('final_sigma_y', 0):.3f} m, yaw {summary.get('final_sigma_yaw_deg', 0):.2f} deg, "
              f"{summary.get('final_particles')} particles")
        print(f"  relations error ({result['n_scored']} of {result['n_total']} relations, Kümmerle et al. 2009): "
              f"{result['trans_mean']:.4f} ± {result['trans_std']:.4f} m, "
              f"{result['rot_mean_deg']:.3f} ± {result['rot_std_deg']:.3f} deg")
        print(f"  trajectory: {trajectory_csv}")
        if not args.no_plot:
            png = os.path.join(args.output_dir, f"{name}_trajectory.png")
            reference = os.path.join(args.case_dir, case.get("reference_trajectory_dense", ""))
            plot = [sys.executable, os.path.join(TOOLS, "plot_trajectory.py"),
                    os.path.join(args.case_dir, case["map"]), trajectory_csv, "--output", png,
                    "--title", f"tag_amcl on {name}: {result['trans_mean']:.3f} m / "
                               f"{result['rot_mean_deg']:.2f} deg relations error"]
            if os.path.isfile(reference):
                plot += ["--reference", reference]
            subprocess.run(plot, check=True)
            print(f"  figure: {png}")
    except InputFileError as error:
        print(f"localize_case: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
