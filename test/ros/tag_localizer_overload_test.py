#!/usr/bin/env python3
"""rostest: tag_localizer_node fed more frames than it can process (tag_localizer_overload.test).

A 1920x1080 C920 frame of the simulated factory (M0's two tags in view,
rendered by a bag written here) is published at 60 Hz for 10 s, each copy
stamped with the wall time it is sent. The node cannot keep up on this
machine: it must drop frames instead of queueing them, so that

  10  the frames it does process are fresh: latency (stamp to the end of its
      processing, ~detections) at most 2x its own processing time of a frame
      plus 20 ms of transport (median and p95); it keeps seeding; its memory
      after the 10 s is within 16 MiB of what it was after the first second
"""

import os
import shutil
import tempfile
import threading
import time
import unittest

import numpy as np
import rosbag
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped
from sensor_msgs.msg import CameraInfo, Image
from tag_amcl.msg import TagDetectionArray

import rostest_support as support

RATE = 60.0  # Hz
SECONDS = 10.0
TRANSPORT = 0.02  # s: two local hops of a 2 MB message


def node_pid(name):
    import rosgraph
    import xmlrpc.client
    uri = rosgraph.Master("/overload_test").lookupNode(name)
    return xmlrpc.client.ServerProxy(uri).getPid("/overload_test")[2]


class TagLocalizerOverloadTest(unittest.TestCase):

    def test_10_frames_are_dropped_not_queued(self):
        rospy.init_node("overload_test")
        tmp = tempfile.mkdtemp(prefix="tag_localizer_overload_")
        try:
            scenario = support.scenario_copy("factory", tmp, camera_rate=5.0,
                                             camera_calibration="config/cameras/c920_1920x1080.yaml")
            bag_path = os.path.join(tmp, "factory.bag")
            support.write_sim_bag(scenario, bag_path, camera_rate=5.0, duration=0.5)
            with rosbag.Bag(bag_path) as bag:
                mounts = [m for _, msg, _ in bag.read_messages(topics=["/tf_static"]) for m in msg.transforms]
                image = next(msg for _, msg, _ in bag.read_messages(topics=["/camera/image_raw"]))
                info = next(msg for _, msg, _ in bag.read_messages(topics=["/camera/camera_info"]))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
        self.assertEqual((image.width, image.height), (1920, 1080))

        lock = threading.Lock()
        detections, seeds = [], []

        def detected(msg):
            with lock:
                detections.append((msg.header.stamp.to_sec(), msg.latency, msg.processing_time))

        rospy.Subscriber("/tag_localizer/detections", TagDetectionArray, detected, queue_size=1000)
        rospy.Subscriber("/tag_seed", PoseWithCovarianceStamped, lambda m: seeds.append(m), queue_size=1000)
        image_pub = rospy.Publisher("/camera/image_raw", Image, queue_size=1)
        info_pub = rospy.Publisher("/camera/camera_info", CameraInfo, queue_size=1)
        static = tf2_ros.StaticTransformBroadcaster()
        for m in mounts:
            m.header.stamp = rospy.Time.now()
        static.sendTransform(mounts)
        self.assertTrue(support.wait_until(lambda: image_pub.get_num_connections() >= 1 and
                                           info_pub.get_num_connections() >= 1, 30.0))
        pid = node_pid("/tag_localizer")
        sent, rss_early = 0, None
        start = time.monotonic()
        while time.monotonic() - start < SECONDS:
            stamp = rospy.Time.now()
            image.header.stamp = info.header.stamp = stamp
            info_pub.publish(info)
            image_pub.publish(image)
            sent += 1
            if rss_early is None and time.monotonic() - start > 1.0:
                rss_early = support.rss_kib(pid)
            # The camera's frame period (a rate, not a synchronisation).
            time.sleep(max(0.0, start + sent / RATE - time.monotonic()))
        rate = sent / (time.monotonic() - start)
        support.wait_until(lambda: len(detections) > 0 and detections[-1][0] >= stamp.to_sec() - 1.0, 10.0)
        rss_late = support.rss_kib(pid)
        with lock:
            got = list(detections)
        self.assertGreater(len(got), 10, "too few frames processed")
        latency = np.array([g[1] for g in got[3:]])
        cost = np.array([g[2] for g in got[3:]])
        bound = 2.0 * np.median(cost) + TRANSPORT
        print("sent %d frames at %.1f Hz; processed %d (%.0f %%); processing median %.1f ms, p95 %.1f ms; "
              "latency median %.1f ms, p95 %.1f ms (bound %.1f ms); %d seeds; RSS %d -> %d KiB" % (
                  sent, rate, len(got), 100.0 * len(got) / sent, 1e3 * np.median(cost), 1e3 * np.percentile(cost, 95),
                  1e3 * np.median(latency), 1e3 * np.percentile(latency, 95), 1e3 * bound, len(seeds), rss_early,
                  rss_late))
        self.assertLess(len(got), sent, "every frame processed: the node was not overloaded")
        self.assertLessEqual(np.median(latency), bound)
        self.assertLessEqual(np.percentile(latency, 95), 2.0 * np.percentile(cost, 95) + TRANSPORT)
        self.assertGreater(len(seeds), 0, "no seed under load")
        self.assertLess(rss_late - rss_early, 16 * 1024, "memory grew under load")


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "tag_localizer_overload", TagLocalizerOverloadTest)
