#!/usr/bin/env python3
"""rostest: a kidnap with no tag in view is found by the recovery hypotheses
(kidnap_blind.test).

scenarios/factory_kidnap_blind.yaml: the factory_kidnap teleport at t = 21 s
with the camera off from then on for 35 s, so no tag seed can help. The
scan passes through mapped walls at the old estimate, the monitor declares
KIDNAPPED within 5 s of driving, keeps the tracked set and searches beside
it; the hypothesis that explains the scans better takes over ("recovered
without tags"), and the final pose is within 0.1 m / 2 degrees of the truth.
Never GLOBAL: the uniform fallback is off by default.
"""

import math
import shutil
import unittest

import rospy
import rostest
from tag_amcl.msg import LocalizationStatus

from rostest_support import (SCENARIO_START_TIME, RosoutLog, assert_final_pose, localization_logs, play_bag,
                             temp_dir_with_sim_bag, wait_for_amcl_and_tag_localizer, wait_for_pose_until)

KIDNAP_TIME = SCENARIO_START_TIME + 21.0
BAG_SECONDS = 50.0
# The robot stands at the kidnap's target until t = 23 s (path time 42 s), so
# the 5 s of driving are counted from there.
MAX_DETECTION_DELAY = 2.0 + 5.0
MAX_XY_ERROR = 0.1
MAX_YAW_ERROR = math.radians(2.0)


class KidnapBlindTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("kidnap_blind_test")
        cls.tmp, cls.bag = temp_dir_with_sim_bag("kidnap_blind_", "factory_kidnap_blind", 5.0, duration=BAG_SECONDS)
        cls.status, cls.poses, cls.truth = localization_logs()
        cls.rosout = RosoutLog()
        wait_for_amcl_and_tag_localizer(cls.status)
        play_bag(cls.bag, rate=2.0, timeout=240)
        wait_for_pose_until(cls.poses, SCENARIO_START_TIME + BAG_SECONDS - 1.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_10_kidnap_then_recovery_without_tags(self):
        states = [(s.header.stamp.to_sec(), s.state, s.reason) for s in self.status.since(0)]
        self.assertTrue(any(s[1] == LocalizationStatus.TRACKING and s[0] < KIDNAP_TIME for s in states),
                        "not tracking before the kidnap")
        kidnapped = next((s for s in states
                          if s[1] == LocalizationStatus.KIDNAPPED and s[0] >= KIDNAP_TIME), None)
        self.assertIsNotNone(kidnapped, "KIDNAPPED never declared after the kidnap")
        rospy.loginfo("KIDNAPPED %.2f s after the kidnap: %s", kidnapped[0] - KIDNAP_TIME, kidnapped[2])
        self.assertLessEqual(kidnapped[0], KIDNAP_TIME + MAX_DETECTION_DELAY)
        self.assertIn("pass through mapped walls", kidnapped[2])
        self.assertTrue(any(s.recovery_active for s in self.status.since(0)
                            if s.state == LocalizationStatus.KIDNAPPED), "no recovery hypotheses while KIDNAPPED")
        recovered = next((s for s in states
                          if s[0] > kidnapped[0] and s[1] == LocalizationStatus.TRACKING), None)
        self.assertIsNotNone(recovered, "never TRACKING again without tags")
        rospy.loginfo("TRACKING %.2f s after KIDNAPPED: %s", recovered[0] - kidnapped[0], recovered[2])
        self.assertIn("recovered without tags", recovered[2])
        self.assertFalse(any(s[1] == LocalizationStatus.GLOBAL for s in states if s[0] >= KIDNAP_TIME),
                         "fell back to uniform global localization")
        self.assertIsNotNone(self.rosout.find(r"TRACKING -> KIDNAPPED", node="/tag_amcl", timeout=0.0),
                             "the kidnap was not logged")

    def test_20_final_pose(self):
        assert_final_pose(self, self.poses, self.truth, MAX_XY_ERROR, MAX_YAW_ERROR)


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "kidnap_blind", KidnapBlindTest)
