#!/usr/bin/env python3
"""rostest: tag_amcl_node's ROS interface, as a drop-in for ROS amcl.

A simulated robot (test/ros/rostest_support.py: a generated room map, exact
scans, perfect odometry, our own /clock) feeds a tag_amcl_node started
without initial_pose_*; the steps run in order (numbered methods):

  00-02  bad configurations exit non-zero with one clear stderr line
  10     map_file: the map is published latched on `map`, cell for cell
  20     UNINITIALIZED: no map -> odom, no amcl_pose while scans arrive
  30     initialpose in the wrong frame is rejected with a warning
  40     initialpose in `map`: CONVERGING -> TRACKING, pose and tf right
  50     amcl_pose covariance (0, 7, 35) filled
  60     wrong-frame initialpose after initialization leaves the pose alone
  70     request_nomotion_update makes exactly the next scan update
  80     /diagnostics OK while tracking
  90     global_localization spreads the cloud over the free space (GLOBAL)
"""

import math
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

import numpy as np  # noqa: E402
import rospy  # noqa: E402
import rostest  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from geometry_msgs.msg import PoseArray, PoseWithCovarianceStamped  # noqa: E402
from nav_msgs.msg import OccupancyGrid  # noqa: E402
from tag_amcl.msg import LocalizationStatus  # noqa: E402

import rostest_support as support  # noqa: E402
from rostest_support import Empty  # noqa: E402

NODE = "tag_amcl"
MAX_PARTICLES = 2000
ANSI = re.compile(r"\x1b\[[0-9;]*m")


def node_params(map_yaml):
    return {
        "map_file": map_yaml,
        "min_particles": 300,
        "max_particles": MAX_PARTICLES,
        "resample_interval": 2,  # amcl's default: the first update after a reset keeps the set
        "update_min_d": 0.1,
        "update_min_a": 0.2,
        "odom_model_type": "diff-corrected",
        "odom_alpha1": 0.1, "odom_alpha2": 0.1, "odom_alpha3": 0.1, "odom_alpha4": 0.1,
        "laser_max_beams": 60,
        "laser_z_hit": 0.9, "laser_z_rand": 0.1, "laser_sigma_hit": 0.1,
        "laser_likelihood_max_dist": 2.0,
        "transform_tolerance": 0.1,
        "random_seed": 7,
    }


def stderr_lines(process):
    return [ANSI.sub("", line).strip() for line in process.stderr().splitlines() if line.strip()]


class InterfaceTest(support.SimNodeTestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tag_amcl_interface_")
        cls.world = support.BoxWorld()
        cls.map_yaml = cls.world.write_map(cls.tmp)
        cls.rosout = support.RosoutLog()
        cls.tf = support.TfWatch()
        cls.status = support.TopicLog("/%s/status" % NODE, LocalizationStatus)
        cls.poses = support.TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        cls.clouds = support.TopicLog("/particlecloud", PoseArray)
        cls.diagnostics = support.TopicLog("/diagnostics", DiagnosticArray)
        cls.initialpose = rospy.Publisher("/initialpose", PoseWithCovarianceStamped,
                                          queue_size=5)
        cls.sim = support.SimRobot(cls.world, speed=2.0)
        cls.sim.start()
        cls.node = support.NodeProcess(NODE, node_params(cls.map_yaml), log_dir=cls.tmp)
        ok = support.wait_for_subscriber(NODE, "/scan", 30.0)
        ok = ok and support.wait_until(lambda: cls.initialpose.get_num_connections() > 0, 20.0)
        if not ok:
            raise RuntimeError("tag_amcl_node did not come up: %s" % cls.node.stderr())

    # Helpers --------------------------------------------------------------------------
    def diagnostic(self, message):
        for status in message.status:
            if status.name.endswith("Localization"):
                return status
        return None

    def scans_processed(self, message):
        status = self.diagnostic(message)
        if status is None:
            return None
        for kv in status.values:
            if kv.key == "scans processed":
                return int(kv.value)
        return None

    def wait_scans_processed(self, more, timeout=20.0):
        """Waits until /diagnostics reports `more` scans processed beyond the current count."""
        current = self.diagnostics.wait_for(lambda m: self.scans_processed(m) is not None,
                                            timeout=timeout, start=max(self.diagnostics.count() - 1, 0))
        self.assertIsNotNone(current, "no /diagnostics with 'scans processed' from the node")
        target = self.scans_processed(current) + more
        later = self.diagnostics.wait_for(
            lambda m: (self.scans_processed(m) or 0) >= target, timeout=timeout,
            start=self.diagnostics.count() - 1)
        self.assertIsNotNone(later, "the node did not process %d more scans" % more)

    def call(self, service, timeout=10.0):
        rospy.wait_for_service(service, timeout)
        return rospy.ServiceProxy(service, Empty)()

    def pose_error(self, msg):
        truth = self.sim.truth_at(msg.header.stamp)
        self.assertIsNotNone(truth, "amcl_pose stamp %s is not a scan stamp" % msg.header.stamp)
        p = msg.pose.pose
        return (math.hypot(p.position.x - truth[0], p.position.y - truth[1]),
                abs(support.angle_diff(support.yaw_of(p.orientation), truth[2])))

    # 0x: bad configurations ------------------------------------------------------------
    def check_exits_with_one_line(self, name, params, *needles, args=()):
        process = support.NodeProcess(name, params, args=args, log_dir=self.tmp)
        code = process.wait(30.0)
        if code is None:
            process.stop()
            self.fail("%s kept running with a bad configuration" % name)
        process.stop()
        lines = stderr_lines(process)
        self.assertNotEqual(code, 0, "exit code 0 for a bad configuration")
        self.assertEqual(len(lines), 1, "expected one clear line on stderr, got:\n%s" % "\n".join(lines))
        for needle in needles:
            self.assertIn(needle, lines[0])
        return lines[0]

    def test_00_min_particles_above_max_particles_exits(self):
        # As `rosrun tag_amcl tag_amcl_node _min_particles:=3000 ...` would start it.
        args = ["_map_file:=" + self.map_yaml, "_min_particles:=3000", "_max_particles:=2000"]
        self.check_exits_with_one_line("tag_amcl_bad_particles", None, "min_particles",
                                       "max_particles", args=args)

    def test_01_missing_map_file_exits(self):
        missing = os.path.join(self.tmp, "no_such_dir", "map.yaml")
        params = dict(node_params(self.map_yaml), map_file=missing)
        self.check_exits_with_one_line("tag_amcl_no_map", params, missing)

    def test_02_unknown_odom_model_exits(self):
        params = dict(node_params(self.map_yaml), odom_model_type="tank")
        self.check_exits_with_one_line("tag_amcl_bad_model", params, "odom_model_type", "tank")

    # 10: the map --------------------------------------------------------------------------
    def test_10_map_is_published_latched(self):
        maps = support.TopicLog("/map", OccupancyGrid)  # subscribed long after the node started
        grid = maps.wait_for(timeout=10.0)
        self.assertIsNotNone(grid, "no latched map on /map")
        self.assertEqual(grid.header.frame_id, "map")
        self.assertEqual((grid.info.width, grid.info.height), (240, 180))
        self.assertAlmostEqual(grid.info.resolution, 0.05, places=6)
        self.assertAlmostEqual(grid.info.origin.position.x, -1.0, places=6)
        self.assertAlmostEqual(grid.info.origin.position.y, -1.0, places=6)
        image = self.world.grid()[::-1, :]  # row 0 = bottom, as OccupancyGrid
        expected = np.where(image == 0, 100, np.where(image == 254, 0, -1)).ravel()
        data = np.array(grid.data, dtype=int)
        self.assertEqual(len(data), len(expected))
        self.assertEqual(int(np.sum(data != expected)), 0, "map cells differ from the map file")

    # 20-30: before initialization ------------------------------------------------------------
    def test_20_uninitialized_publishes_no_pose_and_no_tf(self):
        first = self.status.wait_for(timeout=10.0)
        self.assertIsNotNone(first, "no latched ~status")
        self.assertEqual(first.state, LocalizationStatus.UNINITIALIZED)
        self.assertEqual(first.state_name, "UNINITIALIZED")
        self.wait_scans_processed(10)
        self.assertEqual(self.tf.count("map", "odom"), 0, "map -> odom published before initialization")
        self.assertEqual(self.poses.count(), 0, "amcl_pose published before initialization")
        self.assertEqual(self.status.last().state, LocalizationStatus.UNINITIALIZED)
        self.assert_alive()

    def test_30_initialpose_in_wrong_frame_is_rejected(self):
        start = self.rosout.count()
        self.initialpose.publish(support.initial_pose_msg(self.sim.start_pose, frame="odom",
                                                          stamp=self.sim.now()))
        warning = self.rosout.find(r"ignoring initial pose from /initialpose in frame 'odom'", node="/" + NODE,
                                   start=start, timeout=10.0)
        self.assertIsNotNone(warning, "no warning for an initialpose in frame 'odom'")
        self.assertIn("map", warning.msg)  # names the frame it wants
        self.wait_scans_processed(5)
        self.assertEqual(self.status.last().state, LocalizationStatus.UNINITIALIZED)
        self.assertEqual(self.tf.count("map", "odom"), 0)
        self.assertEqual(self.poses.count(), 0)

    # 40-80: initialized --------------------------------------------------------------------------
    def test_40_initialpose_initializes_and_tracks(self):
        status_start = self.status.count()
        guess = support.compose(self.sim.start_pose, (0.15, -0.10, 0.05))
        self.initialpose.publish(support.initial_pose_msg(guess, stamp=self.sim.now(),
                                                          variances=(0.09, 0.09, 0.03)))
        converging = self.status.wait_for(lambda m: m.state == LocalizationStatus.CONVERGING,
                                          timeout=10.0, start=status_start)
        self.assertIsNotNone(converging, "no CONVERGING status after initialpose (sigma 0.3 m)")
        self.sim.set(moving=True)
        tracking = self.status.wait_for(lambda m: m.state == LocalizationStatus.TRACKING,
                                        timeout=40.0, start=status_start)
        self.assertIsNotNone(tracking, "never TRACKING after initialpose; states: %s" % [
            m.state_name for m in self.status.since(status_start)])
        self.assertEqual(tracking.state_name, "TRACKING")
        # A few updates more while driving, then stop: the estimate follows the truth.
        self.assertIsNotNone(self.status.wait_for(
            lambda m: m.update_count >= tracking.update_count + 5, timeout=30.0,
            start=status_start))
        self.sim.set(moving=False)
        pose = self.poses.last()
        self.assertIsNotNone(pose)
        dxy, dyaw = self.pose_error(pose)
        self.assertLess(dxy, 0.10, "amcl_pose %.3f m from the truth" % dxy)
        self.assertLess(dyaw, 0.05, "amcl_pose %.3f rad from the truth" % dyaw)
        self.assertEqual(pose.header.frame_id, "map")
        # map -> odom: odometry is perfect and starts at the start pose, so the
        # true map -> odom is the start pose.
        self.assertTrue(support.wait_until(lambda: self.tf.count("map", "odom") > 0, 5.0))
        tf = self.tf.last("map", "odom")
        expected = self.sim.start_pose
        self.assertLess(math.hypot(tf.transform.translation.x - expected[0],
                                   tf.transform.translation.y - expected[1]), 0.10)
        self.assertLess(abs(support.angle_diff(support.yaw_of(tf.transform.rotation), expected[2])),
                        0.05)
        self.assertEqual(tf.child_frame_id, "odom")

    def test_50_amcl_pose_covariance_is_filled(self):
        pose = self.poses.last()
        self.assertIsNotNone(pose)
        cov = pose.pose.covariance
        for index in (0, 7, 35):
            self.assertTrue(math.isfinite(cov[index]) and cov[index] > 0.0,
                            "covariance[%d] = %r" % (index, cov[index]))
            self.assertLess(cov[index], 0.25, "covariance[%d] = %r while tracking" % (index, cov[index]))

    def test_60_wrong_frame_after_initialization_keeps_the_pose(self):
        start = self.rosout.count()
        status_start = self.status.count()
        elsewhere = (8.5, 1.5, 2.0)  # free space, far from the robot
        self.initialpose.publish(support.initial_pose_msg(elsewhere, frame="odom",
                                                          stamp=self.sim.now()))
        self.assertIsNotNone(self.rosout.find(r"ignoring initial pose from /initialpose in frame 'odom'",
                                              node="/" + NODE, start=start, timeout=10.0))
        pose_start = self.poses.count()
        self.call("/request_nomotion_update")
        pose = self.poses.wait_for(timeout=15.0, start=pose_start)
        self.assertIsNotNone(pose, "no amcl_pose after request_nomotion_update")
        dxy, dyaw = self.pose_error(pose)
        self.assertLess(dxy, 0.10, "the pose moved (%.2f m) after a rejected initialpose" % dxy)
        self.assertLess(dyaw, 0.05)
        self.assertFalse(any(m.state == LocalizationStatus.CONVERGING
                             for m in self.status.since(status_start)),
                         "a rejected initialpose re-initialized the filter")

    def test_70_request_nomotion_update_updates_once(self):
        self.sim.set(moving=False)
        self.wait_scans_processed(3)  # anything triggered before is done
        pose_start, status_start = self.poses.count(), self.status.count()
        self.wait_scans_processed(10)
        self.assertEqual(self.poses.count(), pose_start, "updates without motion or request")
        before = self.status.last().update_count
        requested_at = self.sim.now()
        self.call("/request_nomotion_update")
        pose = self.poses.wait_for(timeout=15.0, start=pose_start)
        self.assertIsNotNone(pose, "request_nomotion_update produced no update")
        self.assertGreaterEqual(pose.header.stamp, requested_at)
        updated = self.status.wait_for(lambda m: m.update_count > before, timeout=5.0,
                                       start=status_start)
        self.assertIsNotNone(updated)
        self.assertEqual(updated.update_count, before + 1)
        self.assertEqual(updated.header.stamp, pose.header.stamp)
        self.wait_scans_processed(10)
        self.assertEqual(self.poses.count(), pose_start + 1, "more than one update per request")

    def test_80_diagnostics_ok_while_tracking(self):
        message = self.diagnostics.wait_for(
            lambda m: self.diagnostic(m) is not None, timeout=10.0,
            start=max(self.diagnostics.count() - 1, 0))
        self.assertIsNotNone(message)
        status = self.diagnostic(message)
        self.assertEqual(status.level, DiagnosticStatus.OK, status.message)
        self.assertEqual(status.message, "tracking")

    # 90: global localization ------------------------------------------------------------------------
    def test_90_global_localization_spreads_over_free_space(self):
        status_start, cloud_start = self.status.count(), self.clouds.count()
        self.call("/global_localization")
        self.assertIsNotNone(self.status.wait_for(lambda m: m.state == LocalizationStatus.GLOBAL,
                                                  timeout=10.0, start=status_start),
                             "no GLOBAL status after global_localization")
        cloud = self.clouds.wait_for(lambda m: len(m.poses) == MAX_PARTICLES, timeout=15.0,
                                     start=cloud_start)
        self.assertIsNotNone(cloud, "no particlecloud of max_particles after global_localization")
        self.assertEqual(cloud.header.frame_id, "map")
        xs = np.array([p.position.x for p in cloud.poses])
        ys = np.array([p.position.y for p in cloud.poses])
        yaws = np.array([support.yaw_of(p.orientation) for p in cloud.poses])
        # The free space is [0.05, 9.95] x [0.05, 6.95] minus the obstacles.
        self.assertLess(xs.min(), 1.0)
        self.assertGreater(xs.max(), 9.0)
        self.assertLess(ys.min(), 1.0)
        self.assertGreater(ys.max(), 6.0)
        free = self.world.free_mask()
        i = np.floor((xs - support.BoxWorld.ORIGIN[0]) / support.BoxWorld.RESOLUTION).astype(int)
        j = np.floor((ys - support.BoxWorld.ORIGIN[1]) / support.BoxWorld.RESOLUTION).astype(int)
        inside = (i >= 0) & (i < free.shape[1]) & (j >= 0) & (j < free.shape[0])
        on_free = np.zeros(len(xs), dtype=bool)
        on_free[inside] = free[j[inside], i[inside]]
        self.assertGreaterEqual(on_free.mean(), 0.99, "%.1f%% of the particles on free cells"
                                % (100 * on_free.mean()))
        # Every fully free 1 m x 1 m block holds particles (about 30 expected).
        empty_blocks = []
        for bx in range(10):
            for by in range(7):
                ci, cj = (bx + 1) * 20, (by + 1) * 20  # cell of the block's corner (origin -1 m)
                if not free[cj:cj + 20, ci:ci + 20].all():
                    continue
                if not np.any((xs >= bx) & (xs < bx + 1) & (ys >= by) & (ys < by + 1)):
                    empty_blocks.append((bx, by))
        self.assertEqual(empty_blocks, [], "free 1 m blocks without a particle")
        resultant = math.hypot(np.mean(np.cos(yaws)), np.mean(np.sin(yaws)))
        self.assertLess(resultant, 0.1, "headings are not spread (resultant length %.2f)" % resultant)
        self.assert_alive()


if __name__ == "__main__":
    rospy.init_node("interface_test")
    rostest.rosrun("tag_amcl", "interface", InterfaceTest)
