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
  40  every frame is decoded until tag_amcl_node tracks and wants no seed,
      then tracking_detection_rate frames per second
"""

import math
import shutil
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseWithCovarianceStamped
from tag_amcl.msg import LocalizationStatus, TagDetectionArray

from rostest_support import (SCENARIO_START_TIME, TopicLog, localization_logs, play_bag, pose_error,
                             subscriber_count, temp_dir_with_sim_bag, truth_at, wait_until)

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
        cls.tmp, cls.bag = temp_dir_with_sim_bag("tag_seeding_", "factory", CAMERA_RATE, duration=BAG_SECONDS)
        cls.status, cls.poses, cls.truth = localization_logs()
        cls.detections = TopicLog("/tag_localizer/detections", TagDetectionArray)
        cls.wrong = TopicLog("/tag_localizer_wrong/detections", TagDetectionArray)
        cls.seeds_wrong = TopicLog("/tag_seed_wrong_map", PoseWithCovarianceStamped)
        # The latched start-up status says the node is up.
        if not cls.status.wait_for(timeout=30.0):
            raise RuntimeError("tag_amcl_node published no status")
        cls.first_status = cls.status.last()
        # Both tag localizers must be subscribed before the bag starts.
        if not wait_until(lambda: subscriber_count("/camera/image_raw") >= 2, 30.0):
            raise RuntimeError("the tag localizers did not subscribe to /camera/image_raw")
        play_bag(cls.bag, timeout=180)
        # The last frames still drain through both localizers: wait for them.
        last_frame = SCENARIO_START_TIME + BAG_SECONDS - 2.0 / CAMERA_RATE

        def drained(log):
            return log.last() is not None and log.last().header.stamp.to_sec() >= last_frame

        wait_until(lambda: drained(cls.detections) and drained(cls.wrong), 10.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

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
        truth = truth_at(self.truth, pose.header.stamp)
        self.assertIsNotNone(truth, "no ground truth at the pose's stamp")
        xy_error, yaw_error = pose_error(pose, truth)
        rospy.loginfo("pose %.3f s after the frame: error %.4f m, %.3f deg",
                      pose.header.stamp.to_sec() - t0, xy_error, math.degrees(yaw_error))
        self.assertLessEqual(xy_error, MAX_XY_ERROR)
        self.assertLessEqual(yaw_error, MAX_YAW_ERROR)

    def test_25_corners_refined_in_the_node(self):
        # The node's detector refines the corners of tags large enough in the
        # image (refine_corners, on in config/tag_localizer.yaml).
        tags = [d for f in self.detections.since(0) for d in f.detections if d.known and d.range > 0.0]
        self.assertTrue(tags, "no known tag was measured")
        refined = sum(1 for d in tags if d.corners_refined)
        near = [d for d in tags if d.range < 3.0]
        rospy.loginfo("corners refined for %d of %d measured tag views (%d of %d within 3 m)", refined, len(tags),
                      sum(1 for d in near if d.corners_refined), len(near))
        self.assertTrue(near, "no tag seen within 3 m")
        self.assertTrue(all(d.corners_refined for d in near), "a tag within 3 m kept libapriltag's corners")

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

    def test_40_frames_decoded_at_the_tracking_rate_while_tracking(self):
        # tracking_detection_rate (config/tag_localizer.yaml): every frame until
        # tag_amcl_node tracks and wants no seed, then that many per second.
        rate = rospy.get_param("/tag_localizer/tracking_detection_rate")
        calm = [s for s in self.status.since(0)
                if s.state == LocalizationStatus.TRACKING and not s.seed_wanted]
        self.assertTrue(calm, "tag_amcl_node never reported TRACKING without seed_wanted")
        t_calm = calm[0].header.stamp.to_sec()
        frames = [f.header.stamp.to_sec() for f in self.detections.since(0)]
        first = frames[0]
        seeded = next(s.header.stamp.to_sec() for s in self.status.since(0)
                      if s.state != LocalizationStatus.UNINITIALIZED)
        before = [t for t in frames if t <= seeded]
        # Until the seed: every camera frame (one per 1 / CAMERA_RATE s).
        expected = int(round((seeded - first) * CAMERA_RATE)) + 1
        self.assertGreaterEqual(len(before), expected - 1, "frames decoded before the seed: %s" % before)
        later = [t for t in frames if t > t_calm + 0.5]
        span = max(frames) - (t_calm + 0.5)
        rospy.loginfo("decoded %d frames before the seed, %d over the %.1f s of tracking after it (rate %.1f Hz)",
                      len(before), len(later), span, rate)
        self.assertGreater(span, 3.0, "too little tracking in the bag to tell")
        self.assertLessEqual(len(later), span * rate + 1.0)
        # The next frame at least 1 / rate after the last one: on the camera's
        # frame grid that is every ceil(CAMERA_RATE / rate)-th frame.
        period = math.ceil(CAMERA_RATE / rate - 1e-9) / CAMERA_RATE
        self.assertGreaterEqual(len(later), span / period - 1.0)


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "tag_seeding", TagSeedingTest)
