#!/usr/bin/env python3
"""rostest: in the trap the proposed method ends on the correct one of the
two symmetric poses, for every seed tried (trap.test).

scenarios/trap.yaml is symmetric under a 180 deg turn about its centre: LiDAR
alone cannot tell a pose from its twin (tools/run_experiments.py measures
classic AMCL there). For each seed (simulator noise = the bag's --seed, filter
random_seed = the same) the test writes the whole 60 s path as a bag (camera
5 Hz, starting 200 s after the previous seed's bag so /clock never goes back;
the bags are written side by side),
starts tag_amcl_node (config/robotino.yaml, min/max particles 500/2000 as the
experiments) and tag_localizer_node (config/tags/trap.yaml) afresh, plays the
bag at PLAY_RATE x and checks:

  - the node leaves UNINITIALIZED on a tag seed and never declares KIDNAPPED;
  - it is TRACKING at the end, with its last pose within 0.2 m / 5 deg of the
    truth (the experiments' success) and not within that of the twin.
"""

import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest

import rospy
import rostest
import yaml
from tag_amcl.msg import LocalizationStatus

from rostest_support import (NodeProcess, angle_diff, localization_logs, node_executable, package_source_dir,
                             play_bag, pose_error, truth_at, wait_for_amcl_and_tag_localizer,
                             wait_for_pose_until, yaw_of)

SEEDS = (1, 2)
CAMERA_RATE = 5.0
PLAY_RATE = 5.0
START_TIME = 1000.0
SEED_SPACING = 200.0      # s between the bags' start times
DURATION = 60.0
LAST_MOTION = 56.0        # s, arrival at P8 (scenarios/trap.yaml)
MAX_XY_ERROR = 0.2        # m
MAX_YAW_ERROR = math.radians(5.0)


def load_yaml(*parts):
    with open(os.path.join(package_source_dir(), *parts)) as f:
        return yaml.safe_load(f)


def scenario_copy(directory, seed_index):
    """scenarios/trap.yaml with absolute paths and its own start_time."""
    root = package_source_dir()
    with open(os.path.join(root, "scenarios", "trap.yaml")) as f:
        text = f.read()
    text = text.replace("../maps/", root + "/maps/").replace("../config/", root + "/config/")
    start = START_TIME + SEED_SPACING * seed_index
    text, n = re.subn(r"(?m)^start_time:.*$", "start_time: %.1f" % start, text)
    if n != 1:
        raise RuntimeError("scenarios/trap.yaml has no start_time line")
    path = os.path.join(directory, "trap_%d.yaml" % seed_index)
    with open(path, "w") as f:
        f.write(text)
    return path, start


class TrapTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("trap_test")
        cls.tmp = tempfile.mkdtemp(prefix="trap_")
        cls.status, cls.poses, cls.truth = localization_logs(truth_queue_size=10000)
        cls.results = {}
        root = package_source_dir()
        node_params = load_yaml("config", "robotino.yaml")
        node_params.update(map_file=os.path.join(root, "maps", "trap.yaml"), min_particles=500,
                           max_particles=2000)
        tag_params = load_yaml("config", "tag_localizer.yaml")
        tag_params["tag_map"] = os.path.join(root, "config", "tags", "trap.yaml")
        # The bags are written side by side (two processes: the machine's two cores).
        bags, writers = [], []
        for k, seed in enumerate(SEEDS):
            scenario, start = scenario_copy(cls.tmp, k)
            bag = os.path.join(cls.tmp, "trap_%d.bag" % seed)
            writers.append(subprocess.Popen([node_executable("tag_amcl_sim_bag"), "--scenario", scenario,
                                             "--output", bag, "--seed", str(seed), "--camera-rate",
                                             str(CAMERA_RATE), "--no-omnicam", "--duration", str(DURATION)],
                                            stdout=subprocess.DEVNULL))
            bags.append((seed, start, bag))
        for w in writers:
            if w.wait(timeout=180) != 0:
                raise RuntimeError("tag_amcl_sim_bag failed: %s" % w.args)
        for seed, start, bag in bags:
            cls.results[seed] = cls.run_seed(seed, start, bag, dict(node_params, random_seed=seed), tag_params)

    @classmethod
    def run_seed(cls, seed, start, bag, node_params, tag_params):
        s0, p0 = cls.status.count(), cls.poses.count()
        amcl = NodeProcess("tag_amcl", node_params, log_dir=cls.tmp)
        tags = NodeProcess("tag_localizer", tag_params, args=["image:=camera/image_raw"],
                           executable=node_executable("tag_localizer_node"), log_dir=cls.tmp)
        try:
            wait_for_amcl_and_tag_localizer(cls.status, start=s0, failure_prefix="seed %d: " % seed,
                                            failure_details="\n" + amcl.stderr())
            play_bag(bag, rate=PLAY_RATE, timeout=120)
            # The filter updates (and amcl_pose) stop with the motion: the path
            # reaches P8 at 56 s and holds there.
            wait_for_pose_until(cls.poses, start + LAST_MOTION - 1.0)
            alive = amcl.alive() and tags.alive()
        finally:
            amcl.stop()
            tags.stop()
        states = [(m.header.stamp.to_sec(), m.state, m.reason) for m in cls.status.since(s0)]
        poses = [m for m in cls.poses.since(p0) if m.header.stamp.to_sec() >= start]
        return {"alive": alive, "states": states, "last_pose": poses[-1] if poses else None}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_10_seeded_from_tags_never_kidnapped(self):
        for seed, r in self.results.items():
            self.assertTrue(r["alive"], "seed %d: a node died" % seed)
            left = next((s for s in r["states"] if s[1] != LocalizationStatus.UNINITIALIZED), None)
            self.assertIsNotNone(left, "seed %d: never left UNINITIALIZED" % seed)
            self.assertIn("tag", left[2], "seed %d: left UNINITIALIZED not on a tag seed: %s" % (seed, left))
            kidnapped = [s for s in r["states"] if s[1] == LocalizationStatus.KIDNAPPED]
            self.assertEqual(kidnapped, [], "seed %d: KIDNAPPED declared" % seed)

    def test_20_ends_on_the_true_pose_not_its_twin(self):
        for seed, r in self.results.items():
            pose = r["last_pose"]
            self.assertIsNotNone(pose, "seed %d: no amcl_pose" % seed)
            self.assertEqual(r["states"][-1][1], LocalizationStatus.TRACKING, "seed %d: %s" % (seed, r["states"][-1]))
            truth = truth_at(self.truth, pose.header.stamp)
            self.assertIsNotNone(truth, "seed %d: no ground truth at the last pose's stamp" % seed)
            xy, yaw = pose_error(pose, truth)
            twin = (-truth[0], -truth[1], truth[2] + math.pi)  # the trap's 180 deg turn about (0, 0)
            p = pose.pose.pose
            twin_xy = math.hypot(p.position.x - twin[0], p.position.y - twin[1])
            twin_yaw = abs(angle_diff(yaw_of(p.orientation), twin[2]))
            rospy.loginfo("seed %d: final error %.3f m, %.2f deg (twin %.3f m, %.1f deg)", seed, xy,
                          math.degrees(yaw), twin_xy, math.degrees(twin_yaw))
            self.assertLessEqual(xy, MAX_XY_ERROR, "seed %d" % seed)
            self.assertLessEqual(yaw, MAX_YAW_ERROR, "seed %d" % seed)
            self.assertFalse(twin_xy <= MAX_XY_ERROR and twin_yaw <= MAX_YAW_ERROR, "seed %d: on the twin" % seed)


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "trap", TrapTest)
