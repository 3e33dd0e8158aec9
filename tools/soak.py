#!/usr/bin/env python3
"""Soak runs (issue 14, item 3): the system for hours, sampled every second.

  sim    tag_amcl_sim_node live at RATE x real time on the factory looped for
         HOURS simulated hours (a lap of the 60 s path, then back to its
         start; a kidnap every 10 min: a jump 19 s ahead along the path, to
         a place with tags in view), tag_localizer_node, tag_amcl_node with
         config/robotino.yaml and the landmark plugin (laser lines).
  intel  the real Intel log played LOOPS times through tag_amcl_node
         (params_diff.yaml, the case's start pose), `rosbag play --clock -r
         RATE`: time jumps back at each loop, the node restarts its filter.

Each second (wall): RSS (VmRSS) and CPU seconds (utime + stime) of every
node, the scans seen on /scan and those processed (a map -> odom stamped
with the scan's stamp), ROS time. Checked: RSS growth after the first
10 simulated minutes (MiB per simulated hour, least squares), CPU per
processed scan (first vs last 10 % of the run), scans dropped while the
node had an estimate, every kidnap KIDNAPPED within 30 s and TRACKING near
the truth within 60 s, KIDNAPPED at no other time, amcl_pose never NaN.
Writes OUTPUT/{samples.csv, summary.json, soak.png} and prints a summary.

  tools/soak.sh sim --hours 2 --rate 5 --output build/soak_sim
  tools/soak.sh intel --loops 5 --rate 20 --output build/soak_intel
"""

import argparse
import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time

import yaml

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools.benchmark_case import load_case  # noqa: E402
from tag_amcl_tools.paths import BENCHMARK_DATA, ROOT  # noqa: E402
from tag_amcl_tools.plots import pyplot, save_figure  # noqa: E402
from tag_amcl_tools.programs import program_path  # noqa: E402

CLK_TCK = os.sysconf("SC_CLK_TCK")
KIDNAP_EVERY = 600.0  # s of simulated time
KIDNAP_DETECT_WITHIN = 30.0
KIDNAP_RECOVER_WITHIN = 60.0
RECOVERED_XY = 0.2  # m


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def program(name):
    path = program_path(name)
    if not os.path.exists(path):
        sys.exit(f"soak: {path} is not built (scripts/build.sh)")
    return path


def proc_sample(pid):
    """(RSS KiB, CPU s) of a live process, or None."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / CLK_TCK
        with open(f"/proc/{pid}/status") as f:
            rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
        return rss, cpu
    except (OSError, StopIteration, IndexError, ValueError):
        return None


def soak_scenario(hours, directory):
    """The factory looped for `hours`, a kidnap every 10 min; absolute paths."""
    source = os.path.join(ROOT, "scenarios", "factory.yaml")
    with open(source) as f:
        scenario = yaml.safe_load(f)
    here = os.path.dirname(source)
    scenario["world"]["map"] = os.path.normpath(os.path.join(here, scenario["world"]["map"]))
    for camera in ("camera", "omnicam"):
        cal = scenario["sensors"][camera]["calibration"]
        scenario["sensors"][camera]["calibration"] = os.path.normpath(os.path.join(here, cal))
    scenario["sensors"]["camera"]["rate"] = 5.0  # CPU: the detector's cost is not what is soaked
    lap = scenario["robot"]["waypoints"]
    lap_time = float(lap[-1][0]) + 3.0  # back to the lap's start in 3 s
    # A kidnap every 10 min, each at lap time 21 s (driving from M2 to M3) to
    # 19 s further along the path (facing M5: factory_kidnap). A jump moves
    # the path's clock ahead for good, so each one adds 19 s to the offset.
    kidnaps, events, offset, t = [], [], 0.0, KIDNAP_EVERY
    while t < hours * 3600.0 - 60.0:
        path_time = t + offset
        at_path = math.floor(path_time / lap_time) * lap_time + 21.0
        if at_path < path_time:
            at_path += lap_time
        kidnaps.append(at_path - offset)
        events.append({"type": "kidnap", "t": at_path - offset, "path_time": at_path + 19.0})
        offset += 19.0
        t += KIDNAP_EVERY
    waypoints = []
    laps = int(math.ceil((hours * 3600.0 + offset) / lap_time)) + 1
    for k in range(laps):
        for tw, x, y, yaw in lap:
            waypoints.append([k * lap_time + float(tw), x, y, yaw])
    scenario["robot"]["waypoints"] = waypoints
    scenario["duration"] = hours * 3600.0
    scenario["name"] = "factory_soak"
    scenario["events"] = events
    path = os.path.join(directory, "factory_soak.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(scenario, f)
    return path, kidnaps


class Monitor:
    """Counts and logs what the nodes publish (a rospy node in this process)."""

    def __init__(self, truth):
        import rospy
        from geometry_msgs.msg import PoseWithCovarianceStamped
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import LaserScan
        from tag_amcl.msg import LocalizationStatus
        from tf2_msgs.msg import TFMessage
        self.rospy = rospy
        self.lock = threading.Lock()
        self.scans = {}  # stamp ns -> had an estimate when it came (a pose was published before)
        self.processed = set()
        self.have_estimate = False
        self.totals = [0, 0, 0]
        self.nan_poses = 0
        self.poses = 0
        self.states = []  # (ros time, state name, reason)
        self.truth = []  # (t, x, y)
        self.errors = []  # (t, xy error)
        rospy.Subscriber("/scan", LaserScan, self._scan, queue_size=1000)
        rospy.Subscriber("/tf", TFMessage, self._tf, queue_size=1000)
        rospy.Subscriber("/amcl_pose", PoseWithCovarianceStamped, self._pose, queue_size=1000)
        rospy.Subscriber("/tag_amcl/status", LocalizationStatus, self._status, queue_size=1000)
        if truth:
            rospy.Subscriber("/ground_truth", Odometry, self._truth, queue_size=1000)

    def _scan(self, msg):
        with self.lock:
            self.scans[msg.header.stamp.to_nsec()] = self.have_estimate

    def _tf(self, msg):
        with self.lock:
            for t in msg.transforms:
                if t.child_frame_id.lstrip("/") == "odom":
                    self.processed.add(t.header.stamp.to_nsec())  # one is the scan's stamp

    def _pose(self, msg):
        p = msg.pose.pose.position
        with self.lock:
            self.poses += 1
            self.have_estimate = True
            if not all(math.isfinite(v) for v in (p.x, p.y, msg.pose.pose.orientation.z)):
                self.nan_poses += 1
                return
            if self.truth:
                t = msg.header.stamp.to_sec()
                near = min(self.truth[-50:], key=lambda q: abs(q[0] - t))
                if abs(near[0] - t) < 0.05:
                    self.errors.append((t, math.hypot(p.x - near[1], p.y - near[2])))

    def _status(self, msg):
        with self.lock:
            if not self.states or self.states[-1][1] != msg.state_name:
                self.states.append((msg.header.stamp.to_sec(), msg.state_name, msg.reason))

    def _truth(self, msg):
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), msg.pose.pose.position.x, msg.pose.pose.position.y))
            if len(self.truth) > 5000:
                del self.truth[:1000]

    def time_jumped(self):
        """A replayed log starts again: its stamps repeat, so the counts so far are set aside."""
        with self.lock:
            seen, done, dropped = self._counts()
            self.totals = [a + b for a, b in zip(self.totals, (seen, done, dropped))]
            self.scans.clear()
            self.processed.clear()
            self.have_estimate = False

    def _counts(self):
        seen = len(self.scans)
        done = sum(1 for k in self.scans if k in self.processed)
        dropped = sum(1 for k, est in self.scans.items() if est and k not in self.processed)
        return seen, done, dropped

    def counts(self):
        """Scans seen, processed, and dropped while the node had an estimate, over the whole run."""
        with self.lock:
            return tuple(a + b for a, b in zip(self.totals, self._counts()))


class System:
    """roscore on its own port and the programs, stopped together."""

    def __init__(self, output):
        self.output = output
        self.port = free_port()
        os.environ["ROS_MASTER_URI"] = f"http://localhost:{self.port}"
        self.processes = {}
        self.master = self.start("roscore", ["roscore", "-p", str(self.port)])
        import rosgraph
        deadline = time.monotonic() + 30.0
        while not rosgraph.is_master_online():
            if time.monotonic() > deadline:
                sys.exit("soak: roscore did not come up")
            time.sleep(0.2)

    def start(self, name, command):
        log = open(os.path.join(self.output, name + ".log"), "w")
        p = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                             start_new_session=True)
        self.processes[name] = p
        return p

    def node(self, name, executable, params, args=()):
        import rospy
        rospy.set_param("/" + name, params)
        return self.start(name, [program(executable), "__name:=" + name, *args])

    def stop(self):
        for name, p in reversed(list(self.processes.items())):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGINT)
                try:
                    p.wait(15)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)


def wait_subscribed(node, topics, timeout=60.0):
    """Until `node` subscribes to every topic (a bag played earlier loses its /tf_static)."""
    import rosgraph
    master = rosgraph.Master("/soak_monitor")
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        _, subscribers, _ = master.getSystemState()
        have = {t for t, nodes in subscribers if node in nodes}
        if all(t in have for t in topics):
            return
        time.sleep(0.2)
    sys.exit(f"soak: {node} did not subscribe to {topics} within {timeout:.0f} s")


def sample_loop(system, monitor, nodes, samples, stop, period=1.0):
    import rospy
    while not stop.is_set():
        row = {"wall": time.monotonic(), "ros": rospy.Time.now().to_sec()}
        row["scans_seen"], row["scans_processed"], row["scans_dropped"] = monitor.counts()
        for name in nodes:
            s = proc_sample(system.processes[name].pid)
            row[name + "_rss_kib"], row[name + "_cpu_s"] = s if s else (float("nan"), float("nan"))
        samples.append(row)
        stop.wait(period)


def rss_growth_mib_per_hour(samples, node, skip_s, time_key):
    pts = [(r[time_key], r[node + "_rss_kib"]) for r in samples
           if r[time_key] - samples[0][time_key] >= skip_s and math.isfinite(r[node + "_rss_kib"])]
    if len(pts) < 10:
        return float("nan")
    n = len(pts)
    mt = sum(p[0] for p in pts) / n
    mr = sum(p[1] for p in pts) / n
    slope = sum((p[0] - mt) * (p[1] - mr) for p in pts) / max(1e-9, sum((p[0] - mt) ** 2 for p in pts))
    return slope * 3600.0 / 1024.0


def cpu_per_scan_ms(samples, node, first, last):
    def window(rows):
        if len(rows) < 2:
            return float("nan")
        scans = rows[-1]["scans_processed"] - rows[0]["scans_processed"]
        return 1e3 * (rows[-1][node + "_cpu_s"] - rows[0][node + "_cpu_s"]) / max(1, scans)
    n = len(samples)
    k = max(2, n // 10)
    return window(samples[:k]) if first else window(samples[-k:])


def plot(samples, nodes, path, time_key, title):
    plt = pyplot()
    t0 = samples[0][time_key]
    t = [(r[time_key] - t0) / 60.0 for r in samples]
    fig, (a, b) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for node in nodes:
        a.plot(t, [r[node + "_rss_kib"] / 1024.0 for r in samples], label=node)
    a.set_ylabel("RSS (MiB)")
    a.legend()
    a.grid(alpha=0.3)
    a.set_title(title)
    # CPU per processed scan, per minute of samples.
    step = 60
    for node in nodes:
        xs, ys = [], []
        for i in range(step, len(samples), step):
            r0, r1 = samples[i - step], samples[i]
            scans = r1["scans_processed"] - r0["scans_processed"]
            if scans > 0:
                xs.append(t[i])
                ys.append(1e3 * (r1[node + "_cpu_s"] - r0[node + "_cpu_s"]) / scans)
        b.plot(xs, ys, label=node)
    b.set_ylabel("CPU per processed scan (ms)")
    b.set_xlabel("simulated minutes" if time_key == "ros" else "wall minutes")
    b.legend()
    b.grid(alpha=0.3)
    save_figure(fig, path, dpi=90)


def run_sim(args):
    scenario, kidnaps = soak_scenario(args.hours, args.output)
    system = System(args.output)
    import rospy
    rospy.set_param("/use_sim_time", True)
    with open(os.path.join(ROOT, "config", "robotino.yaml")) as f:
        amcl = yaml.safe_load(f)
    with open(os.path.join(ROOT, "config", "landmarks.yaml")) as f:
        amcl.update(yaml.safe_load(f))
    amcl["landmarks"]["use_omnicam"] = False  # lines only: rendering the omnicamera at 5x is not the soak
    amcl["map_file"] = os.path.join(ROOT, "maps", "factory.yaml")
    with open(os.path.join(ROOT, "config", "tag_localizer.yaml")) as f:
        tags = yaml.safe_load(f)
    tags["tag_map"] = os.path.join(ROOT, "config", "tags", "factory.yaml")
    try:
        system.node("tag_amcl", "tag_amcl_node", amcl)
        system.node("tag_localizer", "tag_localizer_node", tags, ["image:=camera/image_raw"])
        rospy.init_node("soak_monitor", disable_signals=True)
        monitor = Monitor(truth=True)
        wait_subscribed("/tag_amcl", ["/scan", "/tf", "/tf_static"])
        wait_subscribed("/tag_localizer", ["/camera/image_raw"])
        system.node("tag_amcl_sim", "tag_amcl_sim_node",
                    {"scenario": scenario, "rate_factor": args.rate, "omnicam": False, "stop_at_end": True})
        nodes = ["tag_amcl", "tag_localizer", "tag_amcl_sim"]
        samples, stop = [], threading.Event()
        sampler = threading.Thread(target=sample_loop, args=(system, monitor, nodes, samples, stop), daemon=True)
        sampler.start()
        end = args.hours * 3600.0
        last_print = 0.0
        while system.processes["tag_amcl_sim"].poll() is None:
            time.sleep(1.0)
            if samples and time.monotonic() - last_print > 60.0:
                last_print = time.monotonic()
                r = samples[-1]
                print(f"soak sim: {r['ros'] - 1000.0:7.0f} / {end:.0f} s simulated, scans {r['scans_processed']}, "
                      f"dropped {r['scans_dropped']}, tag_amcl RSS {r['tag_amcl_rss_kib']} KiB", flush=True)
        stop.set()
        sampler.join()
        alive = {n: system.processes[n].poll() is None for n in ("tag_amcl", "tag_localizer")}
    finally:
        system.stop()
    start_time = 1000.0  # the scenario's start_time
    return summarize(args, samples, nodes, monitor, "ros", alive,
                     kidnaps=[start_time + k for k in kidnaps], title=f"factory soak, {args.hours} h at {args.rate}x")


def run_intel(args):
    case = load_case(os.path.join(BENCHMARK_DATA, "intel"))
    with open(os.path.join(BENCHMARK_DATA, "params_diff.yaml")) as f:
        params = yaml.safe_load(f)
    params["map_file"] = os.path.join(BENCHMARK_DATA, "intel", case["map"])
    params["initial_pose_x"], params["initial_pose_y"], params["initial_pose_a"] = case["initial_pose"]
    bag = os.path.join(BENCHMARK_DATA, "intel", case["bag"])
    if not os.path.exists(bag):
        sys.exit(f"soak: {bag} is missing (../shared/data)")
    system = System(args.output)
    import rospy
    rospy.set_param("/use_sim_time", True)
    try:
        system.node("tag_amcl", "tag_amcl_node", params)
        rospy.init_node("soak_monitor", disable_signals=True)
        monitor = Monitor(truth=False)
        wait_subscribed("/tag_amcl", ["/scan", "/tf", "/tf_static"])
        nodes = ["tag_amcl"]
        samples, stop = [], threading.Event()
        sampler = threading.Thread(target=sample_loop, args=(system, monitor, nodes, samples, stop), daemon=True)
        sampler.start()
        for loop in range(args.loops):
            monitor.time_jumped()
            # -d: after advertising, time for the node to connect before the first
            # message (the bag's /tf_static is sent once, not latched).
            play = system.start(f"rosbag_play_{loop}", ["rosbag", "play", "--clock", "-q", "-d", "2", "-r",
                                                        str(args.rate), bag])
            play.wait()
            print(f"soak intel: loop {loop + 1} of {args.loops} played; {monitor.counts()}", flush=True)
            time.sleep(1.0)  # the last scans' updates (not a synchronisation the test depends on)
        stop.set()
        sampler.join()
        alive = {"tag_amcl": system.processes["tag_amcl"].poll() is None}
    finally:
        system.stop()
    return summarize(args, samples, nodes, monitor, "wall", alive, kidnaps=None,
                     title=f"Intel log x {args.loops} at -r {args.rate}")


def summarize(args, samples, nodes, monitor, time_key, alive, kidnaps, title):
    import csv
    if time_key == "ros":
        samples = [r for r in samples if r["ros"] > 0.0]  # from the simulator's first /clock on
    with open(os.path.join(args.output, "samples.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(samples[0].keys()))
        writer.writeheader()
        writer.writerows(samples)
    # RSS growth after the first 10 simulated minutes, per simulated hour.
    if time_key == "ros":
        growth = {n: rss_growth_mib_per_hour(samples, n, 600.0, "ros") for n in nodes}
    else:
        # wall time, scaled to simulated (bag) hours by the play rate
        growth = {n: rss_growth_mib_per_hour(samples, n, 600.0 / args.rate, "wall") / args.rate for n in nodes}
    summary = {
        "title": title, "samples": len(samples), "alive_at_end": alive,
        "rss_kib_first": {n: samples[0][n + "_rss_kib"] for n in nodes},
        "rss_kib_last": {n: samples[-1][n + "_rss_kib"] for n in nodes},
        "rss_growth_mib_per_sim_hour_after_10_min": growth,
        "cpu_ms_per_scan_first_10pct": {n: cpu_per_scan_ms(samples, n, True, False) for n in nodes},
        "cpu_ms_per_scan_last_10pct": {n: cpu_per_scan_ms(samples, n, False, True) for n in nodes},
        "scans_seen": samples[-1]["scans_seen"], "scans_processed": samples[-1]["scans_processed"],
        "scans_dropped_with_estimate": samples[-1]["scans_dropped"],
        "amcl_poses": monitor.poses, "nan_poses": monitor.nan_poses,
        "states": monitor.states,
    }
    kidnapped_at = [t for t, s, _ in monitor.states if s == "KIDNAPPED"]
    if kidnaps is not None:
        detected, recovered = [], []
        for k in kidnaps:
            detected.append(any(k <= t <= k + KIDNAP_DETECT_WITHIN for t in kidnapped_at))
            after = [e for t, e in monitor.errors if k + 5.0 <= t <= k + KIDNAP_RECOVER_WITHIN]
            recovered.append(bool(after) and after[-1] < RECOVERED_XY)
        false = [t for t in kidnapped_at if not any(k <= t <= k + KIDNAP_DETECT_WITHIN for k in kidnaps)]
        summary.update({"kidnaps": len(kidnaps), "kidnaps_detected": sum(detected),
                        "kidnaps_recovered": sum(recovered), "false_kidnapped": false,
                        "error_xy_median": sorted(e for _, e in monitor.errors)[len(monitor.errors) // 2]
                        if monitor.errors else None})
    else:
        summary["kidnapped"] = kidnapped_at
    with open(os.path.join(args.output, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    plot(samples, nodes, os.path.join(args.output, "soak.png"), time_key, title)
    print(json.dumps({k: v for k, v in summary.items() if k != "states"}, indent=1))
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mode", choices=["sim", "intel"])
    parser.add_argument("--hours", type=float, default=2.0, help="sim: simulated hours")
    parser.add_argument("--loops", type=int, default=5, help="intel: times the log is played")
    parser.add_argument("--rate", type=float, default=None, help="sim: rate factor (5); intel: play rate (20)")
    parser.add_argument("--output", default=None)
    args = parser.parse_args()
    if args.rate is None:
        args.rate = 5.0 if args.mode == "sim" else 20.0
    if not (args.rate > 0 and args.hours > 0 and args.loops > 0):
        parser.error("--rate, --hours and --loops must be > 0")
    args.output = args.output or os.path.join(ROOT, "build", "soak_" + args.mode)
    os.makedirs(args.output, exist_ok=True)
    (run_sim if args.mode == "sim" else run_intel)(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
