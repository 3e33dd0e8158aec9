#!/usr/bin/env python3
"""The first paper's Fig. 19 experiment (§4.4) on rendered images.

Runs tag_amcl_tag_accuracy (src/apps/tag_amcl_tag_accuracy_main.cpp) on the
distance_sweep scenario: at each distance (camera 1..5 m from the wall
carrying two tags), N repetitions, each a newly rendered C920 image (new pixel
noise, the robot placed again with a small jitter) through the real AprilTag
detector, the tag pose estimator and the single-tag (eqs. 13-15), dual-tag
(eqs. 5-12) and multi-tag solvers. Then computes, per distance and method, the
mean and standard deviation of the x, y and yaw errors of the robot pose
(map frame; in distance_sweep map x is the viewing axis, y lateral) and of the
tags' measured normal yaw, and writes:

  OUTPUT_DIR/poses.csv, tags.csv    the program's per-repetition rows
  OUTPUT_DIR/extra_tags/...         the same with two more tags on the wall
                                    (y = +-0.9 m), for the multi-tag solver
  OUTPUT_DIR/summary.md             Markdown tables + the goal checks
  OUTPUT_DIR/summary.json           the same numbers
  OUTPUT_DIR/tag_accuracy.png       the figure, laid out like Fig. 19 (a-d)

--from-csv DIR skips the program and reads DIR/poses.csv and DIR/tags.csv.
Exit 2 on bad input, 1 when the program fails.
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
from collections import OrderedDict

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.paths import ROOT  # noqa: E402
from tag_amcl_tools.plots import pyplot, save_figure  # noqa: E402
from tag_amcl_tools.programs import TAG_ACCURACY, program_path  # noqa: E402

# The goals (issue 4, "What it must show").
GOAL_DUAL_YAW_STD_DEG = 0.5
GOAL_DUAL_POSITION_ERROR_M = 0.03
GOAL_SINGLE_OVER_DUAL = 3.0

# The second run: two more tags on the same wall, 1.8 m apart (seen from about
# 1.5 m on), so that the multi-tag solver has more than the pair to work with.
DEFAULT_EXTRA_TAGS = ["2,0,0.9,0.45,0", "3,0,-0.9,0.45,0"]
EXTRA_DIR = "extra_tags"
MULTI_EXTRA = "multi (extra tags)"


def wrap_angle(a):
    """Angle in radians wrapped into [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def mean_std(values):
    """Mean and sample standard deviation (n - 1; 0 for fewer than two values)."""
    n = len(values)
    if n == 0:
        return float("nan"), float("nan")
    mean = sum(values) / n
    if n < 2:
        return mean, 0.0
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))


def read_csv(path, required):
    try:
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as error:
        raise InputFileError(f"{path}: cannot read ({error.strerror})") from error
    if not rows:
        raise InputFileError(f"{path}: no rows")
    missing = [key for key in required if key not in rows[0]]
    if missing:
        raise InputFileError(f"{path}: missing column(s) {', '.join(missing)}")
    return rows


def number(row, key, path, line):
    try:
        return float(row[key])
    except (TypeError, ValueError) as error:
        raise InputFileError(f"{path}:{line}: column {key} is not a number ({row[key]!r})") from error


POSE_COLUMNS = ("distance", "repetition", "method", "ok", "true_x", "true_y", "true_yaw",
                "est_x", "est_y", "est_yaw")
TAG_COLUMNS = ("distance", "repetition", "id", "visible", "detected", "true_x", "true_y",
               "true_normal_yaw", "est_x", "est_y", "est_normal_yaw")


def load_pose_errors(path):
    """Rows of poses.csv with their errors: err_x, err_y (m), err_yaw_deg,
    err_pos (m) when solved, None otherwise."""
    out = []
    for line, row in enumerate(read_csv(path, POSE_COLUMNS), start=2):
        ok = row["ok"].strip() == "1"
        entry = {
            "distance": round(number(row, "distance", path, line), 3),
            "repetition": int(number(row, "repetition", path, line)),
            "method": row["method"],
            "ok": ok,
            "why_not": row.get("why_not", ""),
        }
        if ok:
            dx = number(row, "est_x", path, line) - number(row, "true_x", path, line)
            dy = number(row, "est_y", path, line) - number(row, "true_y", path, line)
            dyaw = wrap_angle(number(row, "est_yaw", path, line) - number(row, "true_yaw", path, line))
            if not all(math.isfinite(v) for v in (dx, dy, dyaw)):
                raise InputFileError(f"{path}:{line}: a solved row with a non-finite pose")
            entry.update(err_x=dx, err_y=dy, err_yaw_deg=math.degrees(dyaw), err_pos=math.hypot(dx, dy))
            # The solver's own (propagated) standard deviations, when written.
            for key in ("sigma_x", "sigma_y", "sigma_yaw"):
                if key in row:
                    entry[key] = number(row, key, path, line)
        out.append(entry)
    return out


def load_tag_errors(path):
    """Rows of tags.csv with the measured tag's errors in base_link:
    err_range (m, along the line of sight), err_lateral (m) and
    err_normal_yaw_deg when detected."""
    out = []
    for line, row in enumerate(read_csv(path, TAG_COLUMNS), start=2):
        detected = row["detected"].strip() == "1"
        entry = {
            "distance": round(number(row, "distance", path, line), 3),
            "repetition": int(number(row, "repetition", path, line)),
            "id": int(number(row, "id", path, line)),
            "visible": row["visible"].strip() == "1",
            "detected": detected,
        }
        if detected:
            tx, ty = number(row, "true_x", path, line), number(row, "true_y", path, line)
            ex, ey = number(row, "est_x", path, line), number(row, "est_y", path, line)
            true_range = math.hypot(tx, ty)
            ux, uy = tx / true_range, ty / true_range  # line of sight
            entry.update(
                err_range=(ex - tx) * ux + (ey - ty) * uy,
                err_lateral=-(ex - tx) * uy + (ey - ty) * ux,
                err_normal_yaw_deg=math.degrees(wrap_angle(
                    number(row, "est_normal_yaw", path, line) - number(row, "true_normal_yaw", path, line))),
            )
        out.append(entry)
    return out


def method_order(method):
    """single:<id> first (by id), then dual, then multi, then anything else."""
    if method.startswith("single:"):
        return (0, int(method.split(":", 1)[1]), method)
    return ({"dual": 1, "multi": 2, MULTI_EXTRA: 3}.get(method, 4), 0, method)


def method_label(method):
    if method.startswith("single:"):
        return "single (tag %s)" % method.split(":", 1)[1]
    return method


def summarize_poses(rows):
    """{method: {distance: stats}} with n, n_ok, mean/std of x, y (m) and yaw
    (deg) errors, and mean/max of the position error |(dx, dy)| (m)."""
    groups = {}
    for row in rows:
        groups.setdefault(row["method"], {}).setdefault(row["distance"], []).append(row)
    summary = OrderedDict()
    for method in sorted(groups, key=method_order):
        summary[method] = OrderedDict()
        for distance in sorted(groups[method]):
            group = groups[method][distance]
            solved = [r for r in group if r["ok"]]
            stats = {"n": len(group), "n_ok": len(solved)}
            for key in ("err_x", "err_y", "err_yaw_deg"):
                stats[key + "_mean"], stats[key + "_std"] = mean_std([r[key] for r in solved])
            positions = [r["err_pos"] for r in solved]
            stats["err_pos_mean"] = sum(positions) / len(positions) if positions else float("nan")
            stats["err_pos_max"] = max(positions) if positions else float("nan")
            sigmas = [r["sigma_yaw"] for r in solved if math.isfinite(r.get("sigma_yaw", float("nan")))]
            stats["solver_sigma_yaw_deg"] = math.degrees(sum(sigmas) / len(sigmas)) if sigmas else float("nan")
            reasons = sorted({r["why_not"] for r in group if not r["ok"] and r["why_not"]})
            stats["refusals"] = reasons
            summary[method][distance] = stats
    return summary


def summarize_tags(rows):
    """{tag id: {distance: stats}}: n_visible, n_detected, mean/std of the
    range, lateral (m) and normal-yaw (deg) errors of the measured tag."""
    groups = {}
    for row in rows:
        groups.setdefault(row["id"], {}).setdefault(row["distance"], []).append(row)
    summary = OrderedDict()
    for tag_id in sorted(groups):
        summary[tag_id] = OrderedDict()
        for distance in sorted(groups[tag_id]):
            group = groups[tag_id][distance]
            seen = [r for r in group if r["detected"]]
            stats = {"n": len(group), "n_visible": sum(r["visible"] for r in group), "n_detected": len(seen)}
            for key in ("err_range", "err_lateral", "err_normal_yaw_deg"):
                stats[key + "_mean"], stats[key + "_std"] = mean_std([r[key] for r in seen])
            summary[tag_id][distance] = stats
    return summary


def identical_methods(rows, a, b, tolerance=1e-9):
    """True when methods a and b gave the same pose (or the same refusal) in
    every repetition: the multi-tag solver with only two tags is the dual one."""
    by_key = {}
    for row in rows:
        if row["method"] in (a, b):
            by_key.setdefault((row["distance"], row["repetition"]), {})[row["method"]] = row
    if not by_key:
        return False
    for pair in by_key.values():
        if len(pair) != 2:
            return False
        ra, rb = pair[a], pair[b]
        if ra["ok"] != rb["ok"]:
            return False
        if ra["ok"] and any(abs(ra[k] - rb[k]) > tolerance for k in ("err_x", "err_y", "err_yaw_deg")):
            return False
    return True


def check_goals(summary):
    """The issue's three goals, each {goal, measured, passed}; the far
    distance is the largest one in the data."""
    checks = []
    dual = summary.get("dual")
    if not dual:
        return [{"goal": "dual-tag rows present", "measured": "none", "passed": False}]
    far = max(dual)
    worst = max(dual.items(), key=lambda item: item[1]["err_yaw_deg_std"])
    checks.append({
        "goal": "dual-tag yaw error std <= %.1f deg at every distance" % GOAL_DUAL_YAW_STD_DEG,
        "measured": "max %.3f deg (at %g m)" % (worst[1]["err_yaw_deg_std"], worst[0]),
        "passed": all(s["err_yaw_deg_std"] <= GOAL_DUAL_YAW_STD_DEG and s["n_ok"] > 0 for s in dual.values()),
    })
    far_dual = dual[far]
    checks.append({
        "goal": "dual-tag position error <= %.0f cm at %g m" % (GOAL_DUAL_POSITION_ERROR_M * 100, far),
        "measured": "mean %.2f cm, max %.2f cm (%d/%d solved)" % (
            far_dual["err_pos_mean"] * 100, far_dual["err_pos_max"] * 100, far_dual["n_ok"], far_dual["n"]),
        "passed": far_dual["n_ok"] > 0 and far_dual["err_pos_mean"] <= GOAL_DUAL_POSITION_ERROR_M,
    })
    for method, by_distance in summary.items():
        if not method.startswith("single:") or far not in by_distance or by_distance[far]["n_ok"] == 0:
            continue
        single = by_distance[far]
        ratio = single["err_pos_mean"] / far_dual["err_pos_mean"] if far_dual["err_pos_mean"] > 0 else float("inf")
        yaw_ratio = (single["err_yaw_deg_std"] / far_dual["err_yaw_deg_std"]
                     if far_dual["err_yaw_deg_std"] > 0 else float("inf"))
        checks.append({
            "goal": "%s position error >= %g x dual-tag at %g m" % (method_label(method), GOAL_SINGLE_OVER_DUAL, far),
            "measured": "%.2f cm / %.2f cm = %.1f x (yaw std %.2f deg / %.2f deg = %.1f x)" % (
                single["err_pos_mean"] * 100, far_dual["err_pos_mean"] * 100, ratio,
                single["err_yaw_deg_std"], far_dual["err_yaw_deg_std"], yaw_ratio),
            "passed": ratio >= GOAL_SINGLE_OVER_DUAL,
        })
    return checks


def pm(mean, std, scale=1.0, digits=2):
    if not math.isfinite(mean):
        return "-"
    return "%.*f ± %.*f" % (digits, mean * scale, digits, std * scale)


def markdown_tables(pose_summary, tag_summary, checks, multi_is_dual):
    lines = ["| distance (m) | method | solved | x error (cm) | y error (cm) | yaw error (°) "
             "| position error mean / max (cm) | solver's σ yaw (°) |",
             "|---|---|---|---|---|---|---|---|"]
    distances = sorted({d for by_distance in pose_summary.values() for d in by_distance})
    for distance in distances:
        for method, by_distance in pose_summary.items():
            if method == "multi" and multi_is_dual:
                continue
            s = by_distance.get(distance)
            if s is None:
                continue
            position = ("-" if s["n_ok"] == 0 else
                        "%.2f / %.2f" % (s["err_pos_mean"] * 100, s["err_pos_max"] * 100))
            solver_sigma = s["solver_sigma_yaw_deg"]
            lines.append("| %g | %s | %d/%d | %s | %s | %s | %s | %s |" % (
                distance, method_label(method), s["n_ok"], s["n"],
                pm(s["err_x_mean"], s["err_x_std"], 100), pm(s["err_y_mean"], s["err_y_std"], 100),
                pm(s["err_yaw_deg_mean"], s["err_yaw_deg_std"]), position,
                "%.2f" % solver_sigma if math.isfinite(solver_sigma) else "-"))
    lines.append("")
    lines.append("Errors are estimate − truth, mean ± sample standard deviation over the solved repetitions; "
                 "x is the map axis along the line of sight (positive: farther from the wall), y lateral. "
                 "The last column is the mean yaw standard deviation the solver claims (its propagated covariance).")
    if multi_is_dual:
        lines.append("The multi-tag solver gave exactly the dual-tag pose in every repetition "
                     "(with two tags it is the dual-tag solver), so it is not listed.")
    if MULTI_EXTRA in pose_summary:
        lines.append("%s: the multi-tag solver in a second run with two more tags on the wall "
                     "(default ids 2, 3 at y = ±0.9 m; out of view at 1 m), same seeds." % MULTI_EXTRA)
    lines.append("")
    lines.append("Measured tags (Fig. 19d): errors of the tag pose in base_link.")
    lines.append("")
    lines.append("| distance (m) | tag | detected / visible | normal yaw error (°) | range error (cm) | lateral error (cm) |")
    lines.append("|---|---|---|---|---|---|")
    for distance in distances:
        for tag_id, by_distance in tag_summary.items():
            s = by_distance.get(distance)
            if s is None:
                continue
            lines.append("| %g | %d | %d/%d | %s | %s | %s |" % (
                distance, tag_id, s["n_detected"], s["n_visible"],
                pm(s["err_normal_yaw_deg_mean"], s["err_normal_yaw_deg_std"]),
                pm(s["err_range_mean"], s["err_range_std"], 100), pm(s["err_lateral_mean"], s["err_lateral_std"], 100)))
    lines.append("")
    lines.append("| goal | measured | |")
    lines.append("|---|---|---|")
    for check in checks:
        lines.append("| %s | %s | %s |" % (check["goal"], check["measured"], "met" if check["passed"] else "NOT met"))
    return "\n".join(lines) + "\n"


def plot(pose_summary, tag_summary, multi_is_dual, path, title):
    plt = pyplot()

    methods = [m for m in pose_summary if not (m == "multi" and multi_is_dual)]
    styles = {"dual": ("tab:blue", "o"), "multi": ("tab:green", "^"), MULTI_EXTRA: ("tab:green", "^")}
    single_colors = ["tab:red", "tab:orange", "tab:purple", "tab:brown"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.2), sharex=True)
    panels = [("err_x", 100.0, "(a) x error (cm)"), ("err_y", 100.0, "(b) y error (cm)"),
              ("err_yaw_deg", 1.0, "(c) rotation error (°)")]
    n = len(methods)
    for (key, scale, label), ax in zip(panels, axes.flat):
        for k, method in enumerate(methods):
            by_distance = pose_summary[method]
            ds = [d for d in by_distance if by_distance[d]["n_ok"] > 0]
            if method.startswith("single:"):
                color, marker = single_colors[k % len(single_colors)], "s"
            else:
                color, marker = styles.get(method, ("tab:gray", "d"))
            offset = (k - (n - 1) / 2) * 0.06
            ax.errorbar([d + offset for d in ds], [by_distance[d][key + "_mean"] * scale for d in ds],
                        yerr=[by_distance[d][key + "_std"] * scale for d in ds], color=color, marker=marker,
                        capsize=3, linewidth=1.2, markersize=5, label=method_label(method))
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    ax = axes.flat[3]
    for k, (tag_id, by_distance) in enumerate(tag_summary.items()):
        ds = [d for d in by_distance if by_distance[d]["n_detected"] > 0]
        offset = (k - (len(tag_summary) - 1) / 2) * 0.06
        ax.errorbar([d + offset for d in ds], [by_distance[d]["err_normal_yaw_deg_mean"] for d in ds],
                    yerr=[by_distance[d]["err_normal_yaw_deg_std"] for d in ds],
                    color=single_colors[k % len(single_colors)], marker="s", capsize=3, linewidth=1.2,
                    markersize=5, label="tag %d" % tag_id)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    ax.set_ylabel("(d) tag's measured rotation error (°)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    axes.flat[0].legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("distance camera – tags (m)")
    fig.suptitle(title, fontsize=10)
    save_figure(fig, path, dpi=90)


def run_program(args, output_dir, extra_tags):
    if not os.path.exists(args.program):
        raise InputFileError(f"{args.program}: not built (TAG_AMCL_WS=... scripts/build.sh tag_amcl_tag_accuracy)")
    os.makedirs(output_dir, exist_ok=True)
    command = [args.program, "--scenario", args.scenario, "--output-dir", output_dir,
               "--repetitions", str(args.repetitions), "--jitter-xy", str(args.jitter_xy),
               "--jitter-yaw-deg", str(args.jitter_yaw_deg)]
    if args.distances:
        command += ["--distances", args.distances]
    if args.seed is not None:
        command += ["--seed", str(args.seed)]
    if args.tag_supersampling:
        command += ["--tag-supersampling", str(args.tag_supersampling)]
    if args.noise_sigma is not None:
        command += ["--noise-sigma", str(args.noise_sigma)]
    if args.no_refine_corners:
        command += ["--no-refine-corners"]
    for tag in extra_tags:
        command += ["--add-tag", tag]
    print("running:", " ".join(command), flush=True)
    start = time.monotonic()
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    seconds = time.monotonic() - start
    sys.stdout.write(result.stdout)
    sys.stderr.write(result.stderr)
    if result.returncode != 0:
        raise RuntimeError(f"{args.program} exited with {result.returncode}")
    return seconds


def load_runs(csv_dir):
    """The pair run (DIR/poses.csv, DIR/tags.csv: the scenario as it is) and,
    when present, the multi-tag rows of the run with the extra tags
    (DIR/extra_tags/poses.csv), renamed MULTI_EXTRA."""
    pose_rows = load_pose_errors(os.path.join(csv_dir, "poses.csv"))
    tag_rows = load_tag_errors(os.path.join(csv_dir, "tags.csv"))
    extra = os.path.join(csv_dir, EXTRA_DIR, "poses.csv")
    if os.path.exists(extra):
        for row in load_pose_errors(extra):
            if row["method"] == "multi":
                row["method"] = MULTI_EXTRA
                pose_rows.append(row)
    return pose_rows, tag_rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--program", default=program_path(TAG_ACCURACY), help="tag_amcl_tag_accuracy binary")
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenarios", "distance_sweep.yaml"))
    parser.add_argument("--output-dir", default=os.path.join(ROOT, "build", "experiments", "tag_accuracy"))
    parser.add_argument("--repetitions", type=int, default=30)
    parser.add_argument("--distances", help="comma-separated camera distances (m); default: the scenario's stops")
    parser.add_argument("--seed", type=int, help="default: the scenario's seed")
    parser.add_argument("--jitter-xy", type=float, default=0.02, help="m, uniform +- per repetition")
    parser.add_argument("--jitter-yaw-deg", type=float, default=1.0, help="deg, uniform +- per repetition")
    parser.add_argument("--extra-tag", action="append", metavar="ID,X,Y,Z,YAW_DEG",
                        help="a tag of the second run (repeatable; default: %s)" % " ".join(DEFAULT_EXTRA_TAGS))
    parser.add_argument("--no-extra-run", action="store_true", help="only the scenario's own tags")
    parser.add_argument("--tag-supersampling", type=int, help="override the scenario's (diagnostic)")
    parser.add_argument("--noise-sigma", type=float, help="override the scenario's pixel noise (diagnostic)")
    parser.add_argument("--no-refine-corners", action="store_true",
                        help="libapriltag's corners, no pattern alignment (the comparison)")
    parser.add_argument("--from-csv", metavar="DIR", help="read DIR/poses.csv and DIR/tags.csv, run nothing")
    parser.add_argument("--figure", help="PNG path (default OUTPUT_DIR/tag_accuracy.png)")
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args()

    start = time.monotonic()
    output_dir = os.path.abspath(args.output_dir)
    try:
        os.makedirs(output_dir, exist_ok=True)
        program_seconds = None
        csv_dir = args.from_csv
        if csv_dir is None:
            program_seconds = run_program(args, output_dir, [])
            if not args.no_extra_run:
                program_seconds += run_program(args, os.path.join(output_dir, EXTRA_DIR),
                                               args.extra_tag or DEFAULT_EXTRA_TAGS)
            csv_dir = output_dir
        pose_rows, tag_rows = load_runs(csv_dir)
    except InputFileError as error:
        print(f"tag_accuracy_experiment: {error}", file=sys.stderr)
        return 2
    except (RuntimeError, OSError) as error:
        print(f"tag_accuracy_experiment: {error}", file=sys.stderr)
        return 1

    pose_summary = summarize_poses(pose_rows)
    tag_summary = summarize_tags(tag_rows)
    multi_is_dual = identical_methods(pose_rows, "dual", "multi")
    checks = check_goals(pose_summary)
    table = markdown_tables(pose_summary, tag_summary, checks, multi_is_dual)
    with open(os.path.join(output_dir, "summary.md"), "w") as handle:
        handle.write(table)
    with open(os.path.join(output_dir, "summary.json"), "w") as handle:
        json.dump({"poses": {m: {str(d): s for d, s in v.items()} for m, v in pose_summary.items()},
                   "tags": {str(t): {str(d): s for d, s in v.items()} for t, v in tag_summary.items()},
                   "multi_is_dual": multi_is_dual, "goals": checks, "program_seconds": program_seconds},
                  handle, indent=1)
    if not args.no_plot:
        figure = args.figure or os.path.join(output_dir, "tag_accuracy.png")
        repetitions = max(s["n"] for v in pose_summary.values() for s in v.values())
        title = ("distance_sweep, rendered C920 1280x720 through libapriltag: mean ± std over %d repetitions"
                 % repetitions)
        if args.from_csv is None:
            title += "\nrobot placed again each time (±%g cm, ±%g°)" % (args.jitter_xy * 100, args.jitter_yaw_deg)
            if not args.no_extra_run:
                title += "; multi: two more tags (%s)" % ", ".join(
                    "id %s at y = %s m" % (t.split(",")[0], t.split(",")[2]) for t in args.extra_tag or DEFAULT_EXTRA_TAGS)
        plot(pose_summary, tag_summary, multi_is_dual, figure, title)
        print("figure:", figure)
    sys.stdout.write(table)
    if program_seconds is not None:
        print("program: %.1f s, total: %.1f s" % (program_seconds, time.monotonic() - start))
    print("tables:", os.path.join(output_dir, "summary.md"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
