#!/usr/bin/env python3
"""rostest: tag_amcl_node on the real Intel Research Lab log (Kümmerle et al. 2009).

The node runs exactly as a user runs ROS amcl on a bag: params_diff.yaml,
the case's map_file and initial_pose, use_sim_time, and
`rosbag play --clock -r 10 -u 300` of the first 300 s of intel.sort.bag;
tools/record_trajectory.py records map -> base_link at every scan. The
trajectory is scored with the relations whose both stamps fall inside the
played range.

Why the start of the bag: the case's initial_pose is the pose at the first
scan (the robot stands nearly still for ~33 s), and `rosbag play -s` would
skip the bag's only /tf_static message (base_link -> laser).

Data: ../shared/data/benchmark2d/intel next to the project (resolved from
the package's real source directory). Without it the test is skipped.
"""

import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

import rospy  # noqa: E402
import rostest  # noqa: E402
import yaml  # noqa: E402
from sensor_msgs.msg import LaserScan  # noqa: E402
from tag_amcl.msg import LocalizationStatus  # noqa: E402

import rostest_support as support  # noqa: E402

sys.path.insert(0, os.path.join(support.package_source_dir(), "tools"))
from tag_amcl_tools.relations import load_relations, score  # noqa: E402
from tag_amcl_tools.trajectory import load_trajectory  # noqa: E402

NODE = "tag_amcl"
RATE = 10.0
DURATION = 300.0  # s of the bag: 169 relations, 30 s of wall time at -r 10

# Bounds. Full Intel log, this node, same parameters, -r 10
# (tools/evaluate_node_on_bag.sh): 0.066 ± 0.064 m, 1.61 ± 2.00 deg over 2984
# relations; ROS amcl 1.17.3: 0.067 ± 0.065 m, 1.62 ± 2.00 deg. The first
# 300 s are easier (one corridor loop, the node gets 0.034 m / 0.84 deg there,
# the offline tool 0.034 m / 0.76 deg). The bounds are the full-run means plus
# three standard errors of a 169-relation mean (0.064 / sqrt(169) = 0.005 m,
# 2.00 / 13 = 0.15 deg): a node doing as well as on the full log passes with
# a wide margin, one that loses accuracy overall (or the recorder pairing the
# wrong poses) fails. The max bound catches a lost track (errors of metres)
# while leaving room for the worst relation of the range (0.28 m).
MAX_TRANS_MEAN = 0.081   # m
MAX_ROT_MEAN_DEG = 2.07  # deg
MAX_TRANS_MAX = 0.5      # m
MIN_SCORED_FRACTION = 0.95


class IntelBagTest(unittest.TestCase):
    def setUp(self):
        self.case_dir = os.path.join(support.shared_data_dir(), "benchmark2d", "intel")
        self.case_yaml = os.path.join(self.case_dir, "case.yaml")
        self.params_yaml = os.path.join(self.case_dir, "..", "params_diff.yaml")
        missing = [p for p in (self.case_yaml, self.params_yaml) if not os.path.isfile(p)]
        if not missing:
            with open(self.case_yaml) as f:
                self.case = yaml.safe_load(f)
            for key in ("bag", "relations", "map"):
                path = os.path.join(self.case_dir, self.case[key])
                if not os.path.isfile(path):
                    missing.append(path)
        if missing:
            self.skipTest("real-data test skipped: missing %s (the Freiburg benchmark logs live in "
                          "../shared/data/benchmark2d next to the project; see that folder's "
                          "README)" % ", ".join(missing))
        self.tmp = tempfile.mkdtemp(prefix="tag_amcl_intel_")
        self.processes = []

    def tearDown(self):
        for process in reversed(self.processes):
            if process.poll() is None:
                process.send_signal(signal.SIGINT)
                try:
                    process.wait(10.0)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()

    def start(self, command, name):
        log = open(os.path.join(self.tmp, name + ".log"), "w")
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL)
        self.processes.append(process)
        return process

    def test_intel_first_300_s(self):
        with open(self.params_yaml) as f:
            params = yaml.safe_load(f)
        x, y, yaw = (float(v) for v in self.case["initial_pose"])
        params.update(map_file=os.path.join(self.case_dir, self.case["map"]),
                      initial_pose_x=x, initial_pose_y=y, initial_pose_a=yaw)
        status = support.TopicLog("/%s/status" % NODE, LocalizationStatus)
        scans = support.TopicLog("/scan", LaserScan, queue_size=10000)
        node = support.NodeProcess(NODE, params, log_dir=self.tmp)
        self.processes.append(node.process)
        trajectory_csv = os.path.join(self.tmp, "trajectory.csv")
        recorder = self.start(
            ["/usr/bin/python3", os.path.join(support.package_source_dir(), "tools",
                                              "record_trajectory.py"),
             "__name:=trajectory_recorder", "_output:=" + trajectory_csv], "recorder")
        for who in (NODE, "trajectory_recorder"):
            for topic in ("/scan", "/tf"):
                self.assertTrue(support.wait_for_subscriber(who, topic, 60.0),
                                "%s did not subscribe to %s" % (who, topic))
        self.assertIsNotNone(status.wait_for(timeout=30.0), "no ~status: the node did not start")
        self.assertEqual(status.last().state, LocalizationStatus.TRACKING)

        bag = os.path.join(self.case_dir, self.case["bag"])
        began = time.monotonic()
        play = self.start(["rosbag", "play", "--clock", "-q", "-d", "1", "-r", str(RATE),
                           "-u", str(DURATION), bag], "rosbag_play")
        try:
            code = play.wait(DURATION / RATE + 60.0)
        except subprocess.TimeoutExpired:
            self.fail("rosbag play did not finish in time")
        self.assertEqual(code, 0, "rosbag play failed")
        played = time.monotonic() - began
        self.assertTrue(node.alive(), "tag_amcl_node died:\n%s" % node.stderr()[-3000:])

        # The recorder resolves each scan once map -> odom for it arrived: wait
        # until it has a row per scan we saw, or its file stops growing.
        def rows():
            with open(trajectory_csv) as f:
                return sum(1 for _ in f) - 1

        seen = scans.count()
        last, still_since = -1, time.monotonic()
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            now = rows()
            if now >= seen - 3:  # the first scans precede the first (post-dated) map -> odom
                break
            if now != last:
                last, still_since = now, time.monotonic()
            elif time.monotonic() - still_since > 5.0:
                break
            time.sleep(0.05)
        recorder.send_signal(signal.SIGINT)
        self.assertEqual(recorder.wait(30.0), 0, "record_trajectory failed")
        node_code = node.stop()
        self.assertEqual(node_code, 0, "tag_amcl_node exit code %s" % node_code)

        stamps, xs, ys, yaws = load_trajectory(trajectory_csv)
        first = float(self.case["first_scan_stamp"])
        last_scan = scans.last().header.stamp.to_sec()
        relations = load_relations(os.path.join(self.case_dir, self.case["relations"]))
        inside = [r for r in relations
                  if min(r[0], r[1]) >= first - 1e-6 and max(r[0], r[1]) <= last_scan + 1e-6]
        result = score(stamps, xs, ys, yaws, inside, max_dt=0.0005)
        summary = result.as_dict() if result.n_scored else {}
        print("intel, first %.0f s at -r %g (%.1f s wall): %d scans seen, %d poses; "
              "%d of %d relations in range scored: %.4f ± %.4f m (max %.3f), %.3f ± %.3f deg "
              "(max %.2f)" % (DURATION, RATE, played, seen, len(stamps), result.n_scored,
                              len(inside), summary.get("trans_mean", math.nan),
                              summary.get("trans_std", math.nan), summary.get("trans_max", math.nan),
                              summary.get("rot_mean_deg", math.nan),
                              summary.get("rot_std_deg", math.nan),
                              summary.get("rot_max_deg", math.nan)))
        self.assertGreater(len(inside), 100, "too few relations in the played range")
        self.assertGreaterEqual(result.n_scored, MIN_SCORED_FRACTION * len(inside),
                                "poses missing at relation stamps (scans dropped or unresolved)")
        self.assertLess(summary["trans_mean"], MAX_TRANS_MEAN)
        self.assertLess(summary["rot_mean_deg"], MAX_ROT_MEAN_DEG)
        self.assertLess(summary["trans_max"], MAX_TRANS_MAX)
        shutil.rmtree(self.tmp, ignore_errors=True)


if __name__ == "__main__":
    rospy.init_node("intel_bag_test")
    rostest.rosrun("tag_amcl", "intel_bag", IntelBagTest)
