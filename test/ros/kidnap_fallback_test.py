#!/usr/bin/env python3
"""rostest: a kidnap with no tag in view falls back to global localization
(kidnap_fallback.test).

scenarios/factory_kidnap_blind.yaml: the factory_kidnap teleport at t = 21 s
with the camera off from then on for 35 s. The scan stops fitting the map at
the old estimate, so the monitor declares KIDNAPPED; with no tag seed within
kidnap_fallback_timeout the node starts uniform global localization and says
so (status reason and a warning on /rosout).
"""

import os
import shutil
import tempfile
import unittest

import rospy
import rostest
from tag_amcl.msg import LocalizationStatus

from rostest_support import (SCENARIO_START_TIME, SIM_BAG_TOPICS, RosoutLog, TopicLog, play_bag,
                             subscriber_count, wait_until, write_sim_bag)

KIDNAP_TIME = SCENARIO_START_TIME + 21.0
BAG_SECONDS = 50.0


class KidnapFallbackTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("kidnap_fallback_test")
        cls.tmp = tempfile.mkdtemp(prefix="kidnap_fallback_")
        cls.bag = os.path.join(cls.tmp, "factory_kidnap_blind.bag")
        write_sim_bag("factory_kidnap_blind", cls.bag, 5.0, duration=BAG_SECONDS)
        cls.status = TopicLog("/tag_amcl/status", LocalizationStatus)
        cls.rosout = RosoutLog()
        if not cls.status.wait_for(timeout=30.0):
            raise RuntimeError("tag_amcl_node published no status")
        if not wait_until(lambda: subscriber_count("/camera/image_raw") >= 1 and
                          subscriber_count("/tag_seed") >= 1, 30.0):
            raise RuntimeError("the nodes did not subscribe")
        # Nothing here listens to the ground truth: play_bag waits for a subscriber on every topic it plays.
        play_bag(cls.bag, rate=2.0, timeout=240,
                 topics=[t for t in SIM_BAG_TOPICS if t != "/ground_truth"])
        end = SCENARIO_START_TIME + BAG_SECONDS - 1.0
        wait_until(lambda: cls.status.last() is not None and
                   cls.status.last().header.stamp.to_sec() >= end, 10.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_10_kidnap_then_fallback(self):
        states = [(s.header.stamp.to_sec(), s.state, s.reason) for s in self.status.since(0)]
        self.assertTrue(any(s[1] == LocalizationStatus.TRACKING and s[0] < KIDNAP_TIME for s in states),
                        "not tracking before the kidnap")
        kidnapped = next((s for s in states
                          if s[1] == LocalizationStatus.KIDNAPPED and s[0] >= KIDNAP_TIME), None)
        self.assertIsNotNone(kidnapped, "KIDNAPPED never declared after the kidnap")
        rospy.loginfo("KIDNAPPED %.2f s after the kidnap: %s", kidnapped[0] - KIDNAP_TIME, kidnapped[2])
        fallback = next((s for s in states
                         if s[0] >= kidnapped[0] and s[1] == LocalizationStatus.GLOBAL), None)
        self.assertIsNotNone(fallback, "no fallback to global localization")
        rospy.loginfo("GLOBAL %.2f s after KIDNAPPED: %s", fallback[0] - kidnapped[0], fallback[2])
        self.assertIn("kidnap_fallback_timeout", fallback[2])
        self.assertIsNotNone(self.rosout.find(r"uniform global localization", node="/tag_amcl",
                                              timeout=0.0), "the fallback was not logged")


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "kidnap_fallback", KidnapFallbackTest)
