#!/usr/bin/env python3
"""The landmark plugin on the real benchmark logs (issue 13), with tag_amcl_offline.

  whole     every case x seed x configuration over the whole log: relations
            error (Kümmerle et al. 2009), worst error, CPU time in the filter
  corridor  a sub-range of a log where the robot drives along a corridor,
            odometry corrupted along the corridor (its translation along the
            corridor axis scaled by 1 + SCALE): along-corridor error against
            a reference trajectory (the plain filter on the uncorrupted log)
            and the relations inside the sub-range

Configurations: "off" (the laser alone) and any --config NAME=PLUGIN.yaml
[--config-set NAME:key=value ...] (the plugin's keys, lines only: a bag has no
omnicamera). Examples (from the repository root):

  /usr/bin/python3 tools/landmark_real_log_experiment.py whole \\
      --config slam=config/landmarks_slam.yaml --seeds 1 2 3 --output build/lm_whole
  /usr/bin/python3 tools/landmark_real_log_experiment.py corridor --case intel \\
      --start 1000 --duration 60 --scale 0.15 --config slam=config/landmarks_slam.yaml

Prints a Markdown table and writes OUTPUT/results.json. Exit 2 on bad input.
"""

import argparse
import json
import math
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import InputFileError, benchmark_case  # noqa: E402
from tag_amcl_tools.paths import BENCHMARK_DATA, ROOT  # noqa: E402
from tag_amcl_tools.programs import OFFLINE, program_path  # noqa: E402
from tag_amcl_tools.relations import load_relations, score  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402


def load_case(name):
    """A case of the shared benchmark data, by name."""
    return benchmark_case.load_case(os.path.join(BENCHMARK_DATA, name))


def parse_configs(configs, config_sets):
    """{"off": None, NAME: (plugin file, [key=value, ...])}"""
    out = {"off": None}
    for c in configs:
        if "=" not in c:
            raise InputFileError(f"--config expects NAME=PLUGIN.yaml, got '{c}'")
        name, path = c.split("=", 1)
        out[name] = (path, [])
    for s in config_sets:
        if ":" not in s or "=" not in s:
            raise InputFileError(f"--config-set expects NAME:key=value, got '{s}'")
        name, kv = s.split(":", 1)
        if name not in out or out[name] is None:
            raise InputFileError(f"--config-set {s}: no --config named '{name}'")
        out[name][1].append(kv)
    return out


def run_offline(bag, case, params, config, seed, output, initial_pose=None, extra=()):
    pose = initial_pose if initial_pose is not None else case["initial_pose"]
    cmd = [program_path(OFFLINE), "--bag", bag, "--params", params, "--map", os.path.join(case["dir"], case["map"]),
           "--initial-pose", *(repr(float(v)) for v in pose), "--output", output,
           "--set", f"random_seed={seed}", "--set", "kidnap_detection=false"]
    if config is not None:
        path, sets = config
        cmd += ["--landmarks", path]
        for kv in sets:
            cmd += ["--set", "landmarks." + kv]
    cmd += list(extra)
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}\n{result.stderr.strip()}")
    info = {}
    for line in result.stdout.splitlines():
        if line.startswith("filter updates:"):
            words = line.replace(",", " ").split()
            info["updates"] = int(words[2])
            info["cpu_s"] = float(words[6])
        elif line.startswith("landmarks:") and "updates" in line:
            words = line.replace(",", " ").split()
            info["hints"] = int(words[5])
    return info


def relation_score(traj_csv, relations_path, t_range=None):
    traj = load_trajectory(traj_csv)
    relations = load_relations(relations_path)
    if t_range is not None:
        keep = ((relations[:, 0] >= t_range[0]) & (relations[:, 0] <= t_range[1]) &
                (relations[:, 1] >= t_range[0]) & (relations[:, 1] <= t_range[1]))
        relations = relations[keep]
        if len(relations) == 0:
            return None
    return score(*traj, relations).as_dict()


# --- whole logs -----------------------------------------------------------------------------------

def whole(args, configs):
    rows = []
    for name in args.cases:
        case = load_case(name)
        bag = os.path.join(case["dir"], case["bag"])
        relations = os.path.join(case["dir"], case["relations"])
        for config_name, config in configs.items():
            for seed in args.seeds:
                out = os.path.join(args.output, f"{name}_{config_name}_{seed}.csv")
                info = run_offline(bag, case, args.params, config, seed, out)
                s = relation_score(out, relations)
                row = {"case": name, "config": config_name, "seed": seed, **info,
                       "trans": s["trans_mean"], "trans_max": s["trans_max"], "rot_deg": s["rot_mean_deg"],
                       "rot_max_deg": s["rot_max_deg"], "n_scored": s["n_scored"]}
                traj = load_trajectory(out)
                row["ms_per_update"] = 1e3 * info["cpu_s"] / max(1, info["updates"])
                rows.append(row)
                print(f"{name} {config_name} seed {seed}: {row['trans']:.4f} m / {row['rot_deg']:.3f} deg "
                      f"(max {row['trans_max']:.3f} m / {row['rot_max_deg']:.1f} deg), "
                      f"{row['ms_per_update']:.2f} ms/update, hints {row.get('hints', '-')}", flush=True)
    print()
    print("| case | config | seed | translation m | rotation deg | max m / deg | ms/update | hints |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['case']} | {r['config']} | {r['seed']} | {r['trans']:.4f} | {r['rot_deg']:.3f} | "
              f"{r['trans_max']:.2f} / {r['rot_max_deg']:.1f} | {r['ms_per_update']:.2f} | {r.get('hints', '-')} |")
    print()
    print("| case | config | translation mean over seeds (vs off) | rotation (vs off) |")
    print("|---|---|---|---|")
    for name in args.cases:
        base = [r for r in rows if r["case"] == name and r["config"] == "off"]
        bt = np.mean([r["trans"] for r in base]) if base else float("nan")
        br = np.mean([r["rot_deg"] for r in base]) if base else float("nan")
        for config_name in configs:
            sel = [r for r in rows if r["case"] == name and r["config"] == config_name]
            t = np.mean([r["trans"] for r in sel])
            ro = np.mean([r["rot_deg"] for r in sel])
            print(f"| {name} | {config_name} | {t:.4f} m ({100 * (t / bt - 1):+.1f} %) | "
                  f"{ro:.3f}° ({100 * (ro / br - 1):+.1f} %) |")
    return rows


# --- corridor sub-ranges --------------------------------------------------------------------------

def corrupt_bag(src, dst, t0, t1, scale):
    """Writes the scans, odometry and tf of [t0, t1] (absolute stamps) of src to dst with the
    odometry's translation along the corridor axis (odom frame: the direction from the first to
    the last odometry pose of the range) scaled by 1 + scale. Returns the axis angle (odom)."""
    import rosbag  # Debian's /usr/bin/python3

    odom = []
    with rosbag.Bag(src) as bag:
        for _, m, _ in bag.read_messages(topics=["/odom"]):
            t = m.header.stamp.to_sec()
            if t0 - 1.0 <= t <= t1 + 1.0:
                p = m.pose.pose.position
                odom.append((t, p.x, p.y))
    odom = np.array(odom)
    if len(odom) < 2:
        raise InputFileError(f"{src}: no odometry in [{t0}, {t1}]")
    inside = odom[(odom[:, 0] >= t0) & (odom[:, 0] <= t1)]
    d = inside[-1, 1:] - inside[0, 1:]
    axis = math.atan2(d[1], d[0])
    u = np.array([math.cos(axis), math.sin(axis)])
    origin = inside[0, 1:]

    def moved(x, y):
        p = np.array([x, y]) - origin
        p = p + scale * (p @ u) * u
        return p + origin

    with rosbag.Bag(src) as bag, rosbag.Bag(dst, "w") as out:
        for topic, m, stamp in bag.read_messages():
            t = stamp.to_sec()
            if topic == "/tf_static":
                out.write(topic, m, stamp)
                continue
            if not (t0 - 1.0 <= t <= t1 + 0.5):
                continue
            if topic == "/odom":
                p = m.pose.pose.position
                p.x, p.y = moved(p.x, p.y)
            elif topic == "/tf":
                for tr in m.transforms:
                    if tr.header.frame_id.strip("/") == "odom":
                        v = tr.transform.translation
                        v.x, v.y = moved(v.x, v.y)
            out.write(topic, m, stamp)
    return axis


def interpolate_pose(traj, t):
    stamps, x, y, yaw = traj
    k = int(np.clip(np.searchsorted(stamps, t), 1, len(stamps) - 1))
    f = (t - stamps[k - 1]) / max(1e-9, stamps[k] - stamps[k - 1])
    f = min(max(f, 0.0), 1.0)
    dyaw = math.atan2(math.sin(yaw[k] - yaw[k - 1]), math.cos(yaw[k] - yaw[k - 1]))
    return x[k - 1] + f * (x[k] - x[k - 1]), y[k - 1] + f * (y[k] - y[k - 1]), yaw[k - 1] + f * dyaw


def corridor(args, configs):
    case = load_case(args.case)
    bag = os.path.join(case["dir"], case["bag"])
    relations = os.path.join(case["dir"], case["relations"])
    first = case["first_scan_stamp"]
    t0, t1 = first + args.start, first + args.start + args.duration
    # The reference: the plain filter on the uncorrupted whole log.
    ref_csv = os.path.join(args.output, f"{args.case}_reference.csv")
    if not os.path.exists(ref_csv):
        run_offline(bag, case, args.params, None, 1, ref_csv)
    ref = load_trajectory(ref_csv)
    sub = os.path.join(args.output, f"{args.case}_{args.start:g}_{args.duration:g}_{args.scale:g}.bag")
    axis = corrupt_bag(bag, sub, t0, t1, args.scale)
    start_pose = interpolate_pose(ref, t0)
    rows = []
    for config_name, config in configs.items():
        for seed in args.seeds:
            out = os.path.join(args.output, f"corr_{args.case}_{args.start:g}_{config_name}_{seed}.csv")
            info = run_offline(sub, case, args.params, config, seed, out, initial_pose=start_pose,
                               extra=["--start", "0.9"])
            stamps, x, y, yaw = load_trajectory(out)
            keep = (stamps >= t0) & (stamps <= t1)
            along, across, dyaw = [], [], []
            for t, px, py, pa in zip(stamps[keep], x[keep], y[keep], yaw[keep]):
                rx, ry, ra = interpolate_pose(ref, t)
                # The corridor axis in the map: the reference's displacement over the range.
                along.append(None if False else (px - rx, py - ry))
                dyaw.append(math.degrees(math.atan2(math.sin(pa - ra), math.cos(pa - ra))))
            e = np.array(along)
            r0, r1 = interpolate_pose(ref, t0), interpolate_pose(ref, t1)
            map_axis = math.atan2(r1[1] - r0[1], r1[0] - r0[0])
            u = np.array([math.cos(map_axis), math.sin(map_axis)])
            a = e @ u
            c = e @ np.array([-u[1], u[0]])
            s = relation_score(out, relations, (t0, t1))
            row = {"config": config_name, "seed": seed, "along_mean_abs": float(np.mean(np.abs(a))),
                   "along_max_abs": float(np.max(np.abs(a))), "along_final": float(a[-1]),
                   "across_mean_abs": float(np.mean(np.abs(c))), "yaw_mean_abs_deg": float(np.mean(np.abs(dyaw))),
                   "relations": s, **info}
            rows.append(row)
            print(f"{config_name} seed {seed}: along |e| mean {row['along_mean_abs']:.3f} m, max "
                  f"{row['along_max_abs']:.3f} m, final {row['along_final']:+.3f} m; across {row['across_mean_abs']:.3f} m;"
                  f" yaw {row['yaw_mean_abs_deg']:.2f} deg; relations "
                  + (f"{s['trans_mean']:.3f} m / {s['rot_mean_deg']:.2f} deg (n {s['n_scored']})" if s else "none"),
                  flush=True)
    length = math.hypot(*(np.array(interpolate_pose(ref, t1)[:2]) - np.array(interpolate_pose(ref, t0)[:2])))
    print(f"\n{args.case} [{args.start:g}, {args.start + args.duration:g}] s: {length:.1f} m straight, odometry "
          f"{100 * args.scale:+.0f} % along the corridor (odom axis {math.degrees(axis):.1f} deg)")
    print("| config | along mean \\|e\\| m | along max \\|e\\| m | across mean m | yaw mean deg | relations in range m / deg |")
    print("|---|---|---|---|---|---|")
    for config_name in configs:
        sel = [r for r in rows if r["config"] == config_name]
        rel = [r["relations"] for r in sel if r["relations"]]
        relt = f"{np.mean([q['trans_mean'] for q in rel]):.3f} / {np.mean([q['rot_mean_deg'] for q in rel]):.2f}" if rel else "-"
        print(f"| {config_name} | {np.mean([r['along_mean_abs'] for r in sel]):.3f} | "
              f"{np.mean([r['along_max_abs'] for r in sel]):.3f} | {np.mean([r['across_mean_abs'] for r in sel]):.3f} | "
              f"{np.mean([r['yaw_mean_abs_deg'] for r in sel]):.2f} | {relt} |")
    return rows


# --- diagnosis: what the plugin measures at the plain filter's poses ------------------------------

# The gates of issue 13 opened: the plugin as it was before them (any valid estimate within
# main_direction_max_offset is a hint).
UNGATED = ["heading_gate=0.5235", "heading_max_second_peak=1.0", "heading_min_map_clarity=0.0",
           "heading_stand_down_after=1000000"]


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        data = np.loadtxt(f, delimiter=",", ndmin=2)
    return {h: data[:, k] for k, h in enumerate(header)}


def robust_sd(x):
    x = np.asarray(x)
    return float(1.4826 * np.median(np.abs(x - np.median(x))))


def diagnose(args, configs):
    out = {}
    for name in args.cases:
        case = load_case(name)
        bag = os.path.join(case["dir"], case["bag"])
        path, sets = configs.get(args.diagnose_config) or (os.path.join(ROOT, "config", "landmarks.yaml"), [])
        log = os.path.join(args.output, f"diag_{name}.csv")
        res = os.path.join(args.output, f"diag_{name}_residuals.csv")
        traj = os.path.join(args.output, f"diag_{name}_traj.csv")
        run_offline(bag, case, args.params, (path, sets + UNGATED + ["face_offset=0"]), 1, traj,
                    extra=["--landmark-observe-only", "--landmark-log", log, "--landmark-residuals", res])
        d = read_csv(log)
        r = read_csv(res)
        n = len(d["stamp"])
        valid = d["valid"] > 0
        off = np.abs(d["offset_deg"])
        would = valid  # every valid estimate was a hint before the gates (spread permitting)
        conc = (d["sx"] <= 0.5) & (d["sy"] <= 0.5) & (d["syaw"] <= math.radians(15)) & (d["syaw"] > math.radians(1))
        hint = would & conc
        amb = d["second_peak"] > 0.7
        unclear = d["map_clarity"] < 0.5
        long_lines = r["length"] >= 1.0
        dc = r["d_c"][long_lines]
        da = np.degrees(r["d_alpha"][long_lines])
        res_summary = {
            "updates": n,
            "valid_frac": float(np.mean(valid)),
            "hint_frac_old": float(np.mean(hint)),
            "syaw_median_deg": float(np.degrees(np.median(d["syaw"]))),
            "offset_abs_median_deg": float(np.median(off[valid])),
            "offset_abs_p90_deg": float(np.percentile(off[valid], 90)),
            "offset_gt5_frac_of_valid": float(np.mean(off[valid] > 5)),
            "offset_gt10_frac_of_valid": float(np.mean(off[valid] > 10)),
            "ambiguous_frac_of_valid": float(np.mean(amb[valid])),
            "offset_gt5_frac_if_ambiguous": float(np.mean(off[valid & amb] > 5)) if np.any(valid & amb) else float("nan"),
            "offset_gt5_frac_if_clear": float(np.mean(off[valid & ~amb & ~unclear] > 5)) if np.any(valid & ~amb & ~unclear) else float("nan"),
            "unclear_frac_of_valid": float(np.mean(unclear[valid])),
            "gated_frac": float(np.mean(valid & ~amb & ~unclear & (off <= 5))),
            "gated_offset_abs_median_deg": float(np.median(off[valid & ~amb & ~unclear & (off <= 5)])) if np.any(valid & ~amb & ~unclear & (off <= 5)) else float("nan"),
            "lines_per_update": float(np.mean(d["lines"])),
            "lines_associated_per_update": float(np.mean(d["lines_associated"])),
            "neff_before_median": float(np.median(d["neff_before"])),
            "neff_after_median": float(np.median(d["neff_after"])),
            "neff_ratio_median": float(np.median(d["neff_after"] / np.maximum(1.0, d["neff_before"]))),
            "degenerate_frac": float(np.mean(d["direction_ratio"] < 0.1)),
            "residual_lines": int(len(dc)),
            "dc_mean_mm": float(1e3 * np.mean(dc)), "dc_sd_mm": float(1e3 * np.std(dc)),
            "dc_robust_sd_mm": float(1e3 * robust_sd(dc)),
            "da_mean_deg": float(np.mean(da)), "da_sd_deg": float(np.std(da)), "da_robust_sd_deg": robust_sd(da),
            "reported_sd_c_median_mm": float(1e3 * np.median(r["sd_c"][long_lines])),
            "reported_sd_alpha_median_deg": float(np.degrees(np.median(r["sd_alpha"][long_lines]))),
        }
        out[name] = res_summary
        print(name, json.dumps(res_summary, indent=1), flush=True)
    return [out]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mode", choices=["whole", "corridor", "diagnose"])
    parser.add_argument("--diagnose-config", default="", help="diagnose: the --config NAME to measure (default config/landmarks.yaml)")
    parser.add_argument("--cases", nargs="+", default=["intel", "aces"])
    parser.add_argument("--case", default="intel", help="corridor: the case")
    parser.add_argument("--start", type=float, default=0.0, help="corridor: s after the first scan")
    parser.add_argument("--duration", type=float, default=60.0, help="corridor: s")
    parser.add_argument("--scale", type=float, default=0.15, help="corridor: along-corridor odometry error")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--params", default=os.path.join(BENCHMARK_DATA, "params_diff.yaml"))
    parser.add_argument("--config", action="append", default=[], metavar="NAME=PLUGIN.yaml")
    parser.add_argument("--config-set", action="append", default=[], metavar="NAME:KEY=VALUE")
    parser.add_argument("--output", default=os.path.join(ROOT, "build", "landmark_real_log"))
    args = parser.parse_args()
    try:
        configs = parse_configs(args.config, args.config_set)
        if not os.path.exists(program_path(OFFLINE)):
            raise InputFileError(f"{program_path(OFFLINE)}: not built (scripts/build.sh)")
        os.makedirs(args.output, exist_ok=True)
        rows = {"whole": whole, "corridor": corridor, "diagnose": diagnose}[args.mode](args, configs)
    except InputFileError as error:
        print(f"landmark_real_log_experiment: {error}", file=sys.stderr)
        return 2
    with open(os.path.join(args.output, f"results_{args.mode}.json"), "w") as f:
        json.dump({"args": vars(args), "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
