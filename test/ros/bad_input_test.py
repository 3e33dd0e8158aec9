#!/usr/bin/env python3
"""rostest: tag_amcl_node under bad input.

A simulated robot drives a circle in a generated room (sim time from our own
/clock, exact scans, perfect odometry); the node starts at the robot's start
pose. Each step breaks one input for a while, then restores it, and checks
that the node (1) logs a clear warning on /rosout, (2) keeps running and
answers its services, (3) tracks again (amcl_pose near the truth) once good
data returns:

  00  good data: TRACKING near the truth
  10  scans whose every range is NaN, +-inf, negative or 0
  20  scans with a third of the ranges invalid (no warning needed: must track)
  30  zero-length scans
  35  odometry late by a few scans: every scan is still processed
  40  tf odom -> base_link missing for 12 s (more than the 100-scan filter queue)
  45  odometry late by a few scans right after that outage: all processed,
      and tracking again after the outage
  50  scans in a frame tf does not know
  52  malformed scans (ranges and angles disagree, angle_increment 0 or of the
      wrong sign, NaN angle_min / range_max): refused with the field named,
      none of them processed
  55  one scan, one tag seed and one initial pose stamped 4e9 s (far ahead of
      the clock; such a scan killed the node): refused, and the scans after
      it are processed (it did not become the reference)
  60  time jumps backwards (a looping bag): the filter restarts at
      initial_pose (status shows the re-initialization), tracks again, and no
      tf error follows
  65  /diagnostics goes on after the time jump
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
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import PoseWithCovarianceStamped  # noqa: E402
from rosgraph_msgs.msg import Log  # noqa: E402
from tag_amcl.msg import LocalizationStatus  # noqa: E402

import rostest_support as support  # noqa: E402
from rostest_support import Empty  # noqa: E402

NODE = "tag_amcl"
TRACK_XY = 0.15   # m: "near the truth" (the room's scans pin the pose to a few cm)
TRACK_YAW = 0.08  # rad
WARN_THROTTLE = 5.0  # s of ROS time: the node throttles each warning to one per 5 s
# tf2's own complaints (TF_REPEATED_DATA, TF_OLD_DATA, TF_NAN_INPUT, ...) go to
# stderr through console_bridge, not to /rosout.
TF_CONSOLE_ERRORS = re.compile(r"\bTF_[A-Z_]{3,}|[Ee]xtrapolation")


def invalid_everywhere(ranges):
    """Every reading unusable: NaN, +inf, -inf, negative, below range_min (0.1)."""
    pattern = [float("nan"), float("inf"), -1.0, float("-inf"), 0.0, 0.05]
    return np.array([pattern[k % len(pattern)] for k in range(len(ranges))])


def invalid_third(ranges):
    out = np.array(ranges, dtype=float)
    bad = [float("nan"), float("inf"), -2.5]
    for k in range(0, len(out), 3):
        out[k] = bad[(k // 3) % 3]
    return out


class BadInputTest(support.SimNodeTestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tag_amcl_bad_input_")
        cls.world = support.BoxWorld()
        map_yaml = cls.world.write_map(cls.tmp)
        cls.rosout = support.RosoutLog()
        cls.tf = support.TfWatch()
        cls.status = support.TopicLog("/%s/status" % NODE, LocalizationStatus)
        cls.poses = support.TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        cls.diagnostics = support.TopicLog("/diagnostics", DiagnosticArray)
        cls.sim = support.SimRobot(cls.world, speed=3.0)
        x, y, yaw = cls.sim.start_pose
        params = {
            "map_file": map_yaml,
            "initial_pose_x": x, "initial_pose_y": y, "initial_pose_a": yaw,  # default covariance
            "min_particles": 300, "max_particles": 2000,
            "update_min_d": 0.1, "update_min_a": 0.2, "resample_interval": 1,
            "odom_model_type": "diff-corrected",
            "odom_alpha1": 0.1, "odom_alpha2": 0.1, "odom_alpha3": 0.1, "odom_alpha4": 0.1,
            "laser_max_beams": 60, "laser_z_hit": 0.9, "laser_z_rand": 0.1,
            "laser_sigma_hit": 0.1, "laser_likelihood_max_dist": 2.0,
            "random_seed": 3,
        }
        cls.node = support.NodeProcess(NODE, params, log_dir=cls.tmp)
        if not support.wait_for_subscriber(NODE, "/scan", 30.0):
            raise RuntimeError("tag_amcl_node did not come up: %s" % cls.node.stderr())
        cls.sim.set(moving=True)
        cls.sim.start()

    # Helpers ------------------------------------------------------------------------------
    def pose_error(self, msg):
        truth = self.sim.truth_at(msg.header.stamp)
        if truth is None:
            return None
        p = msg.pose.pose
        return (math.hypot(p.position.x - truth[0], p.position.y - truth[1]),
                abs(support.angle_diff(support.yaw_of(p.orientation), truth[2])))

    def good(self, msg):
        error = self.pose_error(msg)
        return error is not None and error[0] < TRACK_XY and error[1] < TRACK_YAW

    def wait_tracking(self, what, timeout=40.0, consecutive=3):
        """Waits for `consecutive` amcl_poses in a row near the truth, published from now on."""
        start = self.poses.count()
        streak = [0]

        def tracked(msg):
            streak[0] = streak[0] + 1 if self.good(msg) else 0
            return streak[0] >= consecutive

        found = self.poses.wait_for(tracked, timeout=timeout, start=start)
        if found is None:
            errors = [self.pose_error(m) for m in self.poses.since(start)[-5:]]
            self.fail("not tracking %s: last errors (m, rad) %s; states %s" % (
                what, errors, [m.state_name for m in self.status.since(0)[-5:]]))

    def assert_responsive(self):
        self.assertTrue(self.node.alive(), "tag_amcl_node died:\n%s" % self.node.stderr()[-3000:])
        rospy.wait_for_service("/request_nomotion_update", 5.0)
        rospy.ServiceProxy("/request_nomotion_update", Empty)()  # answers (raises otherwise)

    def expect_warning(self, pattern, start, timeout=30.0):
        """The node's warning matching pattern on /rosout after index start."""
        warning = self.rosout.find(pattern, node="/" + NODE, start=start, timeout=timeout)
        self.assertIsNotNone(warning, "no warning matching %r; the node said: %s" % (
            pattern, [m.msg for m in self.rosout.all_from("/" + NODE, start=start)]))
        return warning

    def wait_throttle(self, pattern):
        """Lets the node's 5 s throttle of the warning matching pattern expire (sim time)."""
        regex = re.compile(pattern)
        stamps = [m.header.stamp.to_sec() for m in self.rosout.all_from("/" + NODE)
                  if regex.search(m.msg)]
        if stamps:
            remaining = max(stamps) + WARN_THROTTLE + 0.5 - self.sim.now().to_sec()
            if 0 < remaining < 60:
                self.assertTrue(self.sim.wait_sim(remaining))

    def scans_without_map_to_odom(self, stamps):
        """Scans for which the node published no map -> odom (one is stamped with the scan's stamp)."""
        published = self.tf.stamps("map", "odom")
        return [s for s in stamps if support.stamp_key(s) not in published]

    def wait_processed(self, stamps, timeout=10.0):
        support.wait_until(lambda: not self.scans_without_map_to_odom(stamps[-1:]), timeout)
        return self.scans_without_map_to_odom(stamps)

    # Steps ------------------------------------------------------------------------------------
    def test_00_tracks_with_good_data(self):
        self.wait_tracking("on good data")
        self.assertIsNotNone(self.status.wait_for(lambda m: m.state == LocalizationStatus.TRACKING,
                                                  timeout=10.0))
        self.assert_responsive()

    def test_10_scans_without_any_valid_range(self):
        start = self.rosout.count()
        self.sim.set(scan_filter=invalid_everywhere)
        warning = self.expect_warning(r"no usable range", start)
        self.assertIn("181 readings", warning.msg)
        self.assertRegex(warning.msg, r"NaN|inf")
        self.assertTrue(self.sim.wait_sim(1.0))
        self.assert_responsive()
        self.sim.set(scan_filter=None)
        self.wait_tracking("after scans without valid ranges")

    def test_20_scans_with_some_invalid_ranges(self):
        start = self.poses.count()
        self.sim.set(scan_filter=invalid_third)
        self.assertTrue(self.sim.wait_sim(4.0))
        self.sim.set(scan_filter=None)
        during = [m for m in self.poses.since(start) if self.pose_error(m) is not None]
        self.assertGreater(len(during), 5, "too few updates with partly invalid scans")
        bad = [self.pose_error(m) for m in during if not self.good(m)]
        self.assertEqual(bad, [], "lost track with a third of the ranges NaN/inf/negative")
        self.assert_responsive()

    def test_30_zero_length_scans(self):
        self.wait_throttle(r"no usable range")  # same warning as step 10
        start = self.rosout.count()
        self.sim.set(scan_empty=True)
        warning = self.expect_warning(r"no usable range", start)
        self.assertIn("(0 readings", warning.msg)
        self.assertTrue(self.sim.wait_sim(1.0))
        self.assert_responsive()
        self.sim.set(scan_empty=False)
        self.wait_tracking("after zero-length scans")

    def check_scans_released_together(self, what, bursts=1):
        """Odometry pauses for 5 scans; one tf message then releases them all at once.

        They are valid and in order: the node must process every one (each
        gets its map -> odom, one stamped with the scan's stamp). The node's
        warning for an out-of-order scan is throttled (5 s) and may have fired
        before, so the map -> odom are counted instead.
        """
        start_log, first = self.rosout.count(), len(self.sim.scan_stamps)
        for _ in range(bursts):
            self.sim.set(publish_odom=False)
            self.assertTrue(self.sim.wait_scans(5))
            self.sim.set(publish_odom=True)
            self.assertTrue(self.sim.wait_scans(3))
        burst = self.sim.scan_stamps[first:]
        missing = self.wait_processed(burst)
        said = [m.msg for m in self.rosout.all_from("/" + NODE, start=start_log)]
        self.wait_tracking("after the odometry pauses")
        self.assertEqual([s.to_sec() for s in missing], [],
                         "%s: of the scans %s these were never processed (no map -> odom); "
                         "the node said: %s" % (what, ["%.2f" % s.to_sec() for s in burst], said))

    def test_35_scans_released_together_are_all_processed(self):
        # tf2's MessageFilter releases scans that became transformable on one
        # tf message in swapped order (1, 5, 4, 3, 2: BufferCore removes
        # requests by swapping in the last) or lets a newer scan overtake
        # them; the node must not drop them as "older than the previous one".
        self.check_scans_released_together("scans released by one tf message")

    def test_40_odometry_tf_missing_for_a_while(self):
        self.wait_throttle(r"dropped scan")
        start = self.rosout.count()
        self.sim.set(publish_odom=False)
        # 12 s at 10 scans/s: more scans than the node's 100-scan tf filter queue.
        warning = self.expect_warning(r"dropped scan in frame 'laser'", start,
                                      timeout=20.0)
        self.assertIn("odom", warning.msg)
        self.assertIn("base_link", warning.msg)
        self.assert_responsive()
        self.assertTrue(self.sim.wait_sim(1.0))
        self.sim.set(publish_odom=True)
        type(self).outage_end = self.sim.now().to_sec()
        # Tracking again after the outage is checked at the end of step 45,
        # which must run while the outage's scans are still expiring.

    def test_45_scans_delayed_after_an_outage_are_processed(self):
        # The same, a few seconds after the 12 s odometry outage of step 40:
        # the filter queue still holds scans of the outage that can never be
        # transformed; they expire (TransformFailure) on the same tf message
        # that releases the new scans, and the valid scans must not be lost
        # with them (tf2 0.7.6 hands one batch's callbacks a dangling result).
        # Within 10 s of the outage's end the doomed scans expire one per
        # 0.1 s, so each release below also expires some of them. Whether the
        # lost result hits the valid scans depends on tf2's request order:
        # three releases catch it with high probability; a node that handles
        # this correctly passes always.
        since_outage = self.sim.now().to_sec() - type(self).outage_end
        self.assertLess(since_outage, 5.0, "too long after the outage to test (%.1f s)" % since_outage)
        self.check_scans_released_together("scans released together with expiring ones", bursts=3)

    def test_50_scan_in_unknown_frame(self):
        self.wait_throttle(r"dropped scan")  # the same warning as step 40
        start = self.rosout.count()
        began = self.sim.now().to_sec()
        self.sim.set(scan_frame="ghost_laser", scan_every=1)  # 20 scans/s: the queue fills fast
        warning = self.expect_warning(r"ghost_laser", start, timeout=20.0)
        print("unknown-frame warning after %.1f s of sim time (%d scans): %s" % (
            warning.header.stamp.to_sec() - began,
            round((warning.header.stamp.to_sec() - began) / self.sim.dt), warning.msg))
        self.assert_responsive()
        self.sim.set(scan_frame="laser", scan_every=2)
        self.wait_tracking("after scans in an unknown frame")

    def test_52_malformed_scans(self):
        kinds = [
            ("ranges", lambda m: setattr(m, "ranges", m.ranges[:-40])),
            ("angle_increment is 0", lambda m: setattr(m, "angle_increment", 0.0)),
            ("wrong sign", lambda m: setattr(m, "angle_increment", -m.angle_increment)),
            ("must be finite", lambda m: setattr(m, "angle_min", float("nan"))),
            ("range_max", lambda m: setattr(m, "range_max", float("nan"))),
        ]
        said = set()
        for pattern, mutate in kinds:
            start = self.rosout.count()
            self.sim.set(scan_mutator=mutate)
            first = len(self.sim.scan_stamps)  # every scan from here on is malformed ...
            warning = self.expect_warning(r"ignoring a malformed scan in frame 'laser'", start)
            self.assertIn(pattern, warning.msg)
            said.add(warning.msg)
            self.assertTrue(self.sim.wait_scans(3))
            end = len(self.sim.scan_stamps)  # ... up to here at least
            self.sim.set(scan_mutator=None)
            refused = self.sim.scan_stamps[first:end]
            self.assertTrue(self.sim.wait_scans(3))
            processed = [s for s in refused if s not in self.scans_without_map_to_odom(refused)]
            self.assertEqual(processed, [], "malformed scans (%s) were processed" % pattern)
            self.assert_responsive()
        print("malformed-scan warnings: %s" % sorted(said))
        self.wait_tracking("after malformed scans")

    def test_55_stamps_far_ahead_of_the_clock(self):
        far = rospy.Time(4000000000)
        start = self.rosout.count()
        self.sim.publish_extra_scan(far)
        warning = self.expect_warning(r"ignoring a scan in frame 'laser': stamped 4000000000", start)
        self.assertIn("ahead of the clock", warning.msg)
        # The regular scans after it are processed: it did not become the reference.
        first = len(self.sim.scan_stamps)
        self.assertTrue(self.sim.wait_scans(5))
        after = self.sim.scan_stamps[first:]
        self.assertEqual(self.wait_processed(after), [], "scans after the far-future one were dropped")
        seed = support.initial_pose_msg(self.sim.start_pose, stamp=far, variances=(0.01, 0.01, 0.01))
        seeds = rospy.Publisher("/tag_seed", PoseWithCovarianceStamped, queue_size=1)
        poses = rospy.Publisher("/initialpose", PoseWithCovarianceStamped, queue_size=1)
        self.assertTrue(support.wait_until(
            lambda: seeds.get_num_connections() > 0 and poses.get_num_connections() > 0, 10.0))
        seeds.publish(seed)
        self.expect_warning(r"ignoring tag seed: stamped 4000000000", start)
        poses.publish(seed)
        self.expect_warning(r"ignoring initial pose from /initialpose: stamped 4000000000", start)
        self.assert_responsive()
        self.wait_tracking("after messages from the far future")

    def test_60_time_jumps_backwards(self):
        node = "/" + NODE
        start_log, start_status = self.rosout.count(), self.status.count()
        # Earlier tests leave expected warnings (e.g. the odometry outage's
        # dropped scans) on stderr: only what comes after this point counts.
        stderr_before = len(self.node.stderr().splitlines())
        before = self.sim.now().to_sec()
        type(self).jump_from = before
        type(self).diagnostics_before_jump = self.diagnostics.count()
        # Time and robot back to the start, like a looping bag; the new timeline's
        # data only once the node has seen its clock go back (see SimRobot.restart).
        self.sim.restart(hold_data=True)
        warning = self.expect_warning(r"time jumped backwards", start_log, timeout=10.0)
        self.sim.set(hold_data=False)
        reset_index = self.rosout.messages.index(warning)
        # Re-initialization shows on ~status: a state published after the jump,
        # stamped in the new time, from initial_pose's default covariance (sigma
        # 0.5 m: CONVERGING), particles spread about that much.
        reinit = self.status.wait_for(
            lambda m: m.header.stamp.to_sec() < before - 1.0 and
            m.state == LocalizationStatus.CONVERGING, timeout=10.0, start=start_status)
        self.assertIsNotNone(reinit, "no re-initialization on ~status after the jump: %s" % [
            (m.state_name, m.header.stamp.to_sec()) for m in self.status.since(start_status)])
        self.assertGreater(reinit.sigma_x, 0.2)
        self.wait_tracking("after the time jump", timeout=60.0)
        self.assertIsNotNone(self.status.wait_for(
            lambda m: m.state == LocalizationStatus.TRACKING, timeout=10.0,
            start=self.status.messages.index(reinit)))
        self.assert_responsive()
        # No tf trouble after the reset: neither on /rosout ...
        after = [m.msg for m in self.rosout.since(reset_index + 1)
                 if m.name == node and m.level >= Log.WARN and
                 "Detected jump back in time" not in m.msg]
        self.assertEqual(after, [], "warnings after the reset")
        # ... nor tf2's own console messages (they bypass /rosout).
        tf_errors = [line for line in self.node.stderr().splitlines()[stderr_before:]
                     if TF_CONSOLE_ERRORS.search(line)]
        self.assertEqual(tf_errors, [], "tf errors on the node's stderr")
        # map -> odom after the reset is the start pose again (odometry restarted).
        last = self.tf.last("map", "odom")
        self.assertLess(last.header.stamp.to_sec(), before)
        self.assertLess(math.hypot(last.transform.translation.x - self.sim.start_pose[0],
                                   last.transform.translation.y - self.sim.start_pose[1]), TRACK_XY)

    def test_65_diagnostics_continue_after_the_time_jump(self):
        # After the jump the node's /diagnostics must go on at its 1 Hz, in the
        # new time (a bag loop must not silence it until time catches up).
        self.assertLess(self.sim.now().to_sec(), self.jump_from - 5.0, "the jump is too old to tell")
        message = self.diagnostics.wait_for(
            lambda m: m.header.stamp.to_sec() < self.jump_from - 1.0 and
            any(s.name.endswith("Localization") for s in m.status),
            timeout=3.0 * 5.0 / self.sim.speed + 2.0, start=self.diagnostics_before_jump)
        self.assertIsNotNone(message, "no /diagnostics from the node within 5 s of ROS time after "
                             "time jumped back from %.1f to %.1f" % (self.jump_from,
                                                                    support.SimRobot.START_TIME))

    def test_70_still_alive(self):
        self.assert_responsive()


if __name__ == "__main__":
    rospy.init_node("bad_input_test")
    rostest.rosrun("tag_amcl", "bad_input", BadInputTest)
