#!/usr/bin/env python3
"""rostest: the launch files a user runs (launch_files.test).

  10  tag_amcl_sensor_mounts publishes config/robotino_mounts.yaml as static
      tf: base_link -> camera_optical_frame is the REP-103 optical rotation
      at the camera's mount
  20  a mount without a child frame: exit 1, one line naming the entry
  30  bag_playback.launch on a 12 s factory bag written here (camera 5 Hz):
      rosbag play --clock, the tag localizer seeds the filter, the last
      amcl_pose is within 0.05 m / 1 deg of the truth
  40  robotino.launch with its topic arguments: the localizer subscribes to
      the remapped scan, the tag localizer to the remapped image and its
      sibling camera_info, the mounts are on /tf_static
"""

import math
import os
import shutil
import signal
import subprocess
import tempfile
import unittest

import rospy
import rostest
import tf2_ros
import yaml
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from tag_amcl.msg import LocalizationStatus

from rostest_support import (SCENARIO_START_TIME, NodeProcess, TopicLog, node_executable,
                             package_source_dir, pose_error, subscriber_count, truth_at,
                             wait_until, write_sim_bag)

BAG_SECONDS = 12.0
MAX_XY_ERROR = 0.05
MAX_YAW_ERROR = math.radians(1.0)


def roslaunch(launch_file, args, log_path):
    """`roslaunch tag_amcl FILE args` on this test's master, in its own process group."""
    log = open(log_path, "w")
    process = subprocess.Popen(["roslaunch", "tag_amcl", launch_file] + args, stdout=log,
                               stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                               start_new_session=True)
    return process, log


def stop(process, timeout=15.0):
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGINT)
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()


class LaunchFilesTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("launch_files_test")
        cls.tmp = tempfile.mkdtemp(prefix="launch_files_")
        cls.root = package_source_dir()
        with open(os.path.join(cls.root, "config", "robotino_mounts.yaml")) as f:
            cls.mounts = yaml.safe_load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_10_sensor_mounts_on_tf_static(self):
        node = NodeProcess("sensor_mounts", self.mounts, executable=node_executable("tag_amcl_sensor_mounts"),
                           log_dir=self.tmp)
        try:
            buffer = tf2_ros.Buffer()
            tf2_ros.TransformListener(buffer)
            t = buffer.lookup_transform("base_link", "camera_optical_frame", rospy.Time(0), rospy.Duration(20.0))
            self.assertAlmostEqual(t.transform.translation.x, 0.1, places=6)
            self.assertAlmostEqual(t.transform.translation.z, 0.45, places=6)
            # The optical frame's z (forward) is base_link's x, its x (right) is -y:
            # the rotation is the quaternion (-0.5, 0.5, -0.5, 0.5).
            q = t.transform.rotation
            for got, want in zip((q.x, q.y, q.z, q.w), (-0.5, 0.5, -0.5, 0.5)):
                self.assertAlmostEqual(got, want, places=6)
            laser = buffer.lookup_transform("base_link", "laser", rospy.Time(0), rospy.Duration(5.0))
            self.assertAlmostEqual(laser.transform.translation.x, 0.12, places=6)
        finally:
            node.stop()

    def test_20_bad_mount_refused(self):
        bad = {"mounts": [{"parent": "base_link", "xyz": [0, 0, 0]}]}
        node = NodeProcess("sensor_mounts_bad", bad, executable=node_executable("tag_amcl_sensor_mounts"),
                           log_dir=self.tmp)
        code = node.wait(20.0)
        node.stop()
        self.assertIsNotNone(code, "kept running with a bad mount list")
        self.assertNotEqual(code, 0)
        lines = [l for l in node.stderr().splitlines() if l.strip()]
        self.assertEqual(len(lines), 1, node.stderr())
        self.assertIn("~mounts[0].child", lines[0])

    def test_30_bag_playback_launch(self):
        bag = os.path.join(self.tmp, "factory.bag")
        write_sim_bag("factory", bag, camera_rate=5.0, duration=BAG_SECONDS)
        status = TopicLog("/tag_amcl/status", LocalizationStatus)
        poses = TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        truth = TopicLog("/ground_truth", Odometry, queue_size=5000)
        launch, log = roslaunch("bag_playback.launch", [
            "bag:=" + bag, "map_file:=" + os.path.join(self.root, "maps", "factory.yaml"),
            "tag_map:=" + os.path.join(self.root, "config", "tags", "factory.yaml")],
            os.path.join(self.tmp, "bag_playback.log"))
        try:
            end = SCENARIO_START_TIME + BAG_SECONDS - 1.0
            done = wait_until(lambda: poses.last() is not None and poses.last().header.stamp.to_sec() >= end,
                              180.0, period=0.1)
            log.flush()
            with open(os.path.join(self.tmp, "bag_playback.log")) as f:
                output = f.read()
            self.assertTrue(done, "no amcl_pose near the bag's end; roslaunch said:\n" + output[-3000:])
            self.assertTrue(any(s.state == LocalizationStatus.TRACKING for s in status.since(0)))
            pose = poses.last()
            reference = truth_at(truth, pose.header.stamp)
            self.assertIsNotNone(reference, "no ground truth at the last pose's stamp")
            xy, yaw = pose_error(pose, reference)
            rospy.loginfo("bag_playback.launch: last pose %.4f m / %.3f deg from the truth", xy, math.degrees(yaw))
            self.assertLessEqual(xy, MAX_XY_ERROR)
            self.assertLessEqual(yaw, MAX_YAW_ERROR)
        finally:
            stop(launch)
            log.close()
            rospy.set_param("/use_sim_time", False)

    def test_40_robotino_launch_topics(self):
        launch, log = roslaunch("robotino.launch", [
            "map_file:=" + os.path.join(self.root, "maps", "factory.yaml"),
            "tag_map:=" + os.path.join(self.root, "config", "tags", "factory.yaml"),
            "scan:=/s300/scan", "image:=/c920/image_raw"],
            os.path.join(self.tmp, "robotino.log"))
        try:
            self.assertTrue(wait_until(lambda: subscriber_count("/s300/scan") >= 1 and
                                       subscriber_count("/c920/image_raw") >= 1 and
                                       subscriber_count("/c920/camera_info") >= 1, 60.0, period=0.1),
                            "the nodes did not subscribe to the remapped topics")
            buffer = tf2_ros.Buffer()
            tf2_ros.TransformListener(buffer)
            buffer.lookup_transform("base_link", "camera_optical_frame", rospy.Time(0), rospy.Duration(20.0))
            self.assertIsNone(launch.poll(), "robotino.launch exited")
        finally:
            stop(launch)
            log.close()


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "launch_files", LaunchFilesTest)
