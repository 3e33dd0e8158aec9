#!/usr/bin/env python3
"""rostest: image stamp to tag_seed latency in wall time (tag_latency.test).

The C920 frames of a 4 s factory bag (written here, camera 5 Hz, the first
frames show M0's two tags) are republished at 5 Hz, each stamped with the
wall time at which it is sent, with their camera_info and the camera mount
on /tf_static. For every tag_seed the latency is its arrival time minus its
stamp (the image's): detection, pose, solve and both transports.

  10  at least half the frames give a tag_seed stamped with their image's
      stamp (the robot turns away from M0 after ~3 s); median latency
      <= 0.1 s (the figures are logged)
"""

import os
import shutil
import tempfile
import threading
import time
import unittest

import rosbag
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped
from sensor_msgs.msg import CameraInfo, Image

from rostest_support import subscriber_count, wait_until, write_sim_bag

FRAME_PERIOD = 0.2  # s (5 Hz)
MAX_MEDIAN_LATENCY = 0.1  # s


class TagLatencyTest(unittest.TestCase):

    def test_10_latency(self):
        rospy.init_node("tag_latency_test")
        tmp = tempfile.mkdtemp(prefix="tag_latency_")
        try:
            bag_path = os.path.join(tmp, "factory.bag")
            write_sim_bag("factory", bag_path, camera_rate=5.0, duration=4.0)
            with rosbag.Bag(bag_path) as bag:
                mounts = [m for _, msg, _ in bag.read_messages(topics=["/tf_static"]) for m in msg.transforms]
                images = [msg for _, msg, _ in bag.read_messages(topics=["/camera/image_raw"])]
                infos = [msg for _, msg, _ in bag.read_messages(topics=["/camera/camera_info"])]
            self.assertTrue(images and len(images) == len(infos))

            arrivals = {}  # seed stamp -> wall arrival time
            lock = threading.Lock()

            def seed_received(msg):
                with lock:
                    arrivals[msg.header.stamp.to_nsec()] = time.time()

            rospy.Subscriber("/tag_seed", PoseWithCovarianceStamped, seed_received, queue_size=100)
            image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
            info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=1)
            static = tf2_ros.StaticTransformBroadcaster()
            now = rospy.Time.now()
            for m in mounts:
                m.header.stamp = now
            static.sendTransform(mounts)
            self.assertTrue(wait_until(lambda: image_pub.get_num_connections() >= 1 and
                                       info_pub.get_num_connections() >= 1 and
                                       subscriber_count("/tag_seed") >= 1, 30.0),
                            "tag_localizer_node did not connect")
            sent = []
            for image, info in zip(images, infos):
                stamp = rospy.Time.from_sec(time.time())
                image.header.stamp = info.header.stamp = stamp
                info_pub.publish(info)
                image_pub.publish(image)
                sent.append(stamp.to_nsec())
                time.sleep(FRAME_PERIOD)  # the camera's frame rate, not a synchronisation
            wait_until(lambda: len(arrivals) >= 1 and max(arrivals) >= sent[-3], 10.0)
            with lock:
                latency = sorted(arrivals[s] - s * 1e-9 for s in sent if s in arrivals)
            self.assertGreaterEqual(len(latency), len(sent) // 2,
                                    "%d of %d frames gave a seed" % (len(latency), len(sent)))
            median = latency[len(latency) // 2]
            p95 = latency[min(len(latency) - 1, int(round(0.95 * (len(latency) - 1))))]
            rospy.loginfo("image stamp -> tag_seed: %d seeds of %d frames, latency median %.1f ms, "
                          "p95 %.1f ms, max %.1f ms", len(latency), len(sent), 1e3 * median, 1e3 * p95,
                          1e3 * latency[-1])
            self.assertGreater(latency[0], 0.0)
            self.assertLessEqual(median, MAX_MEDIAN_LATENCY)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "tag_latency", TagLatencyTest)
