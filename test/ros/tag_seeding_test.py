#!/usr/bin/env python3
"""rostest: tag_amcl_node seeded by tag_localizer_node on a simulated bag.

The test writes a 12 s factory bag (tag_amcl_sim_bag: S300 scans, odometry,
C920 images at 5 Hz with the real AprilTag patterns, ground truth) and plays
it with rosbag play --clock into the nodes of tag_seeding.test:

  10  before any data, tag_amcl_node reports UNINITIALIZED
  20  the first frame with two known tags gives a tag seed, and tag_amcl_node
      leaves UNINITIALIZED on it: within 1 s of that frame its pose is within
      0.05 m / 1 deg of the truth, with at most 500 particles
  30  tag_localizer_wrong (tag 1 listed 1 m off) never uses tag 1, reports
      why, and never publishes a seed from it
"""

import math
import os
import shutil
import subprocess
import tempfile
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from tag_amcl.msg import LocalizationStatus, TagDetectionArray

from rostest_support import (TopicLog, angle_diff, node_executable, package_source_dir,
                             stamp_key, wait_until, yaw_of)

START_TIME = 1000.0      # s, the factory scenario's start_time
BAG_SECONDS = 12.0
CAMERA_RATE = 5.0
MAX_SEED_DELAY = 1.0     # s of simulated time from the first two-tag frame
MAX_XY_ERROR = 0.05      # m
MAX_YAW_ERROR = math.radians(1.0)
MAX_PARTICLES = 500


class TagSeedingTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("tag_seeding_test")
        cls.tmp = tempfile.mkdtemp(prefix="tag_seeding_")
        cls.bag = os.path.join(cls.tmp, "factory.bag")
        scenario = os.path.join(package_source_dir(), "scenarios", "factory.yaml")
        subprocess.run([node_executable("tag_amcl_sim_bag"), "--scenario", scenario,
                        "--output", cls.bag, "--duration", str(BAG_SECONDS),
                        "--camera-rate", str(CAMERA_RATE), "--no-omnicam"],
                       check=True, stdout=subprocess.DEVNULL, timeout=120)
        cls.status = TopicLog("/tag_amcl/status", LocalizationStatus)
        cls.poses = TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        cls.truth = TopicLog("/ground_truth", Odometry, queue_size=5000)
        cls.detections = TopicLog("/tag_localizer/detections", TagDetectionArray)
        cls.wrong = TopicLog("/tag_localizer_wrong/detections", TagDetectionArray)
        cls.seeds_wrong = TopicLog("/tag_seed_wrong_map", PoseWithCovarianceStamped)
        # The latched start-up status says the node is up.
        if not cls.status.wait_for(timeout=30.0):
            raise RuntimeError("tag_amcl_node published no status")
        cls.first_status = cls.status.last()
        # Both tag localizers must be subscribed before the bag starts.
        if not wait_until(lambda: rospy.get_published_topics() and
                          cls._subscribers("/camera/image_raw") >= 2, 30.0):
            raise RuntimeError("the tag localizers did not subscribe to /camera/image_raw")
        play = subprocess.run(["rosbag", "play", "--clock", "-q", cls.bag],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=180)
        if play.returncode != 0:
            raise RuntimeError("rosbag play failed: " + play.stderr.decode())
        # The last frames still drain through both localizers: wait for them.
        last_frame = START_TIME + BAG_SECONDS - 2.0 / CAMERA_RATE

        def drained(log):
            return log.last() is not None and log.last().header.stamp.to_sec() >= last_frame

        wait_until(lambda: drained(cls.detections) and drained(cls.wrong), 10.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @staticmethod
    def _subscribers(topic):
        import rosgraph
        master = rosgraph.Master("/tag_seeding_test")
        _, subscribers, _ = master.getSystemState()
        for name, nodes in subscribers:
            if name == topic:
                return len(nodes)
        return 0

    def truth_at(self, stamp):
        key = stamp_key(stamp)
        for msg in self.truth.since(0):
            if stamp_key(msg.header.stamp) == key:
                return (msg.pose.pose.position.x, msg.pose.pose.position.y,
                        yaw_of(msg.pose.pose.orientation))
        return None

    def test_10_starts_uninitialized(self):
        self.assertEqual(self.first_status.state, LocalizationStatus.UNINITIALIZED)

    def test_20_first_two_tag_frame_seeds(self):
        frames = self.detections.since(0)
        self.assertGreater(len(frames), 0, "tag_localizer published no detections")

        def two_known(frame):
            return sum(1 for d in frame.detections if d.known and d.range > 0.0) >= 2

        first = next((f for f in frames if two_known(f)), None)
        self.assertIsNotNone(first, "no frame showed two known tags")
        self.assertTrue(first.seed_published,
                        "the first frame with two known tags gave no seed: " + first.why_not)
        t0 = first.header.stamp.to_sec()
        rospy.loginfo("first two-tag frame at %.3f (tags %s), processing %.1f ms", t0,
                      [d.id for d in first.detections if d.used], 1e3 * first.processing_time)

        seeded = [s for s in self.status.since(0)
                  if s.state != LocalizationStatus.UNINITIALIZED]
        self.assertTrue(seeded, "tag_amcl_node never left UNINITIALIZED")
        self.assertGreaterEqual(seeded[0].header.stamp.to_sec(), t0 - 1e-6)
        self.assertLessEqual(seeded[0].header.stamp.to_sec(), t0 + MAX_SEED_DELAY)
        for s in seeded:
            if s.header.stamp.to_sec() <= t0 + MAX_SEED_DELAY:
                self.assertLessEqual(s.particle_count, MAX_PARTICLES)

        window = [p for p in self.poses.since(0)
                  if t0 - 1e-6 <= p.header.stamp.to_sec() <= t0 + MAX_SEED_DELAY]
        self.assertTrue(window, "no amcl_pose within %.1f s of the first two-tag frame" %
                        MAX_SEED_DELAY)
        pose = window[-1]
        truth = self.truth_at(pose.header.stamp)
        self.assertIsNotNone(truth, "no ground truth at the pose's stamp")
        p = pose.pose.pose
        xy_error = math.hypot(p.position.x - truth[0], p.position.y - truth[1])
        yaw_error = abs(angle_diff(yaw_of(p.orientation), truth[2]))
        rospy.loginfo("pose %.3f s after the frame: error %.4f m, %.3f deg",
                      pose.header.stamp.to_sec() - t0, xy_error, math.degrees(yaw_error))
        self.assertLessEqual(xy_error, MAX_XY_ERROR)
        self.assertLessEqual(yaw_error, MAX_YAW_ERROR)

    def test_30_wrong_map_entry_rejected(self):
        frames = self.wrong.since(0)
        sightings = [d for f in frames for d in f.detections if d.id == 1 and d.known]
        self.assertTrue(sightings, "tag 1 was never seen")
        for d in sightings:
            self.assertFalse(d.used, "tag 1 (map entry 1 m off) was used")
            self.assertTrue(d.reason, "tag 1 was not used but no reason was given")
        rospy.loginfo("tag 1 rejected in %d frames: %s", len(sightings), sightings[0].reason)
        for f in frames:
            if f.seed_published:
                self.assertNotIn(1, [d.id for d in f.detections if d.used])
        # The right map, same frames: those frames did give seeds.
        self.assertTrue(any(f.seed_published for f in self.detections.since(0)))


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "tag_seeding", TagSeedingTest)
