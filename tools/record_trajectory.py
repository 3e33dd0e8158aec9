#!/usr/bin/env python3
"""Record a localizer's trajectory at every laser scan, as the benchmark needs it.

A rospy node. For every message on `scan` it looks up ~global_frame ->
~base_frame at the scan's header stamp through tf2 and writes one CSV row
`stamp,x,y,yaw` (stamp with 6 decimals, exactly the scan's header stamp, so
tools/relations_error.py can match benchmark relations with --max-dt 0.0005).

The localizer publishes map -> odom only after it has processed a scan, so a
lookup may have to wait: each scan is given ~timeout seconds of *wall* time,
counted from its arrival (wall time, because with use_sim_time the ROS clock
stops when the bag ends, and a backlog must not make the wait grow). A scan
older than the first map -> odom is given up at once (tf does not
extrapolate into the past). Scans whose pose cannot be found are counted and
skipped, never written with a made-up pose.

What the main CSV measures: the pose a tf consumer gets at the scan's stamp
once the localizer has processed that scan. A localizer sends map -> odom
for a scan last at stamp + transform_tolerance (amcl, Beluga) or just short
of it (tag_amcl: 1 us, see include/tag_amcl/ros/map_to_odom_stamps.h), so
the recorder first waits until tf reaches stamp + ~transform_tolerance - 1 us,
then looks up at the stamp. For amcl, which sends only the post-dated
transform, tf then interpolates between the corrections of earlier scans
and this one; tag_amcl also sends it at the scan's stamp, so the lookup
returns this scan's correction. With ~estimate_output set, a second CSV
(same format) holds the localizer's own estimate at each scan: map -> odom
at that post-dated stamp composed with odom -> base_link at the stamp.

Rows are written by a worker thread in arrival order and line-flushed. On
shutdown (SIGINT, rosnode kill) the scans still queued are resolved from the
transforms already received, the files are closed and a summary is logged
(and printed as the last line of stdout).

Parameters:
  ~output               CSV path (required)
  ~global_frame         default "map"
  ~base_frame           default "base_link"
  ~timeout              s of wall time per scan, default 2.0
  ~cache_time           s of tf history kept, default 600 (a backlog must not outlive it)
  ~estimate_output      optional second CSV, see above
  ~odom_frame           default "odom" (for ~estimate_output)
  ~transform_tolerance  s, default 0.1: the localizer's post-dating
"""

import collections
import math
import os
import sys
import threading
import time

import rospy
import tf2_ros
from sensor_msgs.msg import LaserScan

TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException,
             tf2_ros.ExtrapolationException)


def format_stamp(stamp):
    """Exact decimal `secs.micros` of a rospy.Time, rounded to the microsecond."""
    micros = (stamp.nsecs + 500) // 1000
    secs = stamp.secs
    if micros >= 1000000:
        secs, micros = secs + 1, micros - 1000000
    return "%d.%06d" % (secs, micros)


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def planar(transform):
    t = transform.transform
    return t.translation.x, t.translation.y, yaw_of(t.rotation)


def compose(a, b):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1],
            math.atan2(math.sin(a[2] + b[2]), math.cos(a[2] + b[2])))


def open_csv(path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    csv = open(path, "w", buffering=1)  # line-buffered: progress is visible
    csv.write("stamp,x,y,yaw\n")
    return csv


class TrajectoryRecorder:
    def __init__(self):
        self.output = rospy.get_param("~output", "")
        if not self.output:
            raise ValueError("~output (CSV path) is required")
        self.global_frame = rospy.get_param("~global_frame", "map").lstrip("/")
        self.base_frame = rospy.get_param("~base_frame", "base_link").lstrip("/")
        self.odom_frame = rospy.get_param("~odom_frame", "odom").lstrip("/")
        self.timeout = float(rospy.get_param("~timeout", 2.0))
        # The last stamp a localizer sends a scan's map -> odom at (see above).
        self.postdate = rospy.Duration.from_sec(max(0.0, float(rospy.get_param("~transform_tolerance", 0.1)) - 1e-6))
        cache_time = float(rospy.get_param("~cache_time", 600.0))
        self.estimate_output = rospy.get_param("~estimate_output", "")

        self.csv = open_csv(self.output)
        self.estimate_csv = open_csv(self.estimate_output) if self.estimate_output else None

        self.buffer = tf2_ros.Buffer(cache_time=rospy.Duration(cache_time))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.queue = collections.deque()  # (stamp, wall arrival time)
        self.condition = threading.Condition()
        self.stopping = False
        self.received = 0
        self.written = 0
        self.failed = 0
        self.estimates_written = 0
        self.last_error = ""
        self.worker = threading.Thread(target=self._work, name="record_trajectory", daemon=True)
        self.worker.start()
        self.subscriber = rospy.Subscriber("scan", LaserScan, self._scan, queue_size=100000)
        rospy.loginfo("record_trajectory: %s -> %s at every scan on %s into %s%s",
                      self.global_frame, self.base_frame, self.subscriber.resolved_name,
                      self.output, (" (estimates into %s)" % self.estimate_output)
                      if self.estimate_output else "")

    def _scan(self, msg):
        with self.condition:
            self.queue.append((msg.header.stamp, time.monotonic()))
            self.received += 1
            self.condition.notify()

    def _lookup(self, target, source, stamp, deadline):
        """target <- source at `stamp`, waiting (wall time) until `deadline`; None if not found."""
        while True:
            try:
                return self.buffer.lookup_transform(target, source, stamp)
            except TF_ERRORS as error:
                self.last_error = str(error)
                if "into the past" in self.last_error:
                    return None  # older than the first transform: never there
            if time.monotonic() >= deadline:
                return None
            time.sleep(0.002)

    def _write(self, csv, stamp, pose):
        csv.write("%s,%.6f,%.6f,%.6f\n" % (format_stamp(stamp), pose[0], pose[1], pose[2]))

    def _process(self, stamp, arrival, draining):
        deadline = arrival + self.timeout
        if draining:
            deadline = min(deadline, time.monotonic())  # no new tf arrives any more
        correction = self._lookup(self.global_frame, self.odom_frame, stamp + self.postdate, deadline)
        transform = self._lookup(self.global_frame, self.base_frame, stamp, deadline) if correction else None
        if transform is None:
            self.failed += 1
            if self.failed == 1 or self.failed % 100 == 0:
                rospy.logwarn("record_trajectory: no %s -> %s at %s within %.1f s (%d so far): %s",
                              self.global_frame, self.base_frame, format_stamp(stamp),
                              self.timeout, self.failed, self.last_error)
            return
        self._write(self.csv, stamp, planar(transform))
        self.written += 1
        if self.estimate_csv is not None:
            odom = self._lookup(self.odom_frame, self.base_frame, stamp, deadline)
            if correction is not None and odom is not None:
                self._write(self.estimate_csv, stamp, compose(planar(correction), planar(odom)))
                self.estimates_written += 1

    def _work(self):
        while True:
            with self.condition:
                while not self.queue and not self.stopping:
                    self.condition.wait(0.1)
                if self.stopping:
                    return
                stamp, arrival = self.queue.popleft()
            self._process(stamp, arrival, draining=False)

    def finish(self):
        with self.condition:
            self.stopping = True
            self.condition.notify()
        self.worker.join()
        while self.queue:
            stamp, arrival = self.queue.popleft()
            self._process(stamp, arrival, draining=True)
        self.csv.close()
        if self.estimate_csv is not None:
            self.estimate_csv.close()
        message = ("record_trajectory: %d scans, %d poses written to %s, %d without a pose"
                   % (self.received, self.written, self.output, self.failed))
        if self.estimate_csv is not None:
            message += "; %d estimates written to %s" % (self.estimates_written,
                                                         self.estimate_output)
        rospy.loginfo(message)
        print(message, flush=True)


def main():
    rospy.init_node("trajectory_recorder")
    try:
        recorder = TrajectoryRecorder()
    except (ValueError, OSError) as error:
        rospy.logfatal("record_trajectory: %s", error)
        print("record_trajectory: error: %s" % error, file=sys.stderr)
        return 2
    rospy.spin()  # returns on SIGINT / rosnode kill
    recorder.finish()
    return 0


if __name__ == "__main__":
    sys.exit(main())
