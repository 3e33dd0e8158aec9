"""tag_amcl_sim_run command lines for the experiments, run at most two at a time."""

import concurrent.futures
import os
import subprocess
import time

from tag_amcl_tools.paths import ROOT

MAX_JOBS = 2  # the machine's cores, shared: never more

# The compared configurations. Particle ranges as the paper's Fig. 15 (500 to
# 2000) for tracking; classic global localization draws max_particles
# uniformly (amcl's globalLocalization), so it gets amcl's default 5000
# (see the particle sweep: 2000 is not always enough with the sharp model).
# "classic" is amcl's own LiDAR setup (likelihood_field, 1 + sum p^3);
# "classic_prob" keeps config/robotino.yaml's likelihood_field_prob.
METHODS = {
    "classic": {"method": "classic", "label": "classic (amcl likelihood_field)",
                "set": {"min_particles": 500, "max_particles": 5000, "laser_model_type": "likelihood_field"}},
    "classic_prob": {"method": "classic", "label": "classic (likelihood_field_prob)",
                     "set": {"min_particles": 500, "max_particles": 5000}},
    "proposed": {"method": "proposed", "label": "proposed (dual tag)",
                 "set": {"min_particles": 500, "max_particles": 2000}},
    "tracking": {"method": "tracking", "label": "tracking (true start, LiDAR only)",
                 "set": {"min_particles": 500, "max_particles": 2000}},
}


def single_thread_tag_params(out_dir):
    """config/tag_localizer.yaml with the detector on one thread (two runs at a time = two cores)."""
    src = os.path.join(ROOT, "config", "tag_localizer.yaml")
    lines, done = [], False
    with open(src) as f:
        for line in f:
            if line.startswith("nthreads:"):
                line, done = "nthreads: 1               # run_experiments: one thread per run\n", True
            lines.append(line)
    if not done:
        lines.append("nthreads: 1\n")
    path = os.path.join(out_dir, "tag_localizer_1thread.yaml")
    with open(path, "w") as f:
        f.writelines(lines)
    return path


class Run:
    """One tag_amcl_sim_run invocation and where its CSV goes."""

    def __init__(self, name, scenario_path, method, seed, filter_seed=None, camera_rate=5.0,
                 duration=None, extra_set=None, csv_dir="."):
        self.name = name
        self.scenario_path = scenario_path
        self.method = method
        self.seed = seed
        self.filter_seed = seed if filter_seed is None else filter_seed
        self.camera_rate = camera_rate
        self.duration = duration
        self.set = dict(METHODS[method]["set"])
        self.set.update(extra_set or {})
        self.csv = os.path.join(csv_dir, name + ".csv")
        self.log = os.path.join(csv_dir, name + ".log")
        self.wall = None

    def tag_map(self):
        import yaml
        with open(self.scenario_path) as f:
            world = os.path.splitext(os.path.basename(yaml.safe_load(f)["world"]["map"]))[0]
        return os.path.join(ROOT, "config", "tags", world + ".yaml")

    def command(self, program, tag_params):
        cmd = [program, "--scenario", self.scenario_path,
               "--params", os.path.join(ROOT, "config", "robotino.yaml"),
               "--method", METHODS[self.method]["method"], "--seed", str(self.seed),
               "--filter-seed", str(self.filter_seed), "--output", self.csv]
        if METHODS[self.method]["method"] == "proposed":
            cmd += ["--tag-params", tag_params, "--tag-map", self.tag_map(),
                    "--camera-rate", "%g" % self.camera_rate]
        if self.duration is not None:
            cmd += ["--duration", "%g" % self.duration]
        for key in sorted(self.set):
            cmd += ["--set", "%s=%s" % (key, self.set[key])]
        return cmd


def run_all(runs, program, tag_params, jobs=MAX_JOBS, reuse=False, progress=print):
    """Runs every Run (at most min(jobs, 2) at a time); raises if one fails."""
    jobs = max(1, min(int(jobs), MAX_JOBS))
    todo = [r for r in runs if not (reuse and os.path.exists(r.csv) and os.path.exists(r.log))]
    if not todo:
        return
    for r in todo:
        os.makedirs(os.path.dirname(r.csv), exist_ok=True)
    start = time.monotonic()

    def one(r):
        t0 = time.monotonic()
        cmd = r.command(program, tag_params)
        done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        r.wall = time.monotonic() - t0
        if done.returncode != 0:
            raise RuntimeError("%s failed (%d):\n%s\n%s" % (r.name, done.returncode, " ".join(cmd), done.stdout))
        with open(r.log, "w") as f:
            f.write(" ".join(cmd) + "\n" + done.stdout)
        return r

    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(one, r) for r in todo]
        for k, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            r = fut.result()
            progress("  [%d/%d] %s (%.1f s, %.0f s so far)" % (k, len(todo), r.name, r.wall,
                                                             time.monotonic() - start))
