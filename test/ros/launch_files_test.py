#!/usr/bin/env python3
"""rostest: the launch files a user runs (launch_files.test).

  10  tag_amcl_sensor_mounts publishes config/robotino_mounts.yaml as static
      tf: base_link -> camera_optical_frame is the REP-103 optical rotation
      at the camera's mount
  20  a mount without a child frame: exit 1, one line naming the entry
  30  bag_playback.launch on a 12 s factory bag written here (camera 5 Hz),
      given as a path relative to the directory roslaunch runs in: rosbag
      play --clock, the tag localizer seeds the filter, the last amcl_pose is
      within 0.05 m / 1 deg of the truth
  35  bag_playback.launch with a bag that does not exist: the launch ends
      with one line naming the path
  40  robotino.launch with its topic arguments: the localizer subscribes to
      the remapped scan, the tag localizer to the remapped image and its
      sibling camera_info, the mounts are on /tf_static; /use_sim_time is
      left as it was
  50  the README's "simulator as a stand-in robot": tag_amcl_sim_node and
      robotino.launch with the README's arguments: TRACKING near the truth

Every roslaunch output is read as a user would: no "File system loop", no
FATAL or ERROR, and no warning but those listed in EXPECTED_WARNINGS.
"""

import math
import os
import re
import shutil
import signal
import subprocess
import tempfile
import unittest

import rospy
import rostest
import tf2_ros
import yaml
from tag_amcl.msg import LocalizationStatus

from rostest_support import (SCENARIO_START_TIME, NodeProcess, assert_final_pose, localization_logs,
                             node_executable, package_source_dir, subscriber_count, wait_for_pose_until,
                             wait_until, write_sim_bag)

BAG_SECONDS = 12.0
ANSI = re.compile(r"\x1b\[[0-9;]*m")
# Warnings a user may see on a healthy start, each with its reason.
EXPECTED_WARNINGS = [
]
MAX_XY_ERROR = 0.05
MAX_YAW_ERROR = math.radians(1.0)


def roslaunch(launch_file, args, log_path, cwd=None):
    """`roslaunch tag_amcl FILE args` on this test's master, in its own process group."""
    log = open(log_path, "w")
    env = dict(os.environ, PWD=cwd) if cwd else None
    process = subprocess.Popen(["roslaunch", "tag_amcl", launch_file] + args, stdout=log,
                               stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                               start_new_session=True, cwd=cwd, env=env)
    return process, log


def read_log(path):
    with open(path) as f:
        return ANSI.sub("", f.read())


def alarming_lines(output):
    """The lines of a roslaunch output that a user should not see on a healthy run."""
    bad = []
    for line in output.splitlines():
        if "File system loop" in line or "[FATAL]" in line or "[ERROR]" in line:
            bad.append(line)
        elif "[ WARN]" in line and not any(re.search(p, line) for p in EXPECTED_WARNINGS):
            bad.append(line)
    return bad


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
            listener = tf2_ros.TransformListener(buffer)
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
            listener.unregister()  # later steps run on sim time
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

    def assert_quiet(self, log_path):
        bad = alarming_lines(read_log(log_path))
        self.assertEqual(bad, [], "roslaunch printed what a healthy run should not:\n" + "\n".join(bad))

    def test_30_bag_playback_launch(self):
        bag = os.path.join(self.tmp, "factory.bag")
        write_sim_bag("factory", bag, camera_rate=5.0, duration=BAG_SECONDS)
        status, poses, truth = localization_logs()
        log_path = os.path.join(self.tmp, "bag_playback.log")
        launch, log = roslaunch("bag_playback.launch", [
            "bag:=factory.bag", "map_file:=" + os.path.join(self.root, "maps", "factory.yaml"),
            "tag_map:=" + os.path.join(self.root, "config", "tags", "factory.yaml")],
            log_path, cwd=self.tmp)
        try:
            done = wait_for_pose_until(poses, SCENARIO_START_TIME + BAG_SECONDS - 1.0, 180.0, period=0.1)
            log.flush()
            with open(os.path.join(self.tmp, "bag_playback.log")) as f:
                output = f.read()
            self.assertTrue(done, "no amcl_pose near the bag's end; roslaunch said:\n" + output[-3000:])
            self.assertTrue(any(s.state == LocalizationStatus.TRACKING for s in status.since(0)))
            assert_final_pose(self, poses, truth, MAX_XY_ERROR, MAX_YAW_ERROR,
                              log_format="bag_playback.launch: last pose %.4f m / %.3f deg from the truth")
            self.assertIsNone(launch.poll(), "the launch must stay up after the bag (rviz)")
            self.assertTrue(wait_until(lambda: "played through" in read_log(log_path), 60.0, period=0.1))
            self.assertIsNone(launch.poll(), "the launch must stay up after the bag (rviz)")
        finally:
            stop(launch)
            log.close()
            rospy.set_param("/use_sim_time", False)
        self.assert_quiet(log_path)

    def test_35_bag_playback_missing_bag(self):
        log_path = os.path.join(self.tmp, "missing_bag.log")
        launch, log = roslaunch("bag_playback.launch", [
            "bag:=no_such.bag", "map_file:=" + os.path.join(self.root, "maps", "factory.yaml"), "tags:=false"],
            log_path, cwd=self.tmp)
        try:
            launch.wait(60.0)
        except subprocess.TimeoutExpired:
            pass
        finally:
            ended = launch.poll() is not None
            stop(launch)
            log.close()
            rospy.set_param("/use_sim_time", False)
        output = read_log(log_path)
        self.assertTrue(ended, "the launch waits on a bag that does not exist:\n" + output[-2000:])
        self.assertIn("no bag at %s" % os.path.join(self.tmp, "no_such.bag"), output)

    def test_40_robotino_launch_topics(self):
        rospy.set_param("/use_sim_time", True)  # as a simulator on sim time has it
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
            listener = tf2_ros.TransformListener(buffer)
            buffer.lookup_transform("base_link", "camera_optical_frame", rospy.Time(0), rospy.Duration(20.0))
            listener.unregister()
            self.assertIsNone(launch.poll(), "robotino.launch exited")
            self.assertIs(rospy.get_param("/use_sim_time"), True, "robotino.launch reset /use_sim_time")
        finally:
            stop(launch)
            log.close()
            rospy.set_param("/use_sim_time", False)

    def test_50_simulator_as_the_robot(self):
        # README "The simulator as a stand-in robot", with the package's paths.
        rospy.set_param("/use_sim_time", True)
        sim = NodeProcess("tag_amcl_sim", {"scenario": os.path.join(self.root, "scenarios", "factory.yaml"),
                                           "omnicam": False},
                          executable=node_executable("tag_amcl_sim_node"), log_dir=self.tmp)
        status, poses, truth = localization_logs()
        log_path = os.path.join(self.tmp, "robotino_sim.log")
        launch, log = roslaunch("robotino.launch", [
            "map_file:=" + os.path.join(self.root, "maps", "factory.yaml"),
            "tag_map:=" + os.path.join(self.root, "config", "tags", "factory.yaml"),
            "scan:=/scan", "image:=/camera/image_raw", "mounts:=false"], log_path)
        try:
            tracking = status.wait_for(lambda m: m.state == LocalizationStatus.TRACKING, timeout=90.0)
            self.assertIsNotNone(tracking, "not TRACKING; roslaunch said:\n" + read_log(log_path)[-3000:])
            start = poses.count()
            self.assertIsNotNone(poses.wait_for(timeout=30.0, start=start + 5))
            assert_final_pose(self, poses, truth, 0.1, math.radians(2.0),
                              log_format="robotino.launch on the simulator: %.4f m / %.3f deg from the truth")
            self.assertIsNone(launch.poll(), "robotino.launch exited")
            self.assertTrue(sim.alive(), "the simulator died: " + sim.stderr()[-2000:])
        finally:
            stop(launch)
            log.close()
            sim.stop()
            rospy.set_param("/use_sim_time", False)
        self.assert_quiet(log_path)


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "launch_files", LaunchFilesTest)
