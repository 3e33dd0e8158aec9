"""Shared pieces of tag_amcl's rostests (imported by the *_test.py test nodes).

- where the package sources and the shared test data are;
- a small known world (a room with obstacles) rasterised into a map_server
  map (PGM + YAML) at test time, and exact laser ranges in it;
- a simulated robot publishing /clock, tf (odom -> base_link, base_link ->
  laser) and scans, whose truth is known at every stamp;
- tag_amcl_node started as a subprocess (own parameters, stdout and stderr
  captured, stopped by its PID);
- collectors for topics and /rosout with bounded, condition-based waits.

All waits use wall time: with use_sim_time the ROS clock is ours and can go
backwards, so rospy.sleep / rospy timers are not used.
"""

import math
import os
import re
import shutil
import signal
import subprocess
import tempfile
import threading
import unittest
import time

import numpy as np
import rospkg
import rospy
import tf2_ros
import yaml
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
from rosgraph_msgs.msg import Clock, Log
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

PACKAGE = "tag_amcl"


# std_srvs/Empty. Debian ships its Python module separately (python3-std-srvs)
# and the project's dependency list does not install it: fall back to an
# equivalent class (same type and md5: an empty service).
try:
    from std_srvs.srv import Empty  # noqa: F401
except ImportError:
    import genpy

    class _EmptyMessage(genpy.Message):
        _md5sum = "d41d8cd98f00b204e9800998ecf8427e"
        _has_header = False
        _full_text = ""
        __slots__ = []
        _slot_types = []

        def serialize(self, buff):
            pass

        def deserialize(self, str):  # noqa: A002 (genpy's signature)
            return self

        def serialize_numpy(self, buff, numpy):
            pass

        def deserialize_numpy(self, str, numpy):  # noqa: A002
            return self

    class EmptyRequest(_EmptyMessage):
        _type = "std_srvs/EmptyRequest"

    class EmptyResponse(_EmptyMessage):
        _type = "std_srvs/EmptyResponse"

    class Empty(object):
        _type = "std_srvs/Empty"
        _md5sum = "d41d8cd98f00b204e9800998ecf8427e"
        _request_class = EmptyRequest
        _response_class = EmptyResponse


# --- paths ---------------------------------------------------------------------

def package_source_dir():
    """The package's real source directory: the workspace's package folder
    holds links to the repository's entries (scripts/build.sh)."""
    package_xml = os.path.join(rospkg.RosPack().get_path(PACKAGE), "package.xml")
    return os.path.dirname(os.path.realpath(package_xml))


def shared_data_dir():
    """../shared/data next to the project (where CI keeps the real logs)."""
    return os.path.realpath(os.path.join(package_source_dir(), "..", "shared", "data"))


def node_executable(name="tag_amcl_node"):
    import roslib.packages
    paths = roslib.packages.find_node(PACKAGE, name)
    if not paths:
        raise RuntimeError("%s is not built (catkin_make in the workspace)" % name)
    return paths[0]


# --- waiting -----------------------------------------------------------------------

def wait_until(condition, timeout, period=0.005):
    """Polls condition() until it is truthy or `timeout` wall seconds passed; returns its value."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value or time.monotonic() >= deadline or rospy.is_shutdown():
            return value
        time.sleep(period)


def localization_logs(truth_queue_size=5000):
    """TopicLogs of tag_amcl_node's /tag_amcl/status and /amcl_pose and of the
    simulator's /ground_truth: (status, poses, truth)."""
    from nav_msgs.msg import Odometry
    from tag_amcl.msg import LocalizationStatus
    return (TopicLog("/tag_amcl/status", LocalizationStatus), TopicLog("/amcl_pose", PoseWithCovarianceStamped),
            TopicLog("/ground_truth", Odometry, queue_size=truth_queue_size))


def wait_for_pose_until(pose_log, end, timeout=10.0, period=0.005):
    """Waits until the last message of pose_log is stamped `end` (s) or later; whether it came."""
    return wait_until(lambda: pose_log.last() is not None and pose_log.last().header.stamp.to_sec() >= end,
                      timeout, period=period)


def wait_for_amcl_and_tag_localizer(status_log, start=0, failure_prefix="", failure_details=""):
    """Waits (30 s each) for a status of tag_amcl_node from index `start` of
    status_log on, then for subscribers to /camera/image_raw and /tag_seed
    (the tag localizer and tag_amcl_node); raises RuntimeError (its message
    `failure_prefix` + what did not come [+ `failure_details`]) otherwise."""
    if not status_log.wait_for(timeout=30.0, start=start):
        raise RuntimeError(failure_prefix + "tag_amcl_node published no status" + failure_details)
    if not wait_until(lambda: subscriber_count("/camera/image_raw") >= 1 and
                      subscriber_count("/tag_seed") >= 1, 30.0):
        raise RuntimeError(failure_prefix + "the nodes did not subscribe")


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def angle_diff(a, b):
    return math.atan2(math.sin(a - b), math.cos(a - b))


def compose(a, b):
    """a * b for planar poses (x, y, yaw)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return (a[0] + c * b[0] - s * b[1], a[1] + s * b[0] + c * b[1], a[2] + b[2])


def inverse(a):
    c, s = math.cos(a[2]), math.sin(a[2])
    return (-c * a[0] - s * a[1], s * a[0] - c * a[1], -a[2])


def stamp_key(stamp):
    return stamp.secs * 1000000000 + stamp.nsecs


# --- collectors ----------------------------------------------------------------------

class TopicLog:
    """Every message of a topic, with a condition to wait on."""

    def __init__(self, topic, msg_type, queue_size=1000):
        self.messages = []
        self.condition = threading.Condition()
        self.subscriber = rospy.Subscriber(topic, msg_type, self._received, queue_size=queue_size)

    def _received(self, msg):
        with self.condition:
            self.messages.append(msg)
            self.condition.notify_all()

    def count(self):
        with self.condition:
            return len(self.messages)

    def last(self):
        with self.condition:
            return self.messages[-1] if self.messages else None

    def since(self, index):
        with self.condition:
            return list(self.messages[index:])

    def wait_for(self, predicate=lambda m: True, timeout=10.0, start=0):
        """The first message from index `start` on that satisfies predicate, or None."""
        deadline = time.monotonic() + timeout
        with self.condition:
            index = start
            while True:
                while index < len(self.messages):
                    if predicate(self.messages[index]):
                        return self.messages[index]
                    index += 1
                remaining = deadline - time.monotonic()
                if remaining <= 0 or rospy.is_shutdown():
                    return None
                self.condition.wait(min(remaining, 0.1))


class RosoutLog(TopicLog):
    """/rosout of every node; helpers to find a node's warnings by text."""

    def __init__(self):
        super().__init__("/rosout", Log, queue_size=10000)

    def find(self, pattern, node=None, min_level=Log.WARN, start=0, timeout=10.0):
        regex = re.compile(pattern)

        def matches(m):
            return (m.level >= min_level and (node is None or m.name == node)
                    and regex.search(m.msg) is not None)

        return self.wait_for(matches, timeout=timeout, start=start)

    def all_from(self, node, min_level=Log.WARN, start=0):
        return [m for m in self.since(start) if m.name == node and m.level >= min_level]


class TfWatch:
    """Raw /tf messages: every transform of a parent -> child pair as it was published."""

    def __init__(self):
        self.lock = threading.Lock()
        self.transforms = {}  # (parent, child) -> list of TransformStamped
        self.subscriber = rospy.Subscriber("/tf", TFMessage, self._received, queue_size=1000)

    def _received(self, msg):
        with self.lock:
            for t in msg.transforms:
                key = (t.header.frame_id.lstrip("/"), t.child_frame_id.lstrip("/"))
                self.transforms.setdefault(key, []).append(t)

    def count(self, parent, child):
        with self.lock:
            return len(self.transforms.get((parent, child), []))

    def stamps(self, parent, child):
        with self.lock:
            return {stamp_key(t.header.stamp) for t in self.transforms.get((parent, child), [])}

    def last(self, parent, child):
        with self.lock:
            values = self.transforms.get((parent, child), [])
            return values[-1] if values else None


# --- the world -------------------------------------------------------------------------

class BoxWorld:
    """A 10 m x 7 m room with a box, a wall stub and a pillar (no symmetry).

    Walls are line segments: ranges are exact ray/segment intersections and
    the map marks every cell whose centre lies within `wall_halfwidth` of a
    segment as occupied, so the map is what the laser sees.
    """

    RESOLUTION = 0.05
    ORIGIN = (-1.0, -1.0)
    SIZE = (12.0, 9.0)  # m

    def __init__(self):
        segments = []

        def rectangle(x0, y0, x1, y1):
            segments.extend([((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)),
                             ((x1, y1), (x0, y1)), ((x0, y1), (x0, y0))])

        rectangle(0.0, 0.0, 10.0, 7.0)   # the room
        rectangle(2.0, 4.6, 3.5, 5.6)    # a box
        rectangle(7.5, 5.0, 8.0, 5.5)    # a pillar
        segments.append(((6.5, 0.0), (6.5, 2.6)))  # a wall stub
        segments.append(((0.0, 2.0), (1.2, 2.0)))  # a shelf along the left wall
        self.segments = np.array(segments, dtype=float)  # (S, 2, 2)
        self.solid = [(2.0, 4.6, 3.5, 5.6), (7.5, 5.0, 8.0, 5.5)]
        self.inside = (0.0, 0.0, 10.0, 7.0)

    # Map ------------------------------------------------------------------------
    def grid(self, wall_halfwidth=0.05):
        """uint8 image rows top-down as map_server reads it: 0 occupied, 254 free, 205 unknown."""
        res = self.RESOLUTION
        width, height = int(round(self.SIZE[0] / res)), int(round(self.SIZE[1] / res))
        xs = self.ORIGIN[0] + (np.arange(width) + 0.5) * res
        ys = self.ORIGIN[1] + (np.arange(height) + 0.5) * res
        gx, gy = np.meshgrid(xs, ys)  # row j = y index from the bottom
        distance = np.full(gx.shape, np.inf)
        for (ax, ay), (bx, by) in self.segments:
            dx, dy = bx - ax, by - ay
            t = np.clip(((gx - ax) * dx + (gy - ay) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
            distance = np.minimum(distance, np.hypot(gx - (ax + t * dx), gy - (ay + t * dy)))
        x0, y0, x1, y1 = self.inside
        inside = (gx > x0) & (gx < x1) & (gy > y0) & (gy < y1)
        image = np.full(gx.shape, 205, dtype=np.uint8)
        image[inside] = 254
        for bx0, by0, bx1, by1 in self.solid:
            image[(gx >= bx0) & (gx <= bx1) & (gy >= by0) & (gy <= by1)] = 0
        image[distance <= wall_halfwidth] = 0
        return image[::-1, :]  # PGM rows go top-down

    def write_map(self, directory, name="box_world"):
        """Writes NAME.pgm + NAME.yaml (map_server format); returns the YAML path."""
        image = self.grid()
        pgm = os.path.join(directory, name + ".pgm")
        with open(pgm, "wb") as f:
            f.write(b"P5\n%d %d\n255\n" % (image.shape[1], image.shape[0]))
            f.write(image.tobytes())
        yaml_path = os.path.join(directory, name + ".yaml")
        with open(yaml_path, "w") as f:
            f.write("image: %s.pgm\nresolution: %.3f\norigin: [%.3f, %.3f, 0.0]\n"
                    "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
                    % (name, self.RESOLUTION, self.ORIGIN[0], self.ORIGIN[1]))
        return yaml_path

    def occupancy_grid(self, origin_shift=(0.0, 0.0), frame="map"):
        """The map as map_server publishes it (nav_msgs/OccupancyGrid: 100, 0, -1), its
        origin moved by origin_shift (the same room in a map frame shifted by -origin_shift)."""
        from nav_msgs.msg import OccupancyGrid
        image = self.grid()[::-1, :]  # row 0 at the bottom
        cells = np.full(image.shape, -1, dtype=np.int8)
        cells[image == 0] = 100
        cells[image == 254] = 0
        grid = OccupancyGrid()
        grid.header.frame_id = frame
        grid.info.resolution = self.RESOLUTION
        grid.info.height, grid.info.width = cells.shape
        grid.info.origin.position.x = self.ORIGIN[0] + origin_shift[0]
        grid.info.origin.position.y = self.ORIGIN[1] + origin_shift[1]
        grid.info.origin.orientation.w = 1.0
        grid.data = cells.flatten().tolist()
        return grid

    def free_mask(self):
        """Boolean grid (row j from the bottom) of the free cells, as the node should read them."""
        return self.grid()[::-1, :] == 254

    # Laser ----------------------------------------------------------------------
    def ranges(self, pose, angles, max_range):
        """Exact ranges from `pose` (laser frame in the world) along `angles`."""
        px, py, pyaw = pose
        directions = np.stack([np.cos(pyaw + angles), np.sin(pyaw + angles)], axis=1)  # (B, 2)
        a = self.segments[:, 0, :]  # (S, 2)
        e = self.segments[:, 1, :] - a
        # Solve p + r d = a + u e for r, u.
        denom = directions[:, None, 0] * e[None, :, 1] - directions[:, None, 1] * e[None, :, 0]
        wx, wy = a[None, :, 0] - px, a[None, :, 1] - py
        with np.errstate(divide="ignore", invalid="ignore"):
            r = (wx * e[None, :, 1] - wy * e[None, :, 0]) / denom
            u = (wx * directions[:, None, 1] - wy * directions[:, None, 0]) / denom
        valid = (np.abs(denom) > 1e-12) & (r > 1e-6) & (u >= 0.0) & (u <= 1.0)
        r = np.where(valid, r, np.inf)
        best = r.min(axis=1)
        return np.where(best <= max_range, best, np.inf)


# --- the simulated robot -------------------------------------------------------------------

class SimRobot:
    """A robot driving a circle in BoxWorld, with perfect odometry.

    A thread advances simulated time by `dt` per step at `speed` x real
    time, publishing /clock (when `publish_clock`), odom -> base_link every
    step and a scan every `scan_every` steps. The truth is a function of the
    motion time tau (advanced only while `moving`), so restart() replays the
    same trajectory from the start like a looping bag. map -> odom of the
    truth is the start pose (odometry starts at zero).

    Test hooks (under `lock`, see set()): moving, speed, scan_every,
    publish_odom, tf_after_scan, scan_frame, scan_filter (a function
    ranges -> ranges, e.g. NaNs), scan_empty, scan_mutator (a function that
    edits each LaserScan message in place, e.g. its angle fields).
    """

    CENTER = (4.6, 3.1)
    RADIUS = 1.2
    LASER_IN_BASE = (0.1, 0.0, 0.0)
    START_TIME = 1000.0

    def __init__(self, world, speed=2.0, dt=0.05, scan_every=2, publish_clock=True,
                 linear_speed=0.3, beams=181, max_range=20.0):
        self.world = world
        self.speed = speed
        self.dt = dt
        self.scan_every = scan_every
        self.publish_clock = publish_clock
        self.linear_speed = linear_speed
        self.max_range = max_range
        self.angles = np.linspace(-math.pi / 2, math.pi / 2, beams)
        self.lock = threading.RLock()
        self.moving = False
        self.publish_odom = True
        self.scan_frame = "laser"
        self.scan_filter = None
        self.scan_empty = False
        self.scan_mutator = None
        self.hold_data = False
        self.tf_after_scan = False  # publish each step's odometry right after its scan
        self.scan_stamps = []  # every scan published, in order
        self.time = self.START_TIME
        self.tau = 0.0
        self.step_count = 0
        self.scans_published = 0
        self.truth_by_stamp = {}  # stamp key -> base_link in map
        self.odom_by_stamp = {}
        self.stop_event = threading.Event()
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=100)
        self.scan_pub = rospy.Publisher("scan", LaserScan, queue_size=100)
        self.static_broadcaster = tf2_ros.StaticTransformBroadcaster()
        self.thread = threading.Thread(target=self._run, name="sim_robot", daemon=True)

    # Truth ------------------------------------------------------------------------
    def pose_at_tau(self, tau):
        """base_link in map: counter-clockwise on the circle, heading along it."""
        w = self.linear_speed / self.RADIUS
        phase = -math.pi / 2 + w * tau  # start at the bottom of the circle, heading +x
        cx, cy = self.CENTER
        return (cx + self.RADIUS * math.cos(phase), cy + self.RADIUS * math.sin(phase),
                phase + math.pi / 2)

    @property
    def start_pose(self):
        return self.pose_at_tau(0.0)

    def odom_of(self, pose):
        return compose(inverse(self.start_pose), pose)

    def truth_at(self, stamp):
        with self.lock:
            return self.truth_by_stamp.get(stamp_key(stamp))

    def now(self):
        with self.lock:
            return rospy.Time.from_sec(self.time)

    # Control ----------------------------------------------------------------------
    def start(self):
        t = TransformStamped()
        t.header.stamp = rospy.Time.from_sec(self.START_TIME)
        t.header.frame_id = "base_link"
        t.child_frame_id = "laser"
        t.transform.translation.x, t.transform.translation.y = self.LASER_IN_BASE[:2]
        t.transform.rotation.w = 1.0
        self.static_broadcaster.sendTransform(t)
        self.thread.start()

    def stop(self):
        self.stop_event.set()
        if self.thread.is_alive():
            self.thread.join(5.0)

    def set(self, **kwargs):
        with self.lock:
            for key, value in kwargs.items():
                if not hasattr(self, key):
                    raise AttributeError(key)
                setattr(self, key, value)

    def restart(self, time_sec=None, hold_data=False):
        """Time (default: the start) and the robot back to the start, as a bag loop does.
        hold_data: only /clock goes on until set(hold_data=False): /tf and /clock are two
        topics, and a node may get the new timeline's tf before its clock has gone back
        (tf2 then drops it as TF_OLD_DATA); a test waits for the node to see the jump first."""
        with self.lock:
            self.time = self.START_TIME if time_sec is None else time_sec
            self.tau = 0.0
            self.step_count = 0
            self.hold_data = hold_data

    def wait_sim(self, seconds, timeout=None):
        """Waits until `seconds` of simulated time passed (bounded by wall time)."""
        with self.lock:
            target = self.time + seconds
        limit = timeout if timeout is not None else 5.0 + 3.0 * seconds / self.speed
        return wait_until(lambda: self.time >= target, limit)

    def wait_scans(self, n, timeout=None):
        with self.lock:
            target = self.scans_published + n
        limit = timeout if timeout is not None else 5.0 + 3.0 * n * self.scan_every * self.dt / self.speed
        return wait_until(lambda: self.scans_published >= target, limit)

    # Thread -------------------------------------------------------------------------
    def _run(self):
        next_wall = time.monotonic()
        while not self.stop_event.is_set() and not rospy.is_shutdown():
            with self.lock:
                self._step()
            next_wall += self.dt / self.speed
            delay = next_wall - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            else:
                next_wall = time.monotonic()

    def _step(self):
        self.time += self.dt
        if self.moving:
            self.tau += self.dt
        self.step_count += 1
        stamp = rospy.Time.from_sec(self.time)
        if self.publish_clock:
            self.clock_pub.publish(Clock(clock=stamp))
        if self.hold_data:
            return
        pose = self.pose_at_tau(self.tau)
        odom = self.odom_of(pose)
        key = stamp_key(stamp)
        self.truth_by_stamp[key] = pose
        self.odom_by_stamp[key] = odom
        scan = self._scan(stamp, pose) if self.step_count % self.scan_every == 0 else None
        if scan is not None and self.tf_after_scan:
            self._publish_scan(scan)
        if self.publish_odom:
            t = TransformStamped()
            t.header.stamp = stamp
            t.header.frame_id = "odom"
            t.child_frame_id = "base_link"
            t.transform.translation.x, t.transform.translation.y = odom[0], odom[1]
            t.transform.rotation.z = math.sin(odom[2] / 2.0)
            t.transform.rotation.w = math.cos(odom[2] / 2.0)
            self.tf_pub.publish(TFMessage(transforms=[t]))
        if scan is not None and not self.tf_after_scan:
            self._publish_scan(scan)

    def publish_extra_scan(self, stamp):
        """One valid scan of the current pose with the given stamp, between the regular ones
        (not counted in scan_stamps)."""
        with self.lock:
            msg = self._scan(stamp, self.pose_at_tau(self.tau))
            self.scan_pub.publish(msg)

    def _publish_scan(self, scan):
        if self.scan_mutator is not None:
            self.scan_mutator(scan)
        self.scan_pub.publish(scan)
        self.scan_stamps.append(scan.header.stamp)
        self.scans_published += 1

    def _scan(self, stamp, pose):
        laser = compose(pose, self.LASER_IN_BASE)
        msg = LaserScan()
        msg.header.stamp = stamp
        msg.header.frame_id = self.scan_frame
        msg.angle_min = float(self.angles[0])
        msg.angle_max = float(self.angles[-1])
        msg.angle_increment = float(self.angles[1] - self.angles[0])
        msg.range_min = 0.1
        msg.range_max = self.max_range
        if self.scan_empty:
            msg.ranges = []
            return msg
        ranges = self.world.ranges(laser, self.angles, self.max_range)
        if self.scan_filter is not None:
            ranges = self.scan_filter(ranges)
        msg.ranges = [float(r) for r in ranges]
        return msg


def initial_pose_msg(pose, frame="map", stamp=None, variances=(0.25, 0.25, 0.07)):
    msg = PoseWithCovarianceStamped()
    msg.header.frame_id = frame
    msg.header.stamp = stamp if stamp is not None else rospy.Time(0)
    msg.pose.pose.position.x, msg.pose.pose.position.y = pose[0], pose[1]
    msg.pose.pose.orientation.z = math.sin(pose[2] / 2.0)
    msg.pose.pose.orientation.w = math.cos(pose[2] / 2.0)
    msg.pose.covariance[0], msg.pose.covariance[7], msg.pose.covariance[35] = variances
    return msg


# --- the node under test ---------------------------------------------------------------------

class NodeProcess:
    """tag_amcl_node (or any command) as a child process with its output in files."""

    def __init__(self, name, params=None, args=(), executable=None, log_dir=None):
        self.name = name
        self.log_dir = log_dir or tempfile.mkdtemp(prefix="tag_amcl_%s_" % name)
        if params is not None:
            if rospy.has_param("/" + name):
                rospy.delete_param("/" + name)
            rospy.set_param("/" + name, params)
        command = [executable or node_executable(), "__name:=" + name] + list(args)
        self.stdout_path = os.path.join(self.log_dir, name + ".stdout")
        self.stderr_path = os.path.join(self.log_dir, name + ".stderr")
        self._stdout = open(self.stdout_path, "w")
        self._stderr = open(self.stderr_path, "w")
        # Line-buffered stdout, so a test can wait for an INFO line in the file.
        env = dict(os.environ, ROSCONSOLE_STDOUT_LINE_BUFFERED="1")
        self.process = subprocess.Popen(command, stdout=self._stdout, stderr=self._stderr,
                                        stdin=subprocess.DEVNULL, env=env)
        self.pid = self.process.pid

    def alive(self):
        return self.process.poll() is None

    def wait(self, timeout):
        try:
            return self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, timeout=10.0):
        if self.alive():
            self.process.send_signal(signal.SIGINT)
            if self.wait(timeout) is None:
                self.process.terminate()
                if self.wait(5.0) is None:
                    self.process.kill()
                    self.process.wait()
        self._stdout.close()
        self._stderr.close()
        return self.process.returncode

    def stderr(self):
        if not self._stderr.closed:
            self._stderr.flush()
        with open(self.stderr_path) as f:
            return f.read()

    def stdout(self):
        if not self._stdout.closed:
            self._stdout.flush()
        with open(self.stdout_path) as f:
            return f.read()


class SimNodeTestCase(unittest.TestCase):
    """A rostest of one tag_amcl_node (cls.node, a NodeProcess) driven by a SimRobot
    (cls.sim), with its logs in cls.tmp (kept when the node did not exit cleanly
    or a test failed: the node's own output says why)."""

    failed = False

    def run(self, result=None):
        problems = (lambda r: len(r.failures) + len(r.errors)) if result is not None else None
        before = problems(result) if problems else 0
        outcome = super().run(result)
        if problems and problems(result) > before:
            type(self).failed = True
        return outcome

    @classmethod
    def tearDownClass(cls):
        cls.sim.stop()
        code = cls.node.stop()
        if code == 0 and not cls.failed:
            shutil.rmtree(cls.tmp, ignore_errors=True)
            print("tag_amcl_node exit code 0")
        else:
            print("tag_amcl_node exit code %s%s; logs kept in %s"
                  % (code, ", a test failed" if cls.failed else "", cls.tmp))

    def assert_alive(self):
        self.assertTrue(self.node.alive(), "tag_amcl_node died: %s" % self.node.stderr()[-2000:])


def wait_for_subscriber(node_name, topic, timeout=20.0):
    """True once `node_name` is registered as a subscriber of `topic` with the master."""
    import rosgraph
    master = rosgraph.Master(rospy.get_name())

    def subscribed():
        try:
            _, subscribers, _ = master.getSystemState()
        except Exception:
            return False
        return any(t == topic and ("/" + node_name.lstrip("/")) in nodes for t, nodes in subscribers)

    return wait_until(subscribed, timeout, period=0.05)


# --- simulated bags --------------------------------------------------------------------

SCENARIO_START_TIME = 1000.0  # s, start_time of every scenario in scenarios/


def scenario_copy(name, directory, camera_rate=None, camera_calibration=None):
    """scenarios/NAME.yaml written into `directory` with absolute paths, the camera's rate
    and calibration (a path relative to the package) changed if given; returns its path."""
    source = os.path.join(package_source_dir(), "scenarios", name + ".yaml")
    with open(source) as f:
        scenario = yaml.safe_load(f)
    here = os.path.dirname(source)
    scenario["world"]["map"] = os.path.normpath(os.path.join(here, scenario["world"]["map"]))
    sensors = scenario["sensors"]
    for camera in ("camera", "omnicam"):
        sensors[camera]["calibration"] = os.path.normpath(os.path.join(here, sensors[camera]["calibration"]))
    if camera_rate is not None:
        sensors["camera"]["rate"] = camera_rate
    if camera_calibration is not None:
        sensors["camera"]["calibration"] = os.path.join(package_source_dir(), camera_calibration)
    path = os.path.join(directory, name + ".yaml")
    with open(path, "w") as f:
        yaml.safe_dump(scenario, f)
    return path


def write_sim_bag(scenario, path, camera_rate, duration=None, timeout=300):
    """Writes scenarios/<scenario>.yaml (or the scenario file `scenario` names) as a bag
    (no omnicamera) with tag_amcl_sim_bag."""
    scenario_path = scenario if scenario.endswith(".yaml") else os.path.join(
        package_source_dir(), "scenarios", scenario + ".yaml")
    command = [node_executable("tag_amcl_sim_bag"), "--scenario", scenario_path,
               "--output", path, "--camera-rate", str(camera_rate), "--no-omnicam"]
    if duration is not None:
        command += ["--duration", str(duration)]
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, timeout=timeout)


def temp_dir_with_sim_bag(prefix, scenario, camera_rate, duration=None):
    """A new temporary directory (`prefix`) holding write_sim_bag's bag of
    scenarios/<scenario>.yaml as <scenario>.bag: (directory, bag path)."""
    directory = tempfile.mkdtemp(prefix=prefix)
    bag = os.path.join(directory, scenario + ".bag")
    write_sim_bag(scenario, bag, camera_rate, duration=duration)
    return directory, bag


def subscriber_count(topic, caller="/rostest_support"):
    import rosgraph
    _, subscribers, _ = rosgraph.Master(caller).getSystemState()
    for name, nodes in subscribers:
        if name == topic:
            return len(nodes)
    return 0


# What the localizers and the tests listen to in a simulated bag (its /odom
# has no subscriber in these tests and is left out).
SIM_BAG_TOPICS = ("/scan", "/tf", "/tf_static", "/camera/image_raw", "/camera/camera_info",
                  "/ground_truth")


def play_bag(path, rate=1.0, timeout=600, topics=SIM_BAG_TOPICS):
    """rosbag play --clock of `topics` of the bag; raises on failure.

    --wait-for-subscribers holds each topic until something subscribes to it,
    so its first messages are not published before the subscribers have
    connected (on a loaded machine that takes longer than rosbag's 0.2 s)."""
    play = subprocess.run(["rosbag", "play", "--clock", "-q", "--wait-for-subscribers", "-r", str(rate),
                           path, "--topics"] + list(topics),
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=timeout)
    if play.returncode != 0:
        raise RuntimeError("rosbag play failed: " + play.stderr.decode())


def truth_at(truth_log, stamp):
    """(x, y, yaw) of the ground-truth message with exactly this stamp, or None."""
    key = stamp_key(stamp)
    for msg in truth_log.since(0):
        if stamp_key(msg.header.stamp) == key:
            return (msg.pose.pose.position.x, msg.pose.pose.position.y,
                    yaw_of(msg.pose.pose.orientation))
    return None


def rss_kib(pid):
    """Resident memory of a process (VmRSS, KiB), or None once it is gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return None


def pose_error(pose_msg, truth):
    """(translation m, |yaw| rad) of a PoseWithCovarianceStamped against (x, y, yaw)."""
    p = pose_msg.pose.pose
    return (math.hypot(p.position.x - truth[0], p.position.y - truth[1]),
            abs(angle_diff(yaw_of(p.orientation), truth[2])))


def assert_final_pose(test, pose_log, truth_log, max_xy, max_yaw, log_format="final pose error %.4f m, %.3f deg"):
    """The last pose of pose_log is within max_xy (m) and max_yaw (rad) of the
    ground truth at its stamp; logs the error (m, deg) with log_format."""
    import rospy
    pose = pose_log.last()
    test.assertIsNotNone(pose)
    truth = truth_at(truth_log, pose.header.stamp)
    test.assertIsNotNone(truth, "no ground truth at the last pose's stamp")
    xy, yaw = pose_error(pose, truth)
    rospy.loginfo(log_format, xy, math.degrees(yaw))
    test.assertLessEqual(xy, max_xy)
    test.assertLessEqual(yaw, max_yaw)
