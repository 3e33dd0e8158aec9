#!/usr/bin/env python3
"""rostest: faults injected into the running system (faults.test).

The whole system runs live on the simulated factory (sim time from
tag_amcl_sim_node, camera at 5 Hz): tag_amcl_sim_node -> this test's relay
-> tag_localizer_node and tag_amcl_node (map from the `map` topic, as with a
map_server). The relay passes the simulator's scans, camera frames and
odometry tf on, and breaks them when a step asks; each step asserts what the
system does, not only that it survives:

  10  seeded by the tags, TRACKING near the truth
  20  tag_localizer_node killed with SIGKILL: tag_amcl_node keeps TRACKING on
      the laser; respawned, its seeds are accepted again (last_seed_age resets)
  30  the laser stops for 5 s: no update meanwhile, TRACKING near the truth
      within 3 s of its return
  35  the camera stops for 5 s: TRACKING throughout; the tag localizer
      processes frames again when it returns
  40  both stop for 5 s: TRACKING near the truth within 3 s of their return
  50  odom -> base_link arrives 0.5 s late for 8 s (in order): every scan of
      that time is processed, pose near the truth
  60  a burst of 1000 scans stamped 10 s back: one warning, none processed,
      the scans after the burst processed at once, memory flat
  70  a new map on `map` while tracking: announced, the filter restarts from
      the last estimate, TRACKING near the truth again
"""

import collections
import copy
import os
import shutil
import tempfile
import threading
import unittest

import numpy as np
import PIL.Image
import rospy
import rostest
import yaml
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from rosgraph_msgs.msg import Clock, Log
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from tag_amcl.msg import LocalizationStatus, TagDetectionArray
from tf2_msgs.msg import TFMessage

import rostest_support as support

TRACK_XY = 0.15  # m
TRACK_YAW = 0.05  # rad
AMCL = "tag_amcl"
TAGS = "tag_localizer"


def load_map(yaml_path):
    """maps/NAME.yaml as map_server publishes it (trinary)."""
    with open(yaml_path) as f:
        meta = yaml.safe_load(f)
    image = os.path.join(os.path.dirname(yaml_path), meta["image"])
    pixels = np.array(PIL.Image.open(image).convert("L"), dtype=float)
    occ = (255.0 - pixels) / 255.0
    cells = np.full(pixels.shape, -1, dtype=np.int8)
    cells[occ > meta["occupied_thresh"]] = 100
    cells[occ < meta["free_thresh"]] = 0
    grid = OccupancyGrid()
    grid.header.frame_id = "map"
    grid.info.resolution = meta["resolution"]
    grid.info.height, grid.info.width = cells.shape
    grid.info.origin.position.x, grid.info.origin.position.y = meta["origin"][:2]
    grid.info.origin.orientation.w = 1.0
    grid.data = cells[::-1].flatten().tolist()  # image row 0 is the top
    return grid


class Relay:
    """Between the simulator and the nodes: /sim/scan -> /scan, /sim/camera/* -> /camera/*,
    /tf_sim -> /tf; each can be stopped, and the tf delayed by some seconds of ROS time."""

    def __init__(self):
        self.lock = threading.Lock()
        self.pass_scans = True
        self.pass_camera = True
        self.tf_delay = 0.0
        self.delayed_tf = collections.deque()  # (release stamp in s, TFMessage)
        self.scan_stamps = []  # stamps of the scans passed on
        self.last_scan = None
        self.scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=2000)
        self.image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=2)
        self.info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=2)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=500)
        rospy.Subscriber("/sim/scan", LaserScan, self._scan, queue_size=50)
        rospy.Subscriber("/sim/camera/image_raw", Image, self._image, queue_size=2)
        rospy.Subscriber("/sim/camera/camera_info", CameraInfo, self._info, queue_size=2)
        rospy.Subscriber("/tf_sim", TFMessage, self._tf, queue_size=500)
        rospy.Subscriber("/clock", Clock, self._clock, queue_size=10)

    def set(self, **kwargs):
        with self.lock:
            for k, v in kwargs.items():
                setattr(self, k, v)
            if self.tf_delay == 0.0:
                while self.delayed_tf:  # in order, before anything newer
                    self.tf_pub.publish(self.delayed_tf.popleft()[1])

    def _scan(self, msg):
        with self.lock:
            self.last_scan = msg
            if self.pass_scans:
                self.scan_pub.publish(msg)
                self.scan_stamps.append(msg.header.stamp)

    def _image(self, msg):
        if self.pass_camera:
            self.image_pub.publish(msg)

    def _info(self, msg):
        if self.pass_camera:
            self.info_pub.publish(msg)

    def _tf(self, msg):
        with self.lock:
            if self.tf_delay > 0.0 or self.delayed_tf:
                stamp = max(t.header.stamp.to_sec() for t in msg.transforms)
                self.delayed_tf.append((stamp + self.tf_delay, msg))
            else:
                self.tf_pub.publish(msg)

    def _clock(self, msg):
        now = msg.clock.to_sec()
        with self.lock:
            while self.delayed_tf and self.delayed_tf[0][0] <= now:
                self.tf_pub.publish(self.delayed_tf.popleft()[1])

    def burst_of_stale_scans(self, count, age):
        with self.lock:
            stale = copy.deepcopy(self.last_scan)
        stale.header.stamp -= rospy.Duration(age)
        for _ in range(count):
            self.scan_pub.publish(stale)
        return stale.header.stamp


class FaultsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tag_amcl_faults_")
        root = support.package_source_dir()
        cls.rosout = support.RosoutLog()
        cls.tf = support.TfWatch()
        cls.status = support.TopicLog("/%s/status" % AMCL, LocalizationStatus)
        cls.poses = support.TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        cls.seeds = support.TopicLog("/tag_seed", PoseWithCovarianceStamped)
        cls.detections = support.TopicLog("/%s/detections" % TAGS, TagDetectionArray)
        cls.truth = support.TopicLog("/ground_truth", Odometry, queue_size=2000)
        cls.relay = Relay()
        cls.map = load_map(os.path.join(root, "maps", "factory.yaml"))
        cls.map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        cls.map_pub.publish(cls.map)
        with open(os.path.join(root, "config", "robotino.yaml")) as f:
            amcl_params = yaml.safe_load(f)
        amcl_params.pop("map_file", None)  # map topic mode
        with open(os.path.join(root, "config", "tag_localizer.yaml")) as f:
            cls.tag_params = yaml.safe_load(f)
        cls.tag_params["tag_map"] = os.path.join(root, "config", "tags", "factory.yaml")
        scenario = support.scenario_copy("factory", cls.tmp, camera_rate=5.0)
        cls.amcl = support.NodeProcess(AMCL, amcl_params, log_dir=cls.tmp)
        try:
            cls.tags = cls.start_tag_localizer()
            cls.sim = support.NodeProcess(
                "tag_amcl_sim", {"scenario": scenario, "omnicam": False, "rate_factor": 1.0},
                args=["scan:=/sim/scan", "camera/image_raw:=/sim/camera/image_raw",
                      "camera/camera_info:=/sim/camera/camera_info", "/tf:=/tf_sim"],
                executable=support.node_executable("tag_amcl_sim_node"), log_dir=cls.tmp)
        except Exception:
            cls.amcl.stop()
            if getattr(cls, "tags", None):
                cls.tags.stop()
            raise

    @classmethod
    def start_tag_localizer(cls):
        return support.NodeProcess(TAGS, cls.tag_params, args=["image:=/camera/image_raw"],
                                   executable=support.node_executable("tag_localizer_node"), log_dir=cls.tmp)

    @classmethod
    def tearDownClass(cls):
        codes = [p.stop() for p in (cls.sim, cls.tags, cls.amcl)]
        print("exit codes sim, tag_localizer, tag_amcl: %s; logs in %s" % (codes, cls.tmp))
        if codes[2] == 0:
            shutil.rmtree(cls.tmp, ignore_errors=True)

    # Helpers --------------------------------------------------------------------------------
    def now(self):
        return rospy.Time.now().to_sec()

    def wait_sim(self, seconds):
        end = self.now() + seconds
        self.assertTrue(support.wait_until(lambda: self.now() >= end, 10.0 * seconds + 10.0),
                        "simulated time stopped")

    def truth_at(self, stamp):
        t = stamp.to_sec()
        for m in reversed(self.truth.since(max(0, self.truth.count() - 400))):
            if abs(m.header.stamp.to_sec() - t) < 0.02:
                p = m.pose.pose
                return p.position.x, p.position.y, support.yaw_of(p.orientation)
        return None

    def pose_error(self, msg):
        truth = self.truth_at(msg.header.stamp)
        return None if truth is None else support.pose_error(msg, truth)

    def good(self, msg):
        e = self.pose_error(msg)
        return e is not None and e[0] < TRACK_XY and e[1] < TRACK_YAW

    def assert_tracking_since(self, start_pose, start_status, what):
        poses = [m for m in self.poses.since(start_pose) if self.pose_error(m) is not None]
        self.assertGreater(len(poses), 3, "%s: too few poses" % what)
        bad = [(round(self.pose_error(m)[0], 3), round(self.pose_error(m)[1], 3)) for m in poses if not self.good(m)]
        self.assertEqual(bad, [], "%s: poses off the truth (m, rad)" % what)
        states = set(m.state_name for m in self.status.since(start_status))
        self.assertEqual(states, {"TRACKING"}, "%s: states %s" % (what, states))

    def wait_good_pose(self, what, within):
        """An amcl_pose near the truth within `within` s of ROS time from now."""
        start, deadline = self.poses.count(), self.now() + within
        found = self.poses.wait_for(lambda m: self.good(m), timeout=10.0 * within + 10.0, start=start)
        self.assertIsNotNone(found, "%s: no pose near the truth; last errors %s" % (
            what, [self.pose_error(m) for m in self.poses.since(start)[-3:]]))
        self.assertLessEqual(found.header.stamp.to_sec(), deadline, "%s: near the truth only after %.1f s" % (
            what, found.header.stamp.to_sec() - deadline + within))

    def processed(self, stamps):
        """The scans of `stamps` the node processed: map -> odom is sent at each one's stamp."""
        published = self.tf.stamps("map", "odom")
        return [s for s in stamps if support.stamp_key(s) in published]

    # Steps ------------------------------------------------------------------------------------
    def test_10_seeded_and_tracking(self):
        self.assertIsNotNone(self.status.wait_for(
            lambda m: m.state == LocalizationStatus.TRACKING, timeout=90.0), "never TRACKING: %s" % [
                (m.state_name, m.reason) for m in self.status.since(0)[-5:]])
        self.assertIsNotNone(self.seeds.wait_for(timeout=5.0), "no tag seed")
        self.wait_good_pose("after seeding", within=3.0)

    def test_20_tag_localizer_killed_and_respawned(self):
        start_pose, start_status = self.poses.count(), self.status.count()
        self.tags.process.kill()  # SIGKILL: no shutdown, no unregistering
        self.tags.wait(5.0)
        seeds_after_kill = self.seeds.count()
        self.wait_sim(4.0)
        self.assert_tracking_since(start_pose, start_status, "tag localizer dead")
        self.assertTrue(self.amcl.alive())
        respawned_at = rospy.Time.now()
        type(self).tags = self.start_tag_localizer()
        seed = self.seeds.wait_for(lambda m: m.header.stamp > respawned_at, timeout=60.0, start=seeds_after_kill)
        self.assertIsNotNone(seed, "no seed from the respawned tag localizer")
        accepted = self.status.wait_for(
            lambda m: m.header.stamp >= seed.header.stamp and 0.0 <= m.last_seed_age < 0.5, timeout=20.0,
            start=start_status)
        self.assertIsNotNone(accepted, "tag_amcl did not take the respawned localizer's seeds: last_seed_age %s" % [
            round(m.last_seed_age, 2) for m in self.status.since(start_status)[-5:]])

    def check_outage(self, what, **stopped):
        start_pose, start_status = self.poses.count(), self.status.count()
        began = rospy.Time.now()
        self.relay.set(**stopped)
        self.wait_sim(5.0)
        ended = rospy.Time.now()
        self.relay.set(**{k: True for k in stopped})
        self.assertTrue(self.amcl.alive() and self.tags.alive(), "a node died while %s" % what)
        if "pass_scans" in stopped:
            inside = [m for m in self.poses.since(start_pose) if began.to_sec() + 0.5 < m.header.stamp.to_sec() < ended.to_sec()]
            self.assertEqual(inside, [], "poses while the laser was off")
        self.wait_good_pose("after %s" % what, within=3.0)
        self.assertTrue(all(m.state == LocalizationStatus.TRACKING for m in self.status.since(start_status)),
                        "left TRACKING while %s: %s" % (what, [(m.state_name, m.reason) for m in self.status.since(start_status)]))

    def test_30_laser_stops(self):
        self.check_outage("the laser was off", pass_scans=False)

    def test_35_camera_stops(self):
        start_pose, start_status = self.poses.count(), self.status.count()
        self.check_outage("the camera was off", pass_camera=False)
        self.assert_tracking_since(start_pose, start_status, "camera off")
        back = rospy.Time.now()
        self.assertIsNotNone(self.detections.wait_for(lambda m: m.header.stamp > back, timeout=10.0),
                             "the tag localizer processes no frame after the camera's return")

    def test_40_laser_and_camera_stop(self):
        self.check_outage("laser and camera were off", pass_scans=False, pass_camera=False)

    def test_50_odometry_tf_late(self):
        start_pose, start_status = self.poses.count(), self.status.count()
        first = len(self.relay.scan_stamps)
        self.relay.set(tf_delay=0.5)
        self.wait_sim(8.0)
        late = self.relay.scan_stamps[first:]
        self.relay.set(tf_delay=0.0)
        support.wait_until(lambda: len(self.processed(late[-1:])) == 1, 10.0)
        missing = sorted(set(late) - set(self.processed(late)))
        self.assertEqual(missing, [], "%d of %d scans with late odometry never processed" % (len(missing), len(late)))
        self.assert_tracking_since(start_pose, start_status, "odometry 0.5 s late")

    def test_60_burst_of_stale_scans(self):
        rss_before = support.rss_kib(self.amcl.pid)
        start_log = self.rosout.count()
        stale_stamp = self.relay.burst_of_stale_scans(1000, age=10.0)
        first = len(self.relay.scan_stamps)
        self.wait_sim(3.0)
        after = self.relay.scan_stamps[first:]
        warnings = [m.msg for m in self.rosout.all_from("/" + AMCL, start=start_log) if "older than the previous" in m.msg]
        self.assertEqual(len(warnings), 1, "expected one rate-limited warning: %s" % warnings)
        self.assertEqual(self.processed([stale_stamp]), [], "a stale scan was processed")
        support.wait_until(lambda: len(self.processed(after[-1:])) == 1, 5.0)
        missing = sorted(set(after) - set(self.processed(after)))
        self.assertEqual(missing, [], "scans after the burst not processed")
        rss_after = support.rss_kib(self.amcl.pid)
        print("tag_amcl RSS before / after the burst: %d / %d KiB" % (rss_before, rss_after))
        self.assertLess(rss_after - rss_before, 4096, "memory grew by the burst")

    def test_70_new_map_while_tracking(self):
        start_log, start_status = self.rosout.count(), self.status.count()
        new_map = copy.deepcopy(self.map)
        new_map.header.stamp = rospy.Time.now()
        self.map_pub.publish(new_map)
        said = self.rosout.find(r"new map: the filter restarts from the last estimate", node="/" + AMCL,
                                min_level=Log.INFO, start=start_log, timeout=10.0)
        self.assertIsNotNone(said, "the new map was not announced: %s" % [
            m.msg for m in self.rosout.all_from("/" + AMCL, min_level=Log.INFO, start=start_log)])
        self.wait_good_pose("after the new map", within=3.0)
        self.assertIsNotNone(self.status.wait_for(lambda m: m.state == LocalizationStatus.TRACKING, timeout=10.0,
                                                  start=start_status))
        self.assertTrue(self.amcl.alive())


if __name__ == "__main__":
    rospy.init_node("faults_test")
    rostest.rosrun("tag_amcl", "faults", FaultsTest)
