#!/usr/bin/env python3
"""rostest: tag_amcl_sim_node gives what a real Robotino gives (map-free).

Against the node started by sim_node.test (factory scenario, use_sim_time):

  10  /clock is published and advances
  20  every topic with its type: scan, odom, ground_truth, camera/image_raw,
      camera/camera_info, omnicam/image_raw, /tf, /tf_static
  30  rates in simulated time: scan 12.5 Hz, odom 50 Hz, camera 30 Hz (image
      and info), omnicam 10 Hz, ground truth with every scan
  40  frames and contents: S300 scan (541 beams, +-135 deg), odom -> base_link,
      images in their optical frames with matching camera_info
  50  tf tree: odom -> base_link dynamic, the sensor mounts static, odometry
      message == tf; no `map` frame anywhere (the localizer publishes
      map -> odom, never the simulator)

Waits are bounded in wall time; rates come from message stamps, so a slow
machine (the simulator slows its clock when rendering lags) still passes.
"""

import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, LaserScan
from tf2_msgs.msg import TFMessage

from rostest_support import wait_until

PKG = "tag_amcl"
WINDOW = 6.0  # s of simulated time over which rates are measured


class Log:
    """Stamps (and the last message) of one topic."""

    def __init__(self, topic, msg_type, keep=False):
        self.lock = threading.Lock()
        self.stamps = []
        self.messages = []
        self.keep = keep
        self.last = None
        self.sub = rospy.Subscriber(topic, msg_type, self._cb, queue_size=100, buff_size=2 ** 26)

    def _cb(self, msg):
        with self.lock:
            stamp = msg.clock if isinstance(msg, Clock) else msg.header.stamp
            self.stamps.append(stamp.to_sec())
            self.last = msg
            if self.keep:
                self.messages.append(msg)

    def count(self):
        with self.lock:
            return len(self.stamps)

    def span(self):
        with self.lock:
            return self.stamps[-1] - self.stamps[0] if len(self.stamps) > 1 else 0.0

    def rate(self):
        """Messages per simulated second between the first and last stamp."""
        with self.lock:
            if len(self.stamps) < 2:
                return 0.0
            return (len(self.stamps) - 1) / (self.stamps[-1] - self.stamps[0])


class TfLog:
    def __init__(self, topic):
        self.lock = threading.Lock()
        self.edges = {}
        self.sub = rospy.Subscriber(topic, TFMessage, self._cb, queue_size=1000)

    def _cb(self, msg):
        with self.lock:
            for t in msg.transforms:
                key = (t.header.frame_id.lstrip("/"), t.child_frame_id.lstrip("/"))
                self.edges.setdefault(key, []).append(t)

    def snapshot(self):
        with self.lock:
            return {k: list(v) for k, v in self.edges.items()}


class SimNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_node_test")
        cls.clock = Log("/clock", Clock)
        cls.scan = Log("scan", LaserScan)
        cls.odom = Log("odom", Odometry, keep=True)
        cls.truth = Log("ground_truth", Odometry)
        cls.image = Log("camera/image_raw", Image)
        cls.info = Log("camera/camera_info", CameraInfo)
        cls.omni = Log("omnicam/image_raw", Image)
        cls.tf = TfLog("/tf")
        cls.tf_static = TfLog("/tf_static")
        cls.buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        # Enough simulated time for the rates (bounded in wall time).
        wait_until(lambda: cls.scan.span() >= WINDOW and cls.omni.span() >= WINDOW and cls.image.span() >= WINDOW,
                   timeout=100.0, period=0.02)

    def test_10_clock_advances(self):
        self.assertGreater(self.clock.count(), 10, "no /clock from the simulator")
        with self.clock.lock:
            stamps = list(self.clock.stamps)
        self.assertTrue(all(b >= a for a, b in zip(stamps, stamps[1:])), "/clock went backwards")
        self.assertGreater(stamps[-1], 1000.0)  # the scenario's start_time

    def test_20_topics_and_types(self):
        published = dict(rospy.get_published_topics())
        expected = {
            "/scan": "sensor_msgs/LaserScan",
            "/odom": "nav_msgs/Odometry",
            "/ground_truth": "nav_msgs/Odometry",
            "/camera/image_raw": "sensor_msgs/Image",
            "/camera/camera_info": "sensor_msgs/CameraInfo",
            "/omnicam/image_raw": "sensor_msgs/Image",
            "/tf": "tf2_msgs/TFMessage",
            "/tf_static": "tf2_msgs/TFMessage",
            "/clock": "rosgraph_msgs/Clock",
        }
        for topic, msg_type in expected.items():
            self.assertIn(topic, published, "%s is not published" % topic)
            self.assertEqual(published[topic], msg_type, topic)
        self.assertNotIn("/map", published, "the simulator must not publish a map")

    def test_30_rates_in_simulated_time(self):
        for name, log, hz in (("scan", self.scan, 12.5), ("odom", self.odom, 50.0),
                              ("camera/image_raw", self.image, 30.0), ("camera/camera_info", self.info, 30.0),
                              ("omnicam/image_raw", self.omni, 10.0), ("ground_truth", self.truth, 12.5)):
            self.assertGreater(log.span(), WINDOW - 0.5, "%s: only %.2f s of messages" % (name, log.span()))
            self.assertAlmostEqual(log.rate(), hz, delta=0.02 * hz, msg="%s at %.3f Hz, expected %.1f" % (name, log.rate(), hz))
        # Ground truth shares the scans' stamps.
        with self.scan.lock, self.truth.lock:
            common = set(self.scan.stamps) & set(self.truth.stamps)
            self.assertGreater(len(common), 0.9 * min(len(self.scan.stamps), len(self.truth.stamps)))

    def test_40_frames_and_contents(self):
        scan = self.scan.last
        self.assertEqual(scan.header.frame_id, "laser")
        self.assertEqual(len(scan.ranges), 541)
        self.assertAlmostEqual(scan.angle_min, -math.radians(135.0), places=5)
        self.assertAlmostEqual(scan.angle_max, math.radians(135.0), places=5)
        self.assertAlmostEqual(scan.angle_increment, math.radians(0.5), places=6)
        self.assertAlmostEqual(scan.scan_time, 0.08, places=6)
        self.assertGreater(sum(1 for r in scan.ranges if scan.range_min <= r <= scan.range_max), 400)
        odom = self.odom.last
        self.assertEqual((odom.header.frame_id, odom.child_frame_id), ("odom", "base_link"))
        truth = self.truth.last
        self.assertEqual((truth.header.frame_id, truth.child_frame_id), ("map", "base_link"))
        image, info = self.image.last, self.info.last
        self.assertEqual(image.header.frame_id, "camera_optical_frame")
        self.assertEqual((image.width, image.height, image.encoding, image.step), (1280, 720, "mono8", 1280))
        self.assertEqual(len(image.data), 1280 * 720)
        self.assertEqual(info.header.frame_id, "camera_optical_frame")
        self.assertEqual((info.width, info.height, info.distortion_model), (1280, 720, "plumb_bob"))
        self.assertAlmostEqual(info.K[0], 906.0)
        with self.image.lock, self.info.lock:
            self.assertGreater(len(set(self.image.stamps) & set(self.info.stamps)), 0.9 * len(self.image.stamps))
        omni = self.omni.last
        self.assertEqual(omni.header.frame_id, "omnicam_link")
        self.assertEqual((omni.width, omni.height, omni.encoding), (640, 480, "mono8"))

    def test_50_tf_tree_without_map(self):
        static = self.tf_static.snapshot()
        self.assertEqual(set(static.keys()), {("base_link", "laser"), ("base_link", "camera_link"),
                                              ("camera_link", "camera_optical_frame"),
                                              ("base_link", "omnicam_link")})
        dynamic = self.tf.snapshot()
        self.assertEqual(set(dynamic.keys()), {("odom", "base_link")}, "only odom -> base_link moves")
        for edges in (static, dynamic):
            for parent, child in edges:
                self.assertNotIn("map", (parent, child), "the simulator published a map frame")
        self.assertNotIn("map", self.buffer.all_frames_as_string())
        mount = static[("base_link", "laser")][-1].transform
        self.assertAlmostEqual(mount.translation.x, 0.12)
        self.assertAlmostEqual(mount.translation.z, 0.2)
        optical = static[("camera_link", "camera_optical_frame")][-1].transform.rotation
        # rpy (-pi/2, 0, -pi/2), as every ROS camera driver: q = +-(-0.5, 0.5, -0.5, 0.5)
        q = (optical.x, optical.y, optical.z, optical.w)
        self.assertTrue(all(abs(abs(v) - 0.5) < 1e-6 for v in q) and q[0] * q[3] < 0 and q[1] * q[3] > 0, q)
        # The whole chain resolves, and the odometry message is the tf.
        stamp = self.scan.last.header.stamp
        for target in ("laser", "camera_optical_frame", "omnicam_link"):
            self.assertTrue(self.buffer.can_transform("odom", target, stamp, rospy.Duration(5.0)), target)
        odom = self.odom.messages[-50]
        t = self.buffer.lookup_transform("odom", "base_link", odom.header.stamp, rospy.Duration(5.0))
        self.assertAlmostEqual(t.transform.translation.x, odom.pose.pose.position.x, places=9)
        self.assertAlmostEqual(t.transform.translation.y, odom.pose.pose.position.y, places=9)
        self.assertAlmostEqual(t.transform.rotation.z, odom.pose.pose.orientation.z, places=9)


if __name__ == "__main__":
    rostest.rosrun(PKG, "sim_node", SimNodeTest)
