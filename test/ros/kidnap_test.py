#!/usr/bin/env python3
"""rostest: a kidnap detected from the tags and recovered (kidnap.test).

scenarios/factory_kidnap.yaml: seeded at the start in front of M0, tracking
to t = 21 s, then teleported in front of M5 (tags in view at once). Played
from a bag written at test time (camera 10 Hz):

  10  TRACKING before the kidnap
  20  KIDNAPPED within 2 s of the kidnap, and TRACKING again within 1 s of
      the first dual-tag seed after KIDNAPPED was declared
  30  the pose at the end of the run within the steady tracking error of
      this system on this map (0.10 m / 2 deg; a failed recovery is metres off)
"""

import math
import shutil
import unittest

import rospy
import rostest
from tag_amcl.msg import LocalizationStatus, TagDetectionArray

from rostest_support import (SCENARIO_START_TIME, RosoutLog, TopicLog, assert_final_pose, localization_logs,
                             play_bag, temp_dir_with_sim_bag, wait_for_amcl_and_tag_localizer,
                             wait_for_pose_until)

KIDNAP_TIME = SCENARIO_START_TIME + 21.0
BAG_SECONDS = 45.0
CAMERA_RATE = 10.0
MAX_DETECTION_DELAY = 2.0  # s from the kidnap to KIDNAPPED
MAX_RECOVERY_DELAY = 1.0   # s from the next tag seed to TRACKING
# The final pose is one draw from the steady tracking error (the robot stands
# still at the end: no update after its last move). Measured with
# tag_amcl_sim_run --method proposed on this scenario, seeds 1-3, every
# TRACKING update after the recovery (861): median 3.4-3.6 cm, p99 8.1 cm, max
# 8.4 cm; yaw max 1.64 deg. The former bound (0.05 m / 1 deg) lay inside that
# distribution: finals of 0.040-0.048 m failed now and then. About 1 cm of
# the error is the simulator's walls on cell faces while the likelihood field
# measures to cell centres (the same world on a 1 cm map: median 2.4-2.9 cm).
MAX_XY_ERROR = 0.10
MAX_YAW_ERROR = math.radians(2.0)


class KidnapTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("kidnap_test")
        cls.tmp, cls.bag = temp_dir_with_sim_bag("kidnap_", "factory_kidnap", CAMERA_RATE)
        cls.status, cls.poses, cls.truth = localization_logs()
        cls.detections = TopicLog("/tag_localizer/detections", TagDetectionArray)
        cls.rosout = RosoutLog()
        wait_for_amcl_and_tag_localizer(cls.status)
        play_bag(cls.bag, timeout=240)
        wait_for_pose_until(cls.poses, SCENARIO_START_TIME + BAG_SECONDS - 1.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def states(self):
        return [(s.header.stamp.to_sec(), s.state, s.reason) for s in self.status.since(0)]

    def test_10_tracking_before_the_kidnap(self):
        before = [s for s in self.states() if s[0] < KIDNAP_TIME]
        self.assertTrue(before, "no status before the kidnap")
        self.assertEqual(before[-1][1], LocalizationStatus.TRACKING, before[-1])

    def test_20_detected_and_recovered(self):
        states = self.states()
        kidnapped = next((s for s in states if s[1] == LocalizationStatus.KIDNAPPED), None)
        self.assertIsNotNone(kidnapped, "KIDNAPPED never declared")
        rospy.loginfo("KIDNAPPED %.3f s after the kidnap: %s", kidnapped[0] - KIDNAP_TIME, kidnapped[2])
        self.assertGreaterEqual(kidnapped[0], KIDNAP_TIME)
        self.assertLessEqual(kidnapped[0], KIDNAP_TIME + MAX_DETECTION_DELAY)
        self.assertIsNotNone(self.rosout.find(r"TRACKING -> KIDNAPPED", node="/tag_amcl", timeout=0.0),
                             "the transition was not logged")

        seed_frame = next((f for f in self.detections.since(0)
                           if f.seed_published and f.header.stamp.to_sec() >= kidnapped[0]), None)
        self.assertIsNotNone(seed_frame, "no tag seed after KIDNAPPED")
        t_seed = seed_frame.header.stamp.to_sec()
        tracking = next((s for s in states
                         if s[0] >= kidnapped[0] and s[1] == LocalizationStatus.TRACKING), None)
        self.assertIsNotNone(tracking, "never TRACKING again")
        rospy.loginfo("TRACKING %.3f s after the first seed after KIDNAPPED (%s)",
                      tracking[0] - t_seed, tracking[2])
        self.assertLessEqual(tracking[0], t_seed + MAX_RECOVERY_DELAY)

    def test_30_final_pose(self):
        assert_final_pose(self, self.poses, self.truth, MAX_XY_ERROR, MAX_YAW_ERROR)


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "kidnap", KidnapTest)
