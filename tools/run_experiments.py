#!/usr/bin/env python3
"""The first paper's experiments (§4.3, Fig. 13-17) on the simulator, plus the
kidnap and false-alarm runs, from one command (docs/experiments.md).

Every run is tag_amcl_sim_run (one CSV row per scan), at most two at a time:

  cases      factory and trap, classic vs proposed: particle variance in x and
             y and particle count at the path points P1..P8, pose error along
             the path (Fig. 14, 15, 17; the map view replaces Fig. 13 / 16)
  trap       the trap over --trap-seeds seeds: final pose within 0.2 m / 5 deg
  sweep      classic global localization in the factory vs max_particles
  kidnap     factory_kidnap and factory_kidnap_multi (four teleports): time to
             KIDNAPPED, from the next tag seed to TRACKING, final error
  nominal    --nominal-runs factory runs without kidnaps: false KIDNAPPED
             alarms and the monitor's margins (scan fit, spread, seeds)

Writes into --out (default build/experiments): runs/*/NAME.csv, one CSV and one
Markdown table per experiment, figures/exp_*.png, tables.md. With --docs the
PNGs also go to docs/figures/ and the tables into docs/experiments.md.

  tools/run_experiments.py                 # everything (about 15 min on 2 cores)
  tools/run_experiments.py --only cases,trap --docs
  tools/run_experiments.py --duration 3 --trap-seeds 1 --nominal-runs 1 ...   # tiny
"""

import argparse
import math
import os
import re
import shutil
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

import numpy as np  # noqa: E402

from tag_amcl_tools import experiment_figures as plots  # noqa: E402
from tag_amcl_tools import programs, tag_map  # noqa: E402
from tag_amcl_tools import scenario as scn  # noqa: E402
from tag_amcl_tools import sim_run_statistics as analysis  # noqa: E402
from tag_amcl_tools import sim_runner as runner  # noqa: E402
from tag_amcl_tools import tables as report  # noqa: E402
from tag_amcl_tools.paths import ROOT  # noqa: E402

EXPERIMENTS = ("cases", "trap", "sweep", "kidnap", "nominal")
CASE_METHODS = ("classic", "classic_prob", "proposed")
LABELS = {m: runner.METHODS[m]["label"] for m in runner.METHODS}
KIDNAP_COLUMNS = ["scenario", "seed", "kidnap", "t_kidnap", "detected", "detect_delay", "reason", "fell_back",
                  "first_seed_delay", "recovered", "track_after_seed", "recovery_delay", "fit_detect_threshold",
                  "end_state", "end_err_xy", "end_err_yaw_deg"]


def scenario_path(name):
    return os.path.join(ROOT, "scenarios", name + ".yaml")


def median(values):
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return statistics.median(values) if values else None


def maximum(values):
    values = [v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))]
    return max(values) if values else None


def median_slash_max(values, digits):
    """'median / max' of values (report.fmt with `digits` decimals)."""
    return "%s / %s" % (report.fmt(median(values), digits), report.fmt(maximum(values), digits))


class Context:
    def __init__(self, args):
        self.args = args
        self.out = os.path.abspath(args.out)
        self.figures = os.path.join(self.out, "figures")
        os.makedirs(self.figures, exist_ok=True)
        self.program = programs.find_program(programs.SIM_RUN, args.bin_dir)
        self.tag_params = runner.single_thread_tag_params(self.out)
        self.extra = dict(kv.split("=", 1) for kv in args.set)
        self.tables = {}   # name -> markdown
        self.figs = []     # PNG paths

    def run(self, name, subdir, scenario, method, seed, **kw):
        sc = scn.load(scenario_path(scenario))
        duration = self.args.duration
        if duration is not None:
            duration = min(duration, scn.duration(sc))
        return runner.Run(name, scenario_path(scenario), method, seed, camera_rate=self.args.camera_rate,
                          duration=duration, extra_set=dict(self.extra, **kw.get("extra", {})),
                          csv_dir=os.path.join(self.out, "runs", subdir))

    def execute(self, runs):
        runner.run_all(runs, self.program, self.tag_params, jobs=self.args.jobs, reuse=self.args.reuse)

    def table(self, name, title, markdown, rows=None):
        self.tables[name] = markdown
        report.write_md(os.path.join(self.out, name + ".md"), title, markdown)
        if rows is not None:
            report.write_csv(os.path.join(self.out, name + ".csv"), rows)

    def figure(self, name):
        path = os.path.join(self.figures, name + ".png")
        self.figs.append(path)
        return path


# --- cases: factory and trap, classic vs proposed ------------------------------------

def experiment_cases(ctx):
    worlds = ("factory", "trap")
    runs = {(w, m): ctx.run("%s_%s" % (w, m), "cases", w, m, 1) for w in worlds for m in CASE_METHODS}
    ctx.execute(list(runs.values()))
    for w in worlds:
        sc = scn.load(scenario_path(w))
        points = scn.path_points(sc)
        data = {m: analysis.RunData(runs[(w, m)].csv) for m in CASE_METHODS}
        by_method = {m: analysis.path_point_rows(data[m], points) for m in CASE_METHODS}
        rows = [dict(method=m, **r) for m in CASE_METHODS for r in by_method[m]]
        names = [p[0] for p in points]
        md = []
        for m in CASE_METHODS:
            rs = by_method[m]
            md.append(["**%s** var x (m²)" % LABELS[m]] + [report.sci(r["var_x"]) for r in rs])
            md.append(["var y (m²)"] + [report.sci(r["var_y"]) for r in rs])
            md.append(["particles"] + [str(r["particles"]) for r in rs])
            md.append(["error (m / deg)"] + ["%s / %s" % (report.fmt(r["err_xy"], 2), report.fmt(r["err_yaw_deg"], 1))
                                             for r in rs])
        summary = []
        for m in CASE_METHODS:
            d = data[m]
            fo = analysis.final_outcome(d)
            summary.append([LABELS[m], report.fmt(analysis.time_to_tracking(d), 2),
                            str(int(d.particles.max())), report.fmt(float(np.nanmean(d.particles)), 0),
                            report.fmt(fo["err_xy"], 3), report.fmt(fo["err_yaw_deg"], 1),
                            "yes" if fo["success"] else ("twin pose" if fo["twin"] else "no")])
        body = ("Path points %s (end of each hold), seed 1. Variances are the particle set's "
                "σ² after the last update.\n\n" % ", ".join(names))
        body += report.md_table(["%s" % w] + names, md)
        body += "\n" + report.md_table(["method", "first TRACKING (s)", "max particles", "mean particles",
                                        "final error (m)", "final yaw error (deg)", "within 0.2 m / 5°"], summary)
        ctx.table("%s_path_points" % w, "%s case: classic vs proposed at the path points" % w.capitalize(), body, rows)
        title = "%s case" % w
        plots.variance_at_points(ctx.figure("exp_%s_variance" % w),
                                 "%s: particle variance at the path points (paper Fig. %s)"
                                 % (title, "14" if w == "factory" else "17"), by_method, LABELS)
        plots.particles_at_points(ctx.figure("exp_%s_particles" % w),
                                  "%s: particles at the path points (paper Fig. 15%s)" % (title, "" if w == "factory" else ", for the trap"), by_method, LABELS)
        plots.error_along_path(ctx.figure("exp_%s_error" % w), "%s: pose error along the path" % title,
                               data, LABELS, points)
        tags = [(t[3], t[4]) for t in tag_map.tags_of(sc)]
        plots.paths_on_map(ctx.figure("exp_%s_paths" % w),
                           "%s: true path and estimates (paper Fig. %s)" % (title, "13" if w == "factory" else "16"),
                           scn.map_yaml(sc), data, LABELS, points, tags)


# --- trap over seeds ----------------------------------------------------------------------

def experiment_trap(ctx):
    seeds = range(1, ctx.args.trap_seeds + 1)
    runs = [ctx.run("trap_%s_seed%02d" % (m, s), "trap_seeds", "trap", m, s) for m in CASE_METHODS for s in seeds]
    ctx.execute(runs)
    outcomes = {m: [] for m in CASE_METHODS}
    rows = []
    for r in runs:
        o = analysis.final_outcome(analysis.RunData(r.csv))
        o.update(method=r.method, seed=r.seed)
        outcomes[r.method].append(o)
        rows.append(o)
    md = []
    for m in CASE_METHODS:
        os_ = outcomes[m]
        n = len(os_)
        ok = sum(o["success"] for o in os_)
        twin = sum(o["twin"] for o in os_)
        md.append([LABELS[m], "**%d/%d**" % (ok, n), "%d/%d" % (twin, n), "%d/%d" % (n - ok - twin, n),
                   report.fmt(median([o["err_xy"] for o in os_]), 3),
                   report.fmt(median([o["time_to_tracking"] for o in os_]), 2),
                   str(sum(1 for o in os_ if o["time_to_tracking"] is None))])
    body = ("Trap world, seeds 1..%d (simulator noise and filter seed), whole 60 s path; success = final "
            "pose within 0.2 m and 5° of the truth; twin = within 0.2 m / 5° of the truth turned 180° "
            "about the centre.\n\n" % ctx.args.trap_seeds)
    body += report.md_table(["method", "success", "twin pose", "other", "median final error (m)",
                             "median first TRACKING (s)", "never TRACKING"], md)
    ctx.table("trap_success", "Trap case over %d seeds" % ctx.args.trap_seeds, body, rows)
    plots.final_errors(ctx.figure("exp_trap_seeds"), "trap case: final error of each seed (twin at 180°)",
                       outcomes, LABELS)


# --- classic's particle count -------------------------------------------------------------

def experiment_sweep(ctx):
    seeds = range(1, ctx.args.sweep_seeds + 1)
    counts = (2000, 5000, 10000)
    runs = []
    for m in ("classic", "classic_prob"):
        for n in counts:
            for s in seeds:
                runs.append((m, n, ctx.run("factory_%s_max%d_seed%02d" % (m, n, s), "sweep", "factory", m, s,
                                           extra={"max_particles": n})))
    ctx.execute([r for _, _, r in runs])
    rows, md = [], []
    for m in ("classic", "classic_prob"):
        for n in counts:
            os_ = []
            for mm, nn, r in runs:
                if mm == m and nn == n:
                    o = analysis.final_outcome(analysis.RunData(r.csv))
                    o.update(method=m, max_particles=n, seed=r.seed)
                    os_.append(o)
                    rows.append(o)
            md.append([LABELS[m], str(n), "%d/%d" % (sum(o["success"] for o in os_), len(os_)),
                       report.fmt(median([o["time_to_tracking"] for o in os_]), 2),
                       report.fmt(median([o["err_xy"] for o in os_]), 3)])
    body = ("Factory world, classic global localization (uniform over the free space with max_particles, "
            "min_particles 500), seeds 1..%d; success = final pose within 0.2 m / 5°.\n\n" % ctx.args.sweep_seeds)
    body += report.md_table(["method", "max_particles", "success", "median first TRACKING (s)",
                             "median final error (m)"], md)
    ctx.table("classic_particles", "Classic global localization vs particle count (factory)", body, rows)


# --- kidnaps ------------------------------------------------------------------------------

def experiment_kidnap(ctx):
    seeds = range(1, ctx.args.kidnap_seeds + 1)
    runs = [ctx.run("%s_seed%02d" % (sc, s), "kidnap", sc, "proposed", s)
            for sc in ("factory_kidnap", "factory_kidnap_multi") for s in seeds]
    ctx.execute(runs)
    rows = []
    kidnapped_fits = []
    timeline = None
    for r in runs:
        sc = scn.load(r.scenario_path)
        times = [t for t in scn.kidnap_times(sc) if r.duration is None or t < r.duration]
        data = analysis.RunData(r.csv)
        for e in analysis.kidnap_events(data, times, ctx.persistence):
            e.update(scenario=sc["name"], seed=r.seed)
            rows.append(e)
        for k, tk in enumerate(times):
            t_end = times[k + 1] if k + 1 < len(times) else data.t[-1] + 1
            det = [i for i in range(len(data)) if tk <= data.t[i] < t_end and data.state[i] == "KIDNAPPED"]
            t_det = data.t[det[0]] if det else t_end
            sel = (data.t >= tk) & (data.t < t_det) & (data.updated > 0)
            kidnapped_fits += list(data.scan_fit[sel])
        if sc["name"] == "factory_kidnap_multi" and timeline is None:
            timeline = (data, times)
    ctx.kidnapped_fits = kidnapped_fits
    ctx.kidnap_rows = rows
    detected = [e for e in rows if e["detected"]]
    recovered = [e for e in rows if e["recovered"]]
    by_reason = {}
    for e in detected:
        kind = ("tag seeds" if "seed" in e["reason"] else "scan fit" if "fit" in e["reason"]
                else "spread" if "sigma" in e["reason"] or "spread" in e["reason"] else e["reason"])
        by_reason[kind] = by_reason.get(kind, 0) + 1
    final = [e for e in rows if e["kidnap"] == max(x["kidnap"] for x in rows if x["scenario"] == e["scenario"])]
    summary = [["kidnaps", str(len(rows))],
               ["detected (KIDNAPPED)", "%d/%d (%s)" % (len(detected), len(rows),
                                                        ", ".join("%s: %d" % kv for kv in sorted(by_reason.items())))],
               ["kidnap → KIDNAPPED, median / max (s)",
                median_slash_max([e["detect_delay"] for e in detected], 2)],
               ["KIDNAPPED → next tag seed (dual-tag sighting), median / max (s)",
                median_slash_max([e["first_seed_delay"] for e in detected], 2)],
               ["that tag seed → TRACKING, median / max (s)",
                median_slash_max([e["track_after_seed"] for e in recovered], 2)],
               ["kidnap → TRACKING, median / max (s)",
                median_slash_max([e["recovery_delay"] for e in recovered], 2)],
               ["recovered (TRACKING again)", "%d/%d" % (len(recovered), len(rows))],
               ["fell back to global localization", str(sum(1 for e in rows if e["fell_back"]))],
               ["error before the next kidnap / at the end, median / max (m)",
                median_slash_max([e["end_err_xy"] for e in rows], 3)],
               ["final error of each run, max (m / deg)",
                "%s / %s" % (report.fmt(maximum([e["end_err_xy"] for e in final]), 3),
                             report.fmt(maximum([e["end_err_yaw_deg"] for e in final]), 2))]]
    body = ("Proposed method, factory_kidnap (one kidnap at 21 s) and factory_kidnap_multi (four, at 12, 20, "
            "30, 45 s), seeds 1..%d each, camera %g Hz. Times are scan stamps (12.5 Hz); a tag seed is applied "
            "with the first scan after its frame, so 0.00 means on the same scan.\n\n"
            % (ctx.args.kidnap_seeds, ctx.args.camera_rate))
    body += report.md_table(["", "measured"], summary, align=["l", "l"])
    per = [[e["scenario"], str(e["seed"]), "K%d" % e["kidnap"], report.fmt(e["t_kidnap"], 1),
            report.fmt(e["detect_delay"], 2), report.fmt(e["first_seed_delay"], 2),
            report.fmt(e["track_after_seed"], 2), report.fmt(e["end_err_xy"], 3),
            report.fmt(e["fit_detect_threshold"], 2)]
           for e in rows if e["seed"] == 1]
    body += ("\nSeed 1, each kidnap (fit threshold: the lowest kidnap_min_scan_fit that would have "
             "detected it from the scan fit alone within %d updates):\n\n" % ctx.persistence)
    body += report.md_table(["scenario", "seed", "kidnap", "t (s)", "→ KIDNAPPED (s)", "→ next tag seed (s)",
                             "seed → TRACKING (s)", "error after (m)", "fit threshold"], per)
    ctx.table("kidnap", "Kidnaps in the factory", body, rows)
    report.write_csv(os.path.join(ctx.out, "kidnap.csv"), rows, KIDNAP_COLUMNS)
    if timeline is not None:
        plots.kidnap_timeline(ctx.figure("exp_kidnap"),
                              "factory_kidnap_multi, seed 1: position error and state (kidnaps K1..K4)", *timeline)


# --- false alarms -------------------------------------------------------------------------

def experiment_nominal(ctx):
    seeds = range(101, 101 + ctx.args.nominal_runs)
    runs = [ctx.run("factory_%s_seed%03d" % (m, s), "nominal", "factory", m, s)
            for m in ("proposed", "tracking") for s in seeds]
    ctx.execute(runs)
    rows = []
    nominal_fits = []
    for r in runs:
        data = analysis.RunData(r.csv)
        st = analysis.nominal_stats(data, ctx.persistence)
        st.update(method=r.method, seed=r.seed)
        rows.append(st)
        if r.method == "proposed":
            sel = (np.array(data.state) == "TRACKING") & (data.updated > 0)
            nominal_fits += list(data.scan_fit[sel])
    md = []
    for m in ("proposed", "tracking"):
        rs = [x for x in rows if x["method"] == m]
        alarms = sum(x["false_alarms"] for x in rs)
        md.append([LABELS[m], str(len(rs)), report.fmt(sum(x["duration"] for x in rs) / 60.0, 1),
                   report.fmt(sum(x["tracking_time"] for x in rs) / 60.0, 1), "**%d**" % alarms,
                   report.fmt(min((x["min_fit"] for x in rs if x["min_fit"] is not None), default=None), 3),
                   report.fmt(min((x["worst_fit"] for x in rs if x["worst_fit"] is not None), default=None), 3),
                   report.fmt(max((x["max_sigma"] for x in rs if x["max_sigma"] is not None), default=None), 3),
                   str(sum(x["inconsistent_seeds"] for x in rs)),
                   str(max((x["max_inconsistent_streak"] for x in rs), default=0)),
                   report.fmt(maximum([x["final_err_xy"] for x in rs]), 3)])
    p = ctx.monitor
    body = ("Factory world without kidnaps, seeds %d..%d, the whole 60 s path each; monitor settings: "
            "kidnap_persistence %s (and %s m), kidnapped_sigma_xy %s, kidnap_max_scan_conflict %s, "
            "kidnap_min_scan_fit %s (the legacy fit test; 0 = off), kidnap_scan_fit_distance %s, "
            "kidnap_seed_count %s. Worst fit = min over %s-update windows of the window's highest fit "
            "(a legacy kidnap_min_scan_fit at or below it would raise no alarm; docs/kidnap.md has the "
            "scan-conflict test that replaced it).\n\n"
            % (seeds[0], seeds[-1], p["kidnap_persistence"], p["kidnap_persistence_distance"],
               p["kidnapped_sigma_xy"], p["kidnap_max_scan_conflict"], p["kidnap_min_scan_fit"],
               p["kidnap_scan_fit_distance"], p["kidnap_seed_count"], p["kidnap_persistence"]))
    body += report.md_table(["method", "runs", "simulated min", "TRACKING min", "false KIDNAPPED", "min fit",
                             "worst fit", "max σxy (m)", "inconsistent seeds", "longest streak",
                             "max final error (m)"], md)
    alarms = [x for x in rows if x["false_alarms"]]
    if alarms:
        body += "\nFalse alarms:\n\n" + "".join("- %s seed %d: %s\n" % (x["method"], x["seed"], x["alarm_reasons"])
                                                for x in alarms)
    # Margins of the scan-fit test against the kidnaps (when both experiments ran).
    suggested = None
    krows = getattr(ctx, "kidnap_rows", None)
    if krows:
        need = [e["fit_detect_threshold"] for e in krows if e["fit_detect_threshold"] is not None]
        worst = min((x["worst_fit"] for x in rows if x["method"] == "proposed" and x["worst_fit"] is not None),
                    default=None)
        if need and worst is not None:
            hi = max(need)
            body += ("\nScan-fit margin: the kidnaps need kidnap_min_scan_fit above %.3f to be seen from the "
                     "scan fit alone (highest of %d kidnaps); nominal tracking stays at or above %.3f. "
                     % (hi, len(need), worst))
            if hi < worst:
                suggested = round(math.floor((hi + worst) / 2 / 0.05) * 0.05, 2)
                body += "Any value in between separates them (midpoint %.2f).\n" % suggested
            else:
                body += "They overlap: the scan fit alone cannot separate them.\n"
    ctx.table("false_alarms", "False KIDNAPPED alarms in nominal runs", body, rows)
    plots.scan_fit_distribution(ctx.figure("exp_scan_fit"),
                                "scan fit: nominal tracking vs after a kidnap (factory)", nominal_fits,
                                getattr(ctx, "kidnapped_fits", []), LEGACY_MIN_SCAN_FIT, suggested)


# --- main ---------------------------------------------------------------------------------

# The fit threshold the monitor used before issue 12 (now off by default), drawn
# for comparison in the scan-fit figure.
LEGACY_MIN_SCAN_FIT = 0.6


def monitor_params(extra):
    import yaml
    with open(os.path.join(ROOT, "config", "robotino.yaml")) as f:
        cfg = yaml.safe_load(f) or {}
    defaults = {"kidnap_persistence": 3, "kidnap_persistence_distance": 0.5, "kidnapped_sigma_xy": 0.5,
                "kidnap_max_scan_conflict": 0.25, "kidnap_min_scan_fit": 0.0,
                "kidnap_scan_fit_distance": 0.25, "kidnap_seed_count": 2}  # filter/kidnap_monitor.h
    return {k: extra.get(k, cfg.get(k, v)) for k, v in defaults.items()}


def update_docs(ctx):
    fig_dir = os.path.join(ROOT, "docs", "figures")
    os.makedirs(fig_dir, exist_ok=True)
    for path in ctx.figs:
        shutil.copy(path, os.path.join(fig_dir, os.path.basename(path)))
    doc = os.path.join(ROOT, "docs", "experiments.md")
    with open(doc) as f:
        text = f.read()
    for name, md in ctx.tables.items():
        pattern = re.compile(r"(<!-- BEGIN %s -->\n).*?(<!-- END %s -->)" % (name, name), re.S)
        if not pattern.search(text):
            print("docs/experiments.md has no <!-- BEGIN %s --> block: table not inserted" % name)
            continue
        text = pattern.sub(lambda m: m.group(1) + md + m.group(2), text)
    with open(doc, "w") as f:
        f.write(text)
    print("updated docs/experiments.md and %d figures in docs/figures/" % len(ctx.figs))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "experiments"), help="output directory")
    ap.add_argument("--only", default=",".join(EXPERIMENTS), help="comma-separated subset of " + ",".join(EXPERIMENTS))
    ap.add_argument("--docs", action="store_true", help="copy the PNGs to docs/figures and the tables into docs/experiments.md")
    ap.add_argument("--trap-seeds", type=int, default=20)
    ap.add_argument("--sweep-seeds", type=int, default=10)
    ap.add_argument("--kidnap-seeds", type=int, default=4)
    ap.add_argument("--nominal-runs", type=int, default=30, help="60 s factory runs without kidnaps")
    ap.add_argument("--duration", type=float, help="cap every run at S simulated seconds (quick checks)")
    ap.add_argument("--camera-rate", type=float, default=5.0, help="camera frames per s (tag detection)")
    ap.add_argument("--jobs", type=int, default=2, help="parallel runs (at most 2)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="tag_amcl_node parameter for every run (e.g. kidnap_min_scan_fit=0.6)")
    ap.add_argument("--reuse", action="store_true", help="keep the CSVs of runs already done")
    ap.add_argument("--bin-dir", help="where tag_amcl_sim_run is (default: $TAG_AMCL_WS or build/.ws devel)")
    args = ap.parse_args(argv)
    only = [x.strip() for x in args.only.split(",") if x.strip()]
    for x in only:
        if x not in EXPERIMENTS:
            ap.error("unknown experiment %r (choose from %s)" % (x, ", ".join(EXPERIMENTS)))
    if any("=" not in kv for kv in args.set):
        ap.error("--set expects KEY=VALUE")
    ctx = Context(args)
    ctx.monitor = monitor_params(ctx.extra)
    ctx.persistence = int(ctx.monitor["kidnap_persistence"])
    start = time.monotonic()
    for name in EXPERIMENTS:  # kidnap before nominal: the margins compare both
        if name in only:
            t0 = time.monotonic()
            print("%s ..." % name, flush=True)
            globals()["experiment_" + name](ctx)
            print("%s done in %.0f s" % (name, time.monotonic() - t0), flush=True)
    with open(os.path.join(ctx.out, "tables.md"), "w") as f:
        for name, md in ctx.tables.items():
            f.write("## %s\n\n%s\n" % (name, md))
    if args.docs:
        update_docs(ctx)
    print("wrote %s (%d tables, %d figures) in %.0f s" % (ctx.out, len(ctx.tables), len(ctx.figs),
                                                         time.monotonic() - start))
    return 0


if __name__ == "__main__":
    sys.exit(main())
