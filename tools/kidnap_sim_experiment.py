#!/usr/bin/env python3
"""The kidnap monitor on the simulator (issue 12): false alarms in clutter,
kidnaps with and without tags, over many seeds.

Runs tag_amcl_sim_run (config/robotino.yaml, defaults for everything else):

  clutter   scenarios/factory_clutter.yaml (people, pallets, a moved machine,
            an open door; none in the map), tracking from the true pose, one
            60 s run per seed: false KIDNAPPED per simulated minute, with the
            defaults, with the scan-fit test of before (fit 0.6 + fallback)
            and with kidnap_detection false
  blind     factory_kidnap_blind and factory_clutter_kidnap_blind (camera off
            after the kidnap): KIDNAPPED within 5 s of driving, recovered by
            the hypotheses, error at the end
  tags      factory_kidnap with the dual-tag seeding (camera 5 Hz): KIDNAPPED
            within 2 s, TRACKING again from the next seed
  clutter_tags  factory_clutter with the dual-tag seeding (people hide tags
            too): false KIDNAPPED with the tag seeds running

Writes OUT/kidnap_sim.csv, OUT/kidnap_sim.png and prints markdown tables.

    kidnap_sim_experiment.py [--seeds 20] [--clutter-seeds 60] [--out build/kidnap_sim]
"""

import argparse
import csv
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools.paths import ROOT  # noqa: E402
from tag_amcl_tools.programs import SIM_RUN, program_path  # noqa: E402
from tag_amcl_tools.sim_run import load_run  # noqa: E402

KIDNAP_T = 21.0
DRIVING_AGAIN_T = 23.0   # the kidnap's target is a path point the robot leaves at path time 42 s
LEGACY = ["kidnap_min_scan_fit=0.6", "kidnap_max_scan_conflict=1", "kidnap_recovery_particles=0",
          "kidnap_fallback_timeout=10", "kidnap_persistence_distance=0"]


def run(scenario, method, seed, out_csv, sets=(), camera_rate=None):
    cmd = [program_path(SIM_RUN), "--scenario", os.path.join(ROOT, "scenarios", scenario + ".yaml"),
           "--params", os.path.join(ROOT, "config", "robotino.yaml"), "--method", method,
           "--seed", str(seed), "--output", out_csv]
    if method == "proposed":
        cmd += ["--tag-params", os.path.join(ROOT, "config", "tag_localizer.yaml"),
                "--tag-map", os.path.join(ROOT, "config", "tags", "factory.yaml")]
    if camera_rate:
        cmd += ["--camera-rate", str(camera_rate)]
    for kv in sets:
        cmd += ["--set", kv]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return load_run(out_csv)


def summarize_kidnap(rows):
    """Detection and recovery times (s) and the final error of one run with one kidnap."""
    declared = next((r for r in rows if r["t"] >= KIDNAP_T and r["kidnap_declared"]), None)
    after = [r for r in rows if declared and r["t"] > declared["t"]]
    back = next((r for r in after if r["state"] == "TRACKING"), None)
    last = rows[-1]
    return {
        "detected_s": declared["t"] - KIDNAP_T if declared else float("nan"),
        "tracking_s": back["t"] - declared["t"] if back else float("nan"),
        "how": back["reason"][:40] if back else "",
        "final_err": last["pos_err"], "final_yaw_deg": math.degrees(last["yaw_err"]),
        "false_before": sum(1 for r in rows if r["t"] < KIDNAP_T and r["kidnap_declared"]),
        "global": sum(1 for r in rows if r["t"] >= KIDNAP_T and r["state"] == "GLOBAL"),
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds of the kidnap cases")
    ap.add_argument("--clutter-seeds", type=int, default=60, help="60 s cluttered runs (one per seed)")
    ap.add_argument("--tag-clutter-seeds", type=int, default=30, help="60 s cluttered runs with tag seeding")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "kidnap_sim"))
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    pool = ThreadPoolExecutor(args.jobs)
    results = []

    # 1. False alarms while driving through clutter.
    def clutter(seed, config):
        sets = {"legacy": LEGACY, "off": ["kidnap_detection=false"]}.get(config, ())
        rows = run("factory_clutter", "tracking", seed, os.path.join(args.out, f"clutter_{config}_{seed}.csv"), sets)
        upd = [r for r in rows if r["updated"]]
        return {"case": "clutter", "config": config, "seed": seed,
                "kidnaps": sum(r["kidnap_declared"] for r in rows),
                "minutes": (rows[-1]["t"] - rows[0]["t"]) / 60.0,
                "min_fit": min(r["scan_fit"] for r in upd),
                "max_conflict": max(r.get("scan_conflict", 0.0) for r in upd),
                "final_err": rows[-1]["pos_err"], "max_err": max(r["pos_err"] for r in rows)}
    jobs = [pool.submit(clutter, s, c) for c in ("default", "legacy", "off")
            for s in range(1, args.clutter_seeds + 1)]
    results += [j.result() for j in jobs]

    def clutter_tags(seed):
        rows = run("factory_clutter", "proposed", seed, os.path.join(args.out, f"clutter_tags_{seed}.csv"),
                   camera_rate=5.0)
        tracking = [r for r in rows if r["has_estimate"]]
        return {"case": "clutter_tags", "config": "default", "seed": seed,
                "kidnaps": sum(r["kidnap_declared"] for r in rows),
                "minutes": (rows[-1]["t"] - rows[0]["t"]) / 60.0,
                "corrections": sum(1 for r in rows if "a correction, not a kidnap" in r["reason"] and r["seed"] == "seeded"),
                "final_err": rows[-1]["pos_err"], "max_err": max(r["pos_err"] for r in tracking[5:])}
    jobs = [pool.submit(clutter_tags, s) for s in range(1, args.tag_clutter_seeds + 1)]
    results += [j.result() for j in jobs]

    # 2. Kidnaps without tags (with and without clutter), 3. with tags.
    def kidnap(case, scenario, method, seed, camera_rate=None):
        rows = run(scenario, method, seed, os.path.join(args.out, f"{case}_{seed}.csv"), camera_rate=camera_rate)
        r = summarize_kidnap(rows)
        r.update(case=case, config="default", seed=seed)
        return r
    jobs = [pool.submit(kidnap, "blind", "factory_kidnap_blind", "proposed", s, 5.0) for s in range(1, args.seeds + 1)]
    jobs += [pool.submit(kidnap, "blind_clutter", "factory_clutter_kidnap_blind", "proposed", s, 5.0)
             for s in range(1, args.seeds + 1)]
    jobs += [pool.submit(kidnap, "tags", "factory_kidnap", "proposed", s, 5.0) for s in range(1, args.seeds + 1)]
    results += [j.result() for j in jobs]

    keys = sorted({k for r in results for k in r})
    with open(os.path.join(args.out, "kidnap_sim.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(results)

    print("| cluttered driving (factory_clutter) | simulated minutes | false KIDNAPPED | runs with one | lowest fit fraction | highest scan conflict | worst error |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for config in ("default", "legacy", "off"):
        sel = [r for r in results if r["case"] == "clutter" and r["config"] == config]
        print(f"| {config} | {sum(r['minutes'] for r in sel):.0f} | {sum(r['kidnaps'] for r in sel)} | "
              f"{sum(1 for r in sel if r['kidnaps'])}/{len(sel)} | {min(r['min_fit'] for r in sel):.2f} | "
              f"{max(r['max_conflict'] for r in sel):.3f} | {max(r['max_err'] for r in sel):.3f} m |")
    sel = [r for r in results if r["case"] == "clutter_tags"]
    if sel:
        print(f"| default, with the dual-tag seeding | {sum(r['minutes'] for r in sel):.0f} | "
              f"{sum(r['kidnaps'] for r in sel)} | {sum(1 for r in sel if r['kidnaps'])}/{len(sel)} | | | "
              f"{max(r['max_err'] for r in sel):.3f} m ({sum(r['corrections'] for r in sel)} seed corrections) |")
    print()
    print("| kidnap case | seeds | detected (after the kidnap) median / max | within bound | TRACKING again median / max | ends within 0.1 m / 2° | GLOBAL | false before |")
    print("|---|---:|---|---:|---|---:|---:|---:|")
    bounds = {"blind": DRIVING_AGAIN_T - KIDNAP_T + 5.0, "blind_clutter": DRIVING_AGAIN_T - KIDNAP_T + 5.0, "tags": 2.0}
    for case in ("blind", "blind_clutter", "tags"):
        sel = [r for r in results if r["case"] == case]
        det = sorted(r["detected_s"] for r in sel if not math.isnan(r["detected_s"]))
        back = sorted(r["tracking_s"] for r in sel if not math.isnan(r["tracking_s"]))
        ok = sum(1 for r in sel if r["final_err"] <= 0.1 and r["final_yaw_deg"] <= 2.0)
        within = sum(1 for r in sel if not math.isnan(r["detected_s"]) and r["detected_s"] <= bounds[case])

        def med(v):
            return f"{v[len(v) // 2]:.2f} / {v[-1]:.2f} s" if v else "-"
        print(f"| {case} | {len(sel)} | {med(det)} | {within}/{len(sel)} (≤ {bounds[case]:.0f} s) | {med(back)} | "
              f"{ok}/{len(sel)} | {sum(r['global'] for r in sel)} | {sum(r['false_before'] for r in sel)} |")
    for r in results:
        if r["case"] in ("blind", "blind_clutter", "tags") and (math.isnan(r["detected_s"]) or r["final_err"] > 0.1):
            print(f"  {r['case']} seed {r['seed']}: detected {r['detected_s']:.2f} s, back {r['tracking_s']:.2f} s "
                  f"({r['how']}), final {r['final_err']:.3f} m / {r['final_yaw_deg']:.2f} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
