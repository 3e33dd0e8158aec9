#!/usr/bin/env python3
"""rostest: tag_localizer_node under malformed input (tag_localizer_bad_input.test).

A real frame of the simulated factory (M0's two tags in view, from a bag
written here) gives a tag_seed before and after each bad input, so the node
is shown alive and working, not only not crashed. A refused frame publishes
no ~detections (a processed one always does).

  10  the good frame seeds (raw and compressed nodes)
  20  raw images whose header does not describe their data (3x the data,
      too little, encoding 'foo99', step shorter than a row): refused, the
      reason logged; a 1x1 mono8 frame with a 1x1 camera_info (it killed the
      node with SIGFPE): no crash, no detection
  30  a camera_info of 100000 x 100000 pixels (std::bad_alloc before): refused
      with the size named; the old calibration stays in use
  40  a frame stamped 4e9 s (far ahead of the clock): skipped with a warning
  50  compressed: empty data, a truncated JPEG, bytes of an unknown format:
      refused with the reason; a full JPEG of the good frame seeds
"""

import copy
import io
import os
import re
import shutil
import tempfile
import threading
import unittest

import numpy as np
import PIL.Image
import rosbag
import rosnode
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import CameraInfo, CompressedImage, Image
from tag_amcl.msg import TagDetectionArray

from rostest_support import RosoutLog, subscriber_count, wait_until, write_sim_bag

RAW = "/tag_localizer"
COMPRESSED = "/tag_localizer_compressed"


def node_alive(name):
    return rosnode.rosnode_ping(name, max_count=1, verbose=False)


class Counter:
    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.stamps = []
        rospy.Subscriber(topic, msg_type, self._received, queue_size=100)

    def _received(self, msg):
        with self.lock:
            self.stamps.append(msg.header.stamp)

    def has(self, stamp):
        with self.lock:
            return stamp in self.stamps


class TagLocalizerBadInputTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("tag_localizer_bad_input_test")
        cls.tmp = tempfile.mkdtemp(prefix="tag_localizer_bad_input_")
        bag_path = os.path.join(cls.tmp, "factory.bag")
        write_sim_bag("factory", bag_path, camera_rate=5.0, duration=1.0)
        with rosbag.Bag(bag_path) as bag:
            mounts = [m for _, msg, _ in bag.read_messages(topics=["/tf_static"]) for m in msg.transforms]
            cls.image = next(msg for _, msg, _ in bag.read_messages(topics=["/camera/image_raw"]))
            cls.info = next(msg for _, msg, _ in bag.read_messages(topics=["/camera/camera_info"]))
        shutil.rmtree(cls.tmp, ignore_errors=True)
        cls.rosout = RosoutLog()
        cls.seeds = Counter("/tag_seed", PoseWithCovarianceStamped)
        cls.seeds_compressed = Counter("/tag_seed_compressed", PoseWithCovarianceStamped)
        cls.detections = Counter(RAW + "/detections", TagDetectionArray)
        cls.detections_compressed = Counter(COMPRESSED + "/detections", TagDetectionArray)
        cls.image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=10)
        cls.compressed_pub = rospy.Publisher("/camera/image_raw/compressed", CompressedImage, queue_size=10)
        cls.info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=10)
        cls.static = tf2_ros.StaticTransformBroadcaster()
        now = rospy.Time.now()
        for m in mounts:
            m.header.stamp = now
        cls.static.sendTransform(mounts)
        if not wait_until(lambda: cls.image_pub.get_num_connections() >= 1 and
                          cls.compressed_pub.get_num_connections() >= 1 and
                          cls.info_pub.get_num_connections() >= 2 and subscriber_count("/rosout") >= 1, 30.0):
            raise RuntimeError("tag_localizer nodes did not connect")

    # Helpers --------------------------------------------------------------------------------
    def calibrate(self, info, nodes=(RAW, COMPRESSED)):
        """Publishes `info` until each node logs that it uses it (a changed calibration is
        announced); the first call also calibrates nodes that had none."""
        start = self.rosout.count()
        pattern = r"camera %dx%d, fx" % (info.width, info.height)
        for node in nodes:
            def announced():
                self.info_pub.publish(info)
                return self.rosout.find(pattern, node=node, min_level=Log.INFO, start=start, timeout=0.2)
            self.assertTrue(wait_until(announced, 10.0), "%s did not take the %dx%d camera_info" % (
                node, info.width, info.height))

    def send(self, image=None, compressed=None, stamp=None):
        """Publishes a frame (the good one by default) stamped now unless `stamp` is given;
        returns its stamp."""
        frame = copy.deepcopy(compressed if compressed is not None else (image or self.image))
        frame.header.stamp = stamp or rospy.Time.now()
        frame.header.frame_id = self.image.header.frame_id
        (self.compressed_pub if compressed is not None else self.image_pub).publish(frame)
        return frame.header.stamp

    def assert_seeds(self, counter, what, compressed=False):
        if compressed:
            jpeg = CompressedImage(format="jpeg", data=self.jpeg())
            stamp = self.send(compressed=jpeg)
        else:
            stamp = self.send()
        self.assertTrue(wait_until(lambda: counter.has(stamp), 10.0), "no tag_seed for the good frame %s" % what)
        for node in (RAW, COMPRESSED):
            self.assertTrue(node_alive(node), "%s died" % node)

    def gray(self):
        """The good frame as a grey numpy image (mono8 or bgr8/rgb8)."""
        m = self.image
        channels = {"mono8": 1, "bgr8": 3, "rgb8": 3}[m.encoding]
        pixels = np.frombuffer(bytes(m.data), np.uint8).reshape(m.height, m.step)[:, :m.width * channels]
        return pixels.reshape(m.height, m.width, channels).mean(axis=2).astype(np.uint8)

    def jpeg(self, quality=95):
        out = io.BytesIO()
        PIL.Image.fromarray(self.gray()).save(out, "JPEG", quality=quality)
        return out.getvalue()

    def expect(self, node, pattern, start, timeout=10.0):
        found = self.rosout.find(pattern, node=node, start=start, timeout=timeout)
        self.assertIsNotNone(found, "%s said no %r; it said: %s" % (
            node, pattern, [m.msg for m in self.rosout.all_from(node, start=start)]))
        return found

    # Steps ------------------------------------------------------------------------------------
    def test_10_good_frame_seeds(self):
        self.calibrate(self.info)
        self.assert_seeds(self.seeds, "at the start")
        self.assert_seeds(self.seeds_compressed, "at the start (compressed)", compressed=True)

    def test_20_malformed_raw_images(self):
        start = self.rosout.count()
        long_data = copy.deepcopy(self.image)
        long_data.data = bytes(self.image.data) * 3
        short_data = copy.deepcopy(self.image)
        short_data.data = bytes(self.image.data)[:1000]
        unknown = copy.deepcopy(self.image)
        unknown.encoding = "foo99"
        narrow = copy.deepcopy(self.image)
        narrow.step = self.image.width // 2
        narrow.data = bytes(narrow.step * narrow.height)
        # Each fault is logged once (per 5 s): that line is also the sign that the frame
        # reached the node and was refused there, not lost in a queue.
        for image, said in ((long_data, "bytes of data, but step x height"), (short_data, "1000 bytes of data"),
                            (unknown, "unknown encoding 'foo99'"), (narrow, "less than a row of pixels")):
            stamp = self.send(image)
            self.expect(RAW, r"ignoring a malformed image on /camera/image_raw: .*" + re.escape(said), start)
            self.assertFalse(self.detections.has(stamp), "a malformed frame was processed (%s)" % said)
        # 1 x 1 frame with a matching 1 x 1 calibration: processed (it is well formed), no tag, alive.
        tiny = Image(height=1, width=1, encoding="mono8", step=1, data=b"\x80")
        tiny_info = copy.deepcopy(self.info)
        tiny_info.width = tiny_info.height = 1
        # Intrinsics of that size (a 1 x 1 image with the full frame's fx is refused as implausible).
        tiny_info.K = [1.0, 0.0, 0.5, 0.0, 1.0, 0.5, 0.0, 0.0, 1.0]
        tiny_info.P = [1.0, 0.0, 0.5, 0.0, 0.0, 1.0, 0.5, 0.0, 0.0, 0.0, 1.0, 0.0]
        self.calibrate(tiny_info, nodes=(RAW,))
        stamp = self.send(tiny)
        self.assertTrue(wait_until(lambda: self.detections.has(stamp), 10.0), "the 1x1 frame was not processed")
        self.calibrate(self.info)
        self.assert_seeds(self.seeds, "after malformed frames")

    def test_30_huge_camera_info(self):
        start = self.rosout.count()
        huge = copy.deepcopy(self.info)
        huge.width = huge.height = 100000
        self.info_pub.publish(huge)
        warning = self.expect(RAW, r"ignoring camera_info", start)
        self.assertIn("100000x100000", warning.msg)
        self.assert_seeds(self.seeds, "after a 100000 x 100000 camera_info")

    def test_40_frame_stamped_far_ahead(self):
        start = self.rosout.count()
        self.send(stamp=rospy.Time(4000000000))
        warning = self.expect(RAW, r"skipped: stamped 4000000000", start)
        self.assertIn("ahead of the clock", warning.msg)
        self.assert_seeds(self.seeds, "after a frame from the far future")

    def test_50_malformed_compressed_images(self):
        start = self.rosout.count()
        jpeg = self.jpeg()
        cases = [CompressedImage(format="jpeg", data=b""),
                 CompressedImage(format="jpeg", data=jpeg[:200]),
                 CompressedImage(format="foo", data=b"GIF89a" + bytes(100))]
        for c, said in zip(cases, ("no data (format 'jpeg')", "without its end marker (truncated)",
                                   "neither JPEG nor PNG (format 'foo')")):
            stamp = self.send(compressed=c)
            self.expect(COMPRESSED, r"ignoring a compressed image on .*" + re.escape(said), start)
            self.assertFalse(self.detections_compressed.has(stamp), "a malformed compressed frame was processed")
        self.assert_seeds(self.seeds_compressed, "after malformed compressed frames", compressed=True)


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "tag_localizer_bad_input", TagLocalizerBadInputTest)
