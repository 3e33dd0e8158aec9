#!/usr/bin/env python3
"""rostest: the landmark plugin in tag_amcl_node (landmark_plugin.test).

scenarios/corridor.yaml (a 40 m corridor whose walls look the same all
along; door frames painted on them are vertical edges only the omnicamera
sees), the first BAG_SECONDS written to a bag at test time with the
omnicamera (10 Hz, no C920), played at PLAY_RATE into tag_amcl_node with
config/robotino.yaml + config/landmarks.yaml, the feature map of the world
(with its door frames) written by tag_amcl_sim_run, the omnicamera mount from
the bag's static tf:

  10  a bad plugin configuration (use_omnicam without omnicam_calibration):
      exit 1, one line naming the parameter
  20  the plugin is loaded by name, loads the feature map, and reweights at
      every filter update (~landmarks/status: its update counter reaches the
      node's update_count, every update reweighted, point landmarks from
      the omnicamera on most, heading hints given, no frame without odometry)
  30  the pose at the end within MAX_ALONG / MAX_XY / MAX_YAW of the truth
      (along the corridor is where LiDAR alone drifts: tools/corridor_experiment.py)
  40  ~landmarks/lines and ~landmarks/points (PointCloud2, map frame, for
      rviz): one of each per update while subscribed, the lines' points on
      the corridor's walls, the point landmarks on the walls too (door frames)
"""

import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

import yaml

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

import rospy  # noqa: E402
import rostest  # noqa: E402
from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import PoseWithCovarianceStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs import point_cloud2  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402
from tag_amcl.msg import LocalizationStatus  # noqa: E402

import rostest_support as support  # noqa: E402

NODE = "tag_amcl"
PLUGIN_TYPE = "tag_amcl/LandmarkMeasurementModel"
BAG_SECONDS = 30.0
PLAY_RATE = 2.0
START = (10.0, 1.0, 0.0)  # the scenario's start pose
MAX_ALONG = 0.10  # m, the goal for the plugin where LiDAR drifts
MAX_XY = 0.10
MAX_YAW = math.radians(1.0)
WALLS_Y = (0.0, 2.0)  # the corridor's wall faces (tools/make_worlds.py: 2 m wide, from y = 0)
# m, a drawn feature point from the nearest wall face, the estimate's error
# included: median and 95th percentile. Measured over 2 runs (32 000 line
# points, 720 point landmarks): lines median 0.015-0.016 m, p95 0.084 m,
# p99 0.13 m; points 0.006 / 0.044 / 0.069 m.
MAX_OFF_WALL_MEDIAN = 0.04
MAX_OFF_WALL = 0.12
ANSI = re.compile(r"\x1b\[[0-9;]*m")


def node_params(plugin, **extra):
    root = support.package_source_dir()
    with open(os.path.join(root, "config", "robotino.yaml")) as f:
        params = yaml.safe_load(f)
    with open(os.path.join(root, "config", "landmarks.yaml")) as f:
        params.update(yaml.safe_load(f))
    params["landmarks"].update(plugin)
    params.update({
        "map_file": os.path.join(root, "maps", "corridor.yaml"),
        "initial_pose_x": START[0], "initial_pose_y": START[1], "initial_pose_a": START[2],
        "initial_cov_xx": 0.0025, "initial_cov_yy": 0.0025, "initial_cov_aa": 0.0003,
        "random_seed": 2,
    })
    params.update(extra)
    return params


def values(status):
    return {kv.key: float(kv.value) for kv in status.values}


class LandmarkPluginTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("landmark_plugin_test")
        cls.tmp = tempfile.mkdtemp(prefix="tag_amcl_landmarks_")
        root = support.package_source_dir()
        scenario = os.path.join(root, "scenarios", "corridor.yaml")
        cls.bag = os.path.join(cls.tmp, "corridor.bag")
        subprocess.run([support.node_executable("tag_amcl_sim_bag"), "--scenario", scenario,
                        "--output", cls.bag, "--no-camera", "--duration", str(BAG_SECONDS)],
                       check=True, stdout=subprocess.DEVNULL, timeout=120)
        cls.features = os.path.join(cls.tmp, "corridor_features.yaml")
        subprocess.run([support.node_executable("tag_amcl_sim_run"), "--scenario", scenario,
                        "--params", os.path.join(root, "config", "robotino.yaml"), "--method", "tracking",
                        "--duration", "0.1", "--landmarks", "default", "--set", "landmarks.use_omnicam=false",
                        "--save-feature-map", cls.features],
                       check=True, stdout=subprocess.DEVNULL, timeout=60)
        cls.rosout = support.RosoutLog()
        cls.run_data = None

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_10_bad_configuration_refused(self):
        params = node_params({"omnicam_calibration": ""})
        process = support.NodeProcess("tag_amcl_bad_landmarks", params, log_dir=self.tmp)
        code = process.wait(30.0)
        if code is None:
            process.stop()
            self.fail("the node kept running with a bad plugin configuration")
        process.stop()
        lines = [ANSI.sub("", l).strip() for l in process.stderr().splitlines() if l.strip()]
        self.assertNotEqual(code, 0)
        self.assertEqual(len(lines), 1, "expected one line on stderr:\n" + "\n".join(lines))
        self.assertIn("landmarks", lines[0])
        self.assertIn("omnicam_calibration is required", lines[0])

    def run_bag(self):
        """Plays the bag into the node once; returns what it published."""
        if LandmarkPluginTest.run_data is not None:
            return LandmarkPluginTest.run_data
        params = node_params({"feature_map_file": self.features})
        status = support.TopicLog("/%s/status" % NODE, LocalizationStatus)
        plugin = support.TopicLog("/%s/landmarks/status" % NODE, DiagnosticStatus)
        poses = support.TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        truth = support.TopicLog("/ground_truth", Odometry, queue_size=5000)
        lines = support.TopicLog("/%s/landmarks/lines" % NODE, PointCloud2)
        points = support.TopicLog("/%s/landmarks/points" % NODE, PointCloud2)
        node = support.NodeProcess(NODE, params, log_dir=self.tmp)
        try:
            # On stdout: an INFO at start-up can go out on /rosout before any
            # subscriber is connected to the new node.
            loaded = re.compile(r"measurement plugin 'landmarks' \(%s\) loaded" % PLUGIN_TYPE)
            self.assertTrue(support.wait_until(lambda: loaded.search(node.stdout()), 30.0, period=0.1),
                            "no load message: " + node.stdout()[-2000:] + node.stderr()[-2000:])
            self.assertTrue(support.wait_until(
                lambda: support.subscriber_count("/omnicam/image_raw") >= 1 and
                support.subscriber_count("/scan") >= 1, 20.0), "the node did not subscribe")
            self.assertTrue(support.wait_until(
                lambda: lines.subscriber.get_num_connections() >= 1 and
                points.subscriber.get_num_connections() >= 1, 20.0), "no connection to the landmark clouds")
            support.play_bag(self.bag, rate=PLAY_RATE, timeout=120,
                             topics=support.SIM_BAG_TOPICS + ("/omnicam/image_raw",))
            support.wait_for_pose_until(poses, support.SCENARIO_START_TIME + BAG_SECONDS - 1.0)
            last_status = status.last()
            support.wait_until(lambda: plugin.last() is not None and last_status is not None and
                               values(plugin.last())["updates"] >= last_status.update_count, 5.0)
            self.assertTrue(node.alive(), node.stderr()[-2000:])
        finally:
            node.stop()
        LandmarkPluginTest.run_data = {"status": status, "plugin": plugin, "poses": poses, "truth": truth,
                                       "lines": lines, "points": points, "log": node.stdout() + node.stderr()}
        return LandmarkPluginTest.run_data

    def test_20_plugin_loaded_and_reweights(self):
        data = self.run_bag()
        # The node's own output (start-up INFO lines can miss /rosout).
        said = [l for l in data["log"].splitlines() if "landmarks" in l]
        self.assertTrue(any(re.search(r"landmarks: feature map loaded from .*: 4 lines, \d+ points", m) for m in said),
                        said)
        last_report = values(data["plugin"].last()) if data["plugin"].last() else None
        self.assertTrue(any(re.search(r"landmarks: omnicamera at .* \(from tf\)", m) for m in said),
                        "%s %s" % (said, last_report))
        status = data["status"].last()
        self.assertIsNotNone(status)
        reports = [values(s) for s in data["plugin"].since(0)]
        self.assertTrue(reports, "nothing on ~landmarks/status")
        last = reports[-1]
        rospy.loginfo("node: %d updates; plugin: %s", status.update_count, last)
        self.assertGreaterEqual(status.update_count, 40)
        self.assertEqual(int(last["updates"]), status.update_count)
        self.assertEqual(int(last["reweighted_updates"]), int(last["updates"]))
        with_points = sum(1 for r in reports if r["points"] >= 2)
        self.assertGreaterEqual(with_points, 0.8 * len(reports), "point landmarks on too few updates")
        self.assertGreaterEqual(int(last["heading_hints"]), 0.8 * int(last["updates"]))
        self.assertEqual(int(last["frames_without_odometry"]), 0)
        frame_ages = [abs(r["frame_age"]) for r in reports if r["frame_used"]]
        self.assertTrue(frame_ages)
        self.assertLessEqual(max(frame_ages), 0.25)

    def test_30_final_pose(self):
        data = self.run_bag()
        pose = data["poses"].last()
        self.assertIsNotNone(pose)
        truth = support.truth_at(data["truth"], pose.header.stamp)
        self.assertIsNotNone(truth, "no ground truth at the last pose's stamp")
        xy, yaw = support.pose_error(pose, truth)
        along = abs(pose.pose.pose.position.x - truth[0])
        rospy.loginfo("final pose error %.4f m (along the corridor %.4f m), %.3f deg", xy, along, math.degrees(yaw))
        self.assertLessEqual(along, MAX_ALONG)
        self.assertLessEqual(xy, MAX_XY)
        self.assertLessEqual(yaw, MAX_YAW)

    def test_40_landmark_clouds(self):
        data = self.run_bag()
        updates = int(values(data["plugin"].last())["updates"])
        for name in ("lines", "points"):
            clouds = data[name].since(0)
            rospy.loginfo("%d %s clouds for %d updates", len(clouds), name, updates)
            # The first updates may go out before the connection is made.
            self.assertGreaterEqual(len(clouds), updates - 2, name)
            self.assertLessEqual(len(clouds), updates, name)
            self.assertTrue(all(c.header.frame_id == "map" for c in clouds), name)
            xy = [(x, y) for c in clouds for x, y in point_cloud2.read_points(c, ("x", "y"), skip_nans=True)]
            self.assertGreater(len(xy), len(clouds), "%s: nearly empty clouds" % name)
            off = sorted(min(abs(y - wall) for wall in WALLS_Y) for _, y in xy)
            median, p95 = off[len(off) // 2], off[int(0.95 * (len(off) - 1))]
            rospy.loginfo("%s: %d points, off the walls: median %.3f m, p95 %.3f m, p99 %.3f m", name, len(xy),
                          median, p95, off[int(0.99 * (len(off) - 1))])
            # The tail is the estimate's yaw error times the range (1 deg at 7 m: 0.12 m).
            self.assertLessEqual(median, MAX_OFF_WALL_MEDIAN, name)
            self.assertLessEqual(p95, MAX_OFF_WALL, name)
        sigmas = [s for c in data["points"].since(0) for (s,) in point_cloud2.read_points(c, ("sigma",))]
        self.assertTrue(all(0.0 < s < 0.5 for s in sigmas), "point sigmas %s" % sigmas[:20])


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "landmark_plugin", LandmarkPluginTest)
