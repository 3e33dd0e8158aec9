#!/usr/bin/env python3
"""rostest: live reconfiguration of tag_amcl_node (reconfigure.test).

A simulated robot (rostest_support.SimRobot: the box room, exact scans,
perfect odometry, our own /clock) drives its circle; the node tracks it from
an initial pose. A dynamic_reconfigure client (what rqt_reconfigure is)
changes its parameters while it tracks; the steps run in order:

  10  the server shows the values the node loaded (not the cfg's defaults)
  20  alphas, laser_max_beams, max_particles, kidnap_min_scan_fit changed:
      the state stays TRACKING, the next updates score the new number of
      beams and resample to at most the new particle count, the parameter
      server holds the new values
  30  min_particles above max_particles: refused with a warning, the
      values in use kept (the client gets them back), still TRACKING
  40  laser_max_beams beyond the cfg's range: clamped by dynamic_reconfigure
      to 2000, i.e. every valid beam scored
  50  laser_likelihood_max_dist and the laser model changed: the field and
      the model are rebuilt, TRACKING near the truth throughout
  60  restore_defaults: the defaults back, still TRACKING
"""

import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

import rospy  # noqa: E402
import rostest  # noqa: E402
from dynamic_reconfigure.client import Client  # noqa: E402
from geometry_msgs.msg import PoseWithCovarianceStamped  # noqa: E402
from tag_amcl.msg import LocalizationStatus  # noqa: E402

import rostest_support as support  # noqa: E402

NODE = "tag_amcl"
TRACK_XY = 0.10  # m
TRACK_YAW = 0.05  # rad
BEAMS = 181  # SimRobot's scan


class ReconfigureTest(support.SimNodeTestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tag_amcl_reconfigure_")
        cls.world = support.BoxWorld()
        map_yaml = cls.world.write_map(cls.tmp)
        cls.rosout = support.RosoutLog()
        cls.status = support.TopicLog("/%s/status" % NODE, LocalizationStatus)
        cls.poses = support.TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        # The robot stands at its start pose until the node has taken it as its
        # initial pose (a node that starts late under load would otherwise get
        # it where the robot was seconds ago).
        cls.sim = support.SimRobot(cls.world, speed=2.0)
        cls.sim.start()
        start = cls.sim.start_pose
        cls.node = support.NodeProcess(NODE, {
            "map_file": map_yaml,
            "initial_pose_x": start[0], "initial_pose_y": start[1], "initial_pose_a": start[2],
            "initial_cov_xx": 0.01, "initial_cov_yy": 0.01, "initial_cov_aa": 0.005,
            "min_particles": 300, "max_particles": 2000,
            "update_min_d": 0.1, "update_min_a": 0.2, "resample_interval": 1,
            "odom_alpha1": 0.1, "odom_alpha2": 0.1, "odom_alpha3": 0.1, "odom_alpha4": 0.1,
            "laser_max_beams": 60, "laser_z_hit": 0.9, "laser_z_rand": 0.1, "laser_sigma_hit": 0.1,
            "use_tag_seeds": False, "save_pose_rate": -1.0, "random_seed": 5,
        }, log_dir=cls.tmp)
        # On its stdout: the status of that transition can go out before our subscription is connected.
        if not support.wait_until(lambda: "state UNINITIALIZED -> TRACKING" in cls.node.stdout(), 30.0, period=0.05):
            raise RuntimeError("tag_amcl_node did not take its initial pose: %s" % cls.node.stderr()[-2000:])
        cls.sim.set(moving=True)
        cls.client = Client("/" + NODE, timeout=30)

    # Helpers ----------------------------------------------------------------------------
    def wait_updates(self, n, start=None):
        """The status messages of the next n filter updates."""
        start = self.status.count() if start is None else start
        first = self.status.wait_for(timeout=20.0, start=start)
        self.assertIsNotNone(first, "no status update")
        target = first.update_count + n
        last = self.status.wait_for(lambda m: m.update_count >= target, timeout=30.0, start=start)
        self.assertIsNotNone(last, "fewer than %d filter updates" % n)
        return [m for m in self.status.since(start) if m.update_count <= target]

    def assert_tracking_throughout(self, statuses):
        states = {m.state_name for m in statuses}
        self.assertEqual(states, {"TRACKING"}, "the state left TRACKING: %s" % states)

    def assert_near_truth(self):
        pose = self.poses.last()
        truth = self.sim.truth_at(pose.header.stamp)
        self.assertIsNotNone(truth)
        xy, yaw = support.pose_error(pose, truth)
        self.assertLessEqual(xy, TRACK_XY)
        self.assertLessEqual(yaw, TRACK_YAW)

    # 10 ---------------------------------------------------------------------------------
    def test_10_the_server_shows_the_loaded_values(self):
        self.assertIsNotNone(self.status.wait_for(lambda m: m.state_name == "TRACKING", timeout=30.0))
        config = self.client.get_configuration(timeout=10)
        self.assertEqual(config["max_particles"], 2000)
        self.assertEqual(config["laser_max_beams"], 60)
        self.assertAlmostEqual(config["odom_alpha1"], 0.1)
        self.assertEqual(config["odom_model_type"], "diff-corrected")  # ours, not amcl's "diff"
        self.assertEqual(self.wait_updates(2)[-1].scored_beams, 60)

    # 20 ---------------------------------------------------------------------------------
    def test_20_live_changes_keep_tracking(self):
        log_start = self.rosout.count()
        config = self.client.update_configuration({
            "odom_alpha1": 0.3, "odom_alpha2": 0.3, "odom_alpha3": 0.3, "odom_alpha4": 0.3,
            "laser_max_beams": 30, "max_particles": 400, "kidnap_min_scan_fit": 0.2})
        self.assertEqual(config["laser_max_beams"], 30)
        self.assertEqual(config["max_particles"], 400)
        self.assertIsNotNone(self.rosout.find(r"reconfigured \(.*laser_max_beams: 60 -> 30.*\); the particle set "
                                              r"and the state TRACKING are kept", node="/" + NODE, min_level=0,
                                              start=log_start, timeout=10.0))
        statuses = self.wait_updates(4)
        self.assert_tracking_throughout(statuses)
        self.assertEqual(statuses[-1].scored_beams, 30)
        self.assertLessEqual(statuses[-1].particle_count, 400)
        self.assertEqual(rospy.get_param("/%s/laser_max_beams" % NODE), 30)
        self.assertAlmostEqual(rospy.get_param("/%s/kidnap_min_scan_fit" % NODE), 0.2)
        self.assert_near_truth()
        self.assert_alive()

    # 30 ---------------------------------------------------------------------------------
    def test_30_invalid_values_are_refused(self):
        log_start = self.rosout.count()
        config = self.client.update_configuration({"min_particles": 900})
        self.assertEqual(config["min_particles"], 300, "min_particles above max_particles was accepted")
        self.assertEqual(config["max_particles"], 400)
        warning = self.rosout.find(r"reconfiguration refused, the values in use are kept: .*min_particles",
                                   node="/" + NODE, start=log_start, timeout=10.0)
        self.assertIsNotNone(warning)
        self.assertEqual(rospy.get_param("/%s/min_particles" % NODE), 300)
        self.assert_tracking_throughout(self.wait_updates(2))
        self.assert_alive()

    # 40 ---------------------------------------------------------------------------------
    def test_40_out_of_range_is_clamped(self):
        config = self.client.update_configuration({"laser_max_beams": 5000})
        self.assertEqual(config["laser_max_beams"], 2000)
        statuses = self.wait_updates(3)
        self.assertEqual(statuses[-1].scored_beams, BEAMS, "every valid beam scored")
        self.assert_tracking_throughout(statuses)

    # 50 ---------------------------------------------------------------------------------
    def test_50_the_field_and_the_model_are_rebuilt(self):
        self.client.update_configuration({"laser_likelihood_max_dist": 1.0, "laser_model_type": "likelihood_field_prob",
                                          "laser_max_beams": 60})
        statuses = self.wait_updates(5)
        self.assert_tracking_throughout(statuses)
        self.assert_near_truth()
        self.assert_alive()

    # 60 ---------------------------------------------------------------------------------
    def test_60_restore_defaults(self):
        config = self.client.update_configuration({"restore_defaults": True})
        self.assertFalse(config["restore_defaults"])
        self.assertEqual(config["max_particles"], 5000)
        self.assertEqual(config["laser_max_beams"], 30)
        self.assertEqual(config["laser_model_type"], "likelihood_field")
        statuses = self.wait_updates(4)
        self.assert_tracking_throughout(statuses)
        self.assertEqual(statuses[-1].scored_beams, 30)
        self.assert_near_truth()
        self.assert_alive()


if __name__ == "__main__":
    rospy.init_node("reconfigure_test")
    rostest.rosrun("tag_amcl", "reconfigure", ReconfigureTest)
