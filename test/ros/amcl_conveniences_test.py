#!/usr/bin/env python3
"""rostest: amcl's conveniences in tag_amcl_node (amcl_conveniences.test).

A simulated robot (rostest_support.SimRobot: the box room, exact scans,
perfect odometry, our own /clock) drives its circle; the node is started
with use_map_topic false and save_pose_rate 5 Hz. The steps run in order:

  10  use_map_topic false: the node asks static_map, which appears only
      later; once it answers, the node localizes in that map
  20  save_pose_rate: while TRACKING, ~initial_pose_* / ~initial_cov_* hold
      an estimate the node published (and ~saved_* its odometry and stamp)
  30  killed (SIGKILL) while tracking, restarted seconds later under the same
      master while the robot drove on: TRACKING at its first update, at the
      robot's pose (the saved pose carried by the odometry since), not where
      it was saved
  35  the same with a saved pose from another run (saved "later" than now,
      as after a bag or a simulator started again): not used, removed from
      the parameter server, the node starts UNINITIALIZED
  40  set_map: the same room in a map frame shifted by (2, 1) m with the
      pose in it: TRACKING in the new frame
  50  set_map with a malformed map: success false, one error line, the node
      tracks on in the map it had
  60  global localization: the saved pose is removed from the parameter
      server (a restart must not resume from a pose the node no longer believes)
"""

import math
import os
import re
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

import rospy  # noqa: E402
import rostest  # noqa: E402
from geometry_msgs.msg import PoseWithCovarianceStamped  # noqa: E402
from nav_msgs.srv import GetMap, GetMapResponse, SetMap, SetMapRequest  # noqa: E402
from tag_amcl.msg import LocalizationStatus  # noqa: E402

import rostest_support as support  # noqa: E402
from rostest_support import Empty  # noqa: E402

NODE = "tag_amcl"
SAVE_RATE = 5.0  # Hz
TRACK_XY = 0.10  # m
TRACK_YAW = 0.05  # rad
SHIFT = (2.0, 1.0)  # m: the map frame of step 40 relative to the first
SAVED_KEYS = ["initial_pose_x", "initial_pose_y", "initial_pose_a", "initial_cov_xx", "initial_cov_yy",
              "initial_cov_aa", "saved_pose"]
TRACKING = LocalizationStatus.TRACKING


def node_params(start_pose):
    return {
        "use_map_topic": False,
        "save_pose_rate": SAVE_RATE,
        "initial_pose_x": start_pose[0], "initial_pose_y": start_pose[1], "initial_pose_a": start_pose[2],
        "initial_cov_xx": 0.01, "initial_cov_yy": 0.01, "initial_cov_aa": 0.005,
        "min_particles": 300, "max_particles": 2000,
        "update_min_d": 0.1, "update_min_a": 0.2,
        "odom_model_type": "diff-corrected",
        "odom_alpha1": 0.1, "odom_alpha2": 0.1, "odom_alpha3": 0.1, "odom_alpha4": 0.1,
        "laser_max_beams": 60, "laser_z_hit": 0.9, "laser_z_rand": 0.1, "laser_sigma_hit": 0.1,
        "use_tag_seeds": False,
        "random_seed": 3,
    }


class AmclConveniencesTest(support.SimNodeTestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tag_amcl_conveniences_")
        cls.world = support.BoxWorld()
        cls.rosout = support.RosoutLog()
        cls.status = support.TopicLog("/%s/status" % NODE, LocalizationStatus)
        cls.poses = support.TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        cls.map_requests = 0
        cls.static_map = None
        # Standing at the start pose until the node has its map and initial pose
        # (test_10): under load the map can come seconds after the start.
        cls.sim = support.SimRobot(cls.world, speed=2.0)
        cls.sim.start()
        cls.node = support.NodeProcess(NODE, node_params(cls.sim.start_pose), log_dir=cls.tmp)

    # Helpers ----------------------------------------------------------------------------
    def wait_log(self, pattern, timeout=20.0):
        """A line of the node's output (not /rosout: a node's first lines go out before
        anyone is connected to its /rosout publisher)."""
        regex = re.compile(pattern)
        return support.wait_until(lambda: regex.search(self.node.stdout() + self.node.stderr()) is not None,
                                  timeout, period=0.05)

    def param(self, key):
        return rospy.get_param("/%s/%s" % (NODE, key))

    def wait_tracking_near(self, shift=(0.0, 0.0), start=0, timeout=30.0):
        """The first amcl_pose after `start` within TRACK_XY / TRACK_YAW of the truth (moved by
        `shift` into the map frame in use) while the state is TRACKING."""
        def near(msg):
            truth = self.sim.truth_at(msg.header.stamp)
            if truth is None:
                return False
            xy, yaw = support.pose_error(msg, (truth[0] + shift[0], truth[1] + shift[1], truth[2]))
            status = self.status.last()
            return xy <= TRACK_XY and yaw <= TRACK_YAW and status is not None and status.state == TRACKING
        return self.poses.wait_for(near, timeout=timeout, start=start)

    def serve_static_map(self, request):
        type(self).map_requests += 1
        return GetMapResponse(map=self.world.occupancy_grid())

    def set_map(self, grid, pose, stamp=None):
        rospy.wait_for_service("/set_map", 10.0)
        request = SetMapRequest(map=grid)
        request.initial_pose = support.initial_pose_msg(pose, stamp=stamp, variances=(0.01, 0.01, 0.005))
        return rospy.ServiceProxy("/set_map", SetMap)(request)

    # 10 ---------------------------------------------------------------------------------
    def test_10_static_map_when_use_map_topic_is_false(self):
        self.assertTrue(self.wait_log(r"requesting the map from /static_map", timeout=20.0),
                             "the node did not say it asks static_map")
        self.sim.wait_sim(1.0)
        self.assertIsNone(self.poses.last(), "a pose before any map")
        type(self).static_map = rospy.Service("/static_map", GetMap, self.serve_static_map)
        self.assertTrue(self.wait_log(r"received a \d+x\d+ map .* from /static_map", timeout=20.0))
        self.assertTrue(self.wait_log(r"state UNINITIALIZED -> TRACKING", timeout=20.0))
        self.sim.set(moving=True)
        self.assertIsNotNone(self.wait_tracking_near(), "not TRACKING near the truth in the static_map map")
        self.assertEqual(self.map_requests, 1, "static_map is asked once, as amcl does")
        self.assert_alive()

    # 20 ---------------------------------------------------------------------------------
    def test_20_save_pose_rate_stores_the_estimate(self):
        # Two saves apart: the node writes at SAVE_RATE while tracking.
        ok = support.wait_until(lambda: rospy.has_param("/%s/saved_pose/stamp" % NODE), 10.0)
        self.assertTrue(ok, "nothing saved after 10 s of tracking")
        first = self.param("saved_pose/stamp")
        self.assertTrue(support.wait_until(lambda: self.param("saved_pose/stamp") != first, 10.0),
                        "the saved pose is not renewed")
        # The node writes ~saved_pose in one call, then the amcl keys one by one,
        # so a read can fall between two saves: take the whole namespace in one
        # call and retry until all of its keys are those of one published amcl_pose.
        def matches(saved, msg):
            p, c = msg.pose.pose, msg.pose.covariance
            return all(abs(a - b) < 1e-9 for a, b in (
                (saved["initial_pose_x"], p.position.x), (saved["initial_pose_y"], p.position.y),
                (saved["initial_cov_xx"], c[0]), (saved["initial_cov_yy"], c[7]),
                (saved["initial_cov_aa"], c[35]))) and \
                abs(saved["initial_pose_a"] - support.yaw_of(p.orientation)) < 1e-6 and \
                all(abs(saved["saved_pose"][k] - saved[amcl]) < 1e-12 for k, amcl in (
                    ("x", "initial_pose_x"), ("y", "initial_pose_y"), ("a", "initial_pose_a"),
                    ("cov_xx", "initial_cov_xx"), ("cov_aa", "initial_cov_aa")))
        saved, msg = None, None
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline:
            stamps = {support.stamp_key(m.header.stamp): m for m in self.poses.since(0)}
            saved = rospy.get_param("/" + NODE)
            record = saved.get("saved_pose", {})
            msg = stamps.get(support.stamp_key(rospy.Time.from_sec(record.get("stamp", 0.0))))
            if msg is not None and all(k in saved for k in SAVED_KEYS) and matches(saved, msg):
                break
            time.sleep(0.05)
        self.assertIsNotNone(msg, "the saved stamp is not the stamp of a published amcl_pose")
        p, c = msg.pose.pose, msg.pose.covariance
        self.assertAlmostEqual(saved["initial_pose_x"], p.position.x, places=9)
        self.assertAlmostEqual(saved["initial_pose_y"], p.position.y, places=9)
        self.assertAlmostEqual(saved["initial_pose_a"], support.yaw_of(p.orientation), places=6)
        self.assertAlmostEqual(saved["initial_cov_xx"], c[0], places=9)
        self.assertAlmostEqual(saved["initial_cov_yy"], c[7], places=9)
        self.assertAlmostEqual(saved["initial_cov_aa"], c[35], places=9)
        odom = self.sim.odom_by_stamp[support.stamp_key(msg.header.stamp)]
        self.assertAlmostEqual(saved["saved_pose"]["odom_x"], odom[0], places=6)
        self.assertAlmostEqual(saved["saved_pose"]["odom_y"], odom[1], places=6)
        # The pose the amcl keys held before (the previous save): what a restart
        # accepts from a node killed while writing them.
        self.assertIn("before_x", saved["saved_pose"])

    # 30 ---------------------------------------------------------------------------------
    def test_30_restart_resumes_where_the_robot_is(self):
        self.assertIsNotNone(self.wait_tracking_near(start=max(self.poses.count() - 1, 0)))
        self.node.process.kill()
        self.node.wait(10.0)
        self.node.stop()
        saved = (self.param("saved_pose/x"), self.param("saved_pose/y"), self.param("saved_pose/a"))
        # As if killed while writing the amcl keys: the heading still the save before.
        rospy.set_param("/%s/initial_pose_a" % NODE, self.param("saved_pose/before_a"))
        self.sim.wait_sim(4.0)  # the robot drives on while no localizer runs
        status_start, pose_start = self.status.count(), self.poses.count()
        type(self).node = support.NodeProcess(NODE, None, log_dir=self.tmp)  # the parameters as left
        self.assertTrue(self.wait_log(r"a pose saved by a previous run", timeout=20.0))
        first = self.poses.wait_for(timeout=30.0, start=pose_start)
        self.assertIsNotNone(first, "no amcl_pose after the restart")
        truth = self.sim.truth_at(first.header.stamp)
        moved = math.hypot(truth[0] - saved[0], truth[1] - saved[1])
        print("restart: the robot moved %.2f m since the save; first pose %.3f m, %.4f rad off" % ((moved,) + support.pose_error(first, truth)))
        self.assertGreater(moved, 0.5, "the robot must have moved for this step to show anything")
        xy, yaw = support.pose_error(first, truth)
        self.assertLessEqual(xy, TRACK_XY, "first pose after the restart %.3f m off (the robot moved %.2f m "
                             "since the save)" % (xy, moved))
        self.assertLessEqual(yaw, TRACK_YAW)
        updated = self.status.wait_for(lambda m: m.update_count >= 1, timeout=10.0, start=status_start)
        self.assertIsNotNone(updated)
        self.assertEqual(updated.state, TRACKING, "not TRACKING at the first update after the restart")
        self.assertTrue(self.wait_log(r"resumed from the pose saved .* carried", timeout=5.0))
        self.assert_alive()

    # 35 ---------------------------------------------------------------------------------
    def test_35_a_pose_saved_by_another_run_is_not_used(self):
        self.assertIsNotNone(self.wait_tracking_near(start=max(self.poses.count() - 1, 0)))
        self.node.process.kill()
        self.node.wait(10.0)
        self.node.stop()
        # Saved 100 s "after" now: another timeline (the amcl keys still hold the pose).
        rospy.set_param("/%s/saved_pose/stamp" % NODE, self.sim.now().to_sec() + 100.0)
        status_start, pose_start = self.status.count(), self.poses.count()
        type(self).node = support.NodeProcess(NODE, None, log_dir=self.tmp)
        self.assertTrue(self.wait_log(r"the saved pose is from another run .*: not used", timeout=30.0),
                        self.node.stdout()[-2000:])
        gone = support.wait_until(lambda: not any(rospy.has_param("/%s/%s" % (NODE, k)) for k in SAVED_KEYS),
                                  10.0)
        self.assertTrue(gone, "the saved pose of another run is left on the parameter server")
        self.sim.wait_sim(2.0)
        self.assertEqual(self.poses.count(), pose_start, "a pose published from another run's saved pose")
        last = self.status.wait_for(timeout=10.0, start=status_start)
        self.assertIsNotNone(last)
        self.assertEqual(self.status.last().state, LocalizationStatus.UNINITIALIZED)
        self.assert_alive()

    # 40 ---------------------------------------------------------------------------------
    def test_40_set_map_switches_maps(self):
        self.assertTrue(support.wait_until(lambda: self.sim.truth_at(self.sim.now()) is not None, 5.0))
        now = self.sim.now()
        truth = self.sim.truth_at(now)
        start = self.poses.count()
        # Stamped: the node carries the pose to its own now by odometry, as with initialpose.
        response = self.set_map(self.world.occupancy_grid(origin_shift=SHIFT),
                                (truth[0] + SHIFT[0], truth[1] + SHIFT[1], truth[2]), stamp=now)
        self.assertTrue(response.success)
        self.assertTrue(self.wait_log(r"received a \d+x\d+ map .* from /set_map", timeout=10.0))
        self.assertIsNotNone(self.wait_tracking_near(shift=SHIFT, start=start),
                             "not TRACKING in the shifted map after set_map")
        self.assert_alive()

    # 50 ---------------------------------------------------------------------------------
    def test_50_set_map_refuses_a_malformed_map(self):
        grid = self.world.occupancy_grid(origin_shift=SHIFT)
        grid.data = grid.data[:-10]
        truth = self.sim.truth_at(self.sim.now()) or self.sim.start_pose
        log_start = self.rosout.count()
        response = self.set_map(grid, truth)
        self.assertFalse(response.success)
        self.assertIsNotNone(self.rosout.find(r"ignoring malformed map from /set_map", node="/" + NODE,
                                              start=log_start, timeout=10.0))
        self.assertIsNotNone(self.wait_tracking_near(shift=SHIFT, start=self.poses.count()),
                             "the node must track on in the map it had")
        self.assert_alive()

    # 60 ---------------------------------------------------------------------------------
    def test_60_global_localization_forgets_the_saved_pose(self):
        self.assertTrue(rospy.has_param("/%s/initial_pose_x" % NODE))
        self.sim.set(moving=False)  # no filter update, no convergence: nothing saved again
        rospy.wait_for_service("/global_localization", 10.0)
        rospy.ServiceProxy("/global_localization", Empty)()
        gone = support.wait_until(lambda: not any(rospy.has_param("/%s/%s" % (NODE, k)) for k in SAVED_KEYS),
                                  10.0)
        self.assertTrue(gone, "saved keys left: %s" % [k for k in SAVED_KEYS
                                                       if rospy.has_param("/%s/%s" % (NODE, k))])
        self.assertTrue(self.wait_log(r"the saved pose is removed", timeout=5.0))
        self.assert_alive()


if __name__ == "__main__":
    rospy.init_node("amcl_conveniences_test")
    rostest.rosrun("tag_amcl", "amcl_conveniences", AmclConveniencesTest)
