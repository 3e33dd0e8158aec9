#!/usr/bin/env python3
"""rostest: rviz opens config/rviz/tag_amcl.rviz on the live demo with every
display and the Localization panel working.

Against demo.launch started by rviz_screenshot.test (factory world, rate 0.5,
rviz:=false) the test node starts Xvfb on a free display (:97 and up) and rviz
with the config on it (software GL), as child processes stopped by their PID.
It waits, bounded in wall time, until rviz has subscribed to every topic the
config shows and tag_amcl_node reports TRACKING just after a tag seed (so the
camera image shows tags), then takes screenshots (ImageMagick `import`) until
the picture shows what it must or the time is up. The last screenshot is kept
in the test results directory (path printed).

  10  the panel class is exported: `rospack plugins --attrib=plugin rviz`
      lists tag_amcl's rviz_plugins.xml and it declares
      tag_amcl/LocalizationPanel
  20  rviz subscribes to every topic of the config; /tag_amcl/status is only
      read by the panel, so this also shows the panel was loaded and started
  30  rviz's stdout/stderr hold no plugin or display loading failure and no
      [ERROR] message except the one known software-GL shader message
  40  the screenshot is a picture of the system: not blank, the scan drawn
      (its flat colour), the scan-fit cloud in its fitting colour (yellow-
      green: the endpoints at the estimate lie on the map's walls), the particles
      (their colour), the map's free space, and the panel's state label in
      the TRACKING colour
  50  a click (XTest) on the panel's "Re-seed from tags" button makes
      tag_amcl_node serve ~reseed_from_tags, the panel shows the service's
      reply (green text below the buttons; red would be a failure), and rviz
      still shows the system
"""

import ctypes
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
import unittest
import xml.etree.ElementTree as ElementTree

import numpy as np
import rosgraph
import rospkg
import rospy
import rostest
from rosgraph_msgs.msg import Log
from tag_amcl.msg import LocalizationStatus

from rostest_support import RosoutLog, TopicLog, package_source_dir, wait_until

PKG = "tag_amcl"
PANEL_CLASS = "tag_amcl/LocalizationPanel"
RVIZ_NODE = "rviz_under_test"  # not the test node's name (rostest names it rviz_screenshot)
SCREEN = (1280, 800)
FIRST_DISPLAY = 97

# Every topic of config/rviz/tag_amcl.rviz (/tag_amcl/status: the panel's).
CONFIG_TOPICS = ["/map", "/particlecloud", "/amcl_pose", "/scan", "/tag_amcl/scan_fit",
                 "/tag_amcl/landmarks/lines", "/tag_amcl/landmarks/points", "/tag_seed",
                 "/tag_localizer/markers", "/tag_localizer/image_detections",
                 "/tag_amcl/status", "/tf"]

# Colours the config draws with (flat, unlit: rendered exactly).
LASER_RGB = (0, 190, 240)
PARTICLE_RGB = (255, 40, 40)
FREE_SPACE_RGB = (214, 214, 214)   # map free cells, alpha 0.8 over the background
TRACKING_RGB = (0x2e, 0x7d, 0x32)  # the panel's state label while TRACKING
COLOUR_TOLERANCE = 12

# Where the window state of the config puts the panel's "Re-seed from tags"
# button on a SCREEN-sized display (rviz's window at 0, 0, 1280 x 800).
RESEED_BUTTON = (298, 521)
REPLY_ROWS = (RESEED_BUTTON[1] + 12, RESEED_BUTTON[1] + 45)  # the reply label, below the buttons
REPLY_COLUMNS = (0, 400)
FAILURE_RGB = (0xc6, 0x28, 0x28)  # the panel's colour for a failed call
RESEED_LOG = r"the next tag seed replaces the particle set"

# Wall-time bounds (the whole test runs in about 40 s on 2 busy cores).
X_START_TIMEOUT = 10.0
RVIZ_SUBSCRIBE_TIMEOUT = 30.0
TRACKING_TIMEOUT = 60.0
PICTURE_TIMEOUT = 15.0
SERVICE_TIMEOUT = 10.0
MIN_REPLY_PIXELS = 100  # of the reply's colour: a line of text
FRESH_SEED_AGE = 0.5  # s (simulated): the camera still shows the tags of the seed

LOADING_FAILURE = re.compile(r"Failed to load|failed to load|PluginlibFactory|could not be loaded|"
                             r"FailedPanel|FailedDisplay|does not exist|Could not find library")
ANSI_ESCAPE = re.compile(r"\x1b\[[0-9;]*m")
LOG_RECORD = re.compile(r"^\[ *(DEBUG|INFO|WARN|ERROR|FATAL)\] ", re.MULTILINE)


def known_harmless_error(text):
    """Mesa's software renderer refuses to link the shader rviz's Map display
    uses for its palette ("active samplers with a different type refer to the
    same texture image unit"); rviz logs it and draws the map with its
    fall-back material, as the screenshot shows."""
    return "indexed_8bit_image" in text and "GLSL link result" in text


def log_records(text):
    """rosconsole messages of a log as (level, text), multi-line messages kept whole."""
    text = ANSI_ESCAPE.sub("", text)
    starts = [m.start() for m in LOG_RECORD.finditer(text)]
    records = []
    for begin, end in zip(starts, starts[1:] + [len(text)]):
        record = text[begin:end].strip()
        records.append((LOG_RECORD.match(record).group(1), record))
    return records


def read_screenshot(path):
    """(height, width, 3) int array of a PNG, through ImageMagick (binary PPM)."""
    ppm = subprocess.run(["convert", path, "-depth", "8", "ppm:-"], check=True,
                         stdout=subprocess.PIPE).stdout
    magic, size, maxval, pixels = ppm.split(b"\n", 3)
    if magic != b"P6" or maxval != b"255":
        raise RuntimeError("unexpected PPM header from convert: %r" % ppm[:20])
    width, height = map(int, size.split())
    return np.frombuffer(pixels[:width * height * 3], dtype=np.uint8).reshape(height, width, 3).astype(int)


def pixels_near(image, rgb, tolerance=COLOUR_TOLERANCE):
    return int((np.abs(image - np.array(rgb)).max(axis=2) <= tolerance).sum())


def fitting_pixels(image):
    """Pixels of the scan-fit cloud's colour scale near its fitting end (180, 255, 0):
    no other display, marker or the detection image draws with it."""
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return int(((r > 140) & (r < 220) & (g > 225) & (b < 60)).sum())


def picture_problems(image):
    """What the screenshot lacks, as readable lines (empty: it shows the system)."""
    problems = []
    if image.std() < 20.0:
        problems.append("blank: pixel standard deviation %.1f" % image.std())
    counts = {
        "laser scan": (pixels_near(image, LASER_RGB), 200),
        # A converged set (a few cm) hides under the pose arrows: a few pixels suffice.
        "particles": (pixels_near(image, PARTICLE_RGB), 5),
        "map free space": (pixels_near(image, FREE_SPACE_RGB, 6), image.shape[0] * image.shape[1] // 20),
        "panel state TRACKING": (pixels_near(image, TRACKING_RGB), 100),
        # ~scan_fit coloured by distance to the map: yellow-green where the endpoints fit.
        "scan-fit cloud (fitting endpoints)": (fitting_pixels(image), 200),
    }
    for what, (count, minimum) in counts.items():
        if count < minimum:
            problems.append("%s: %d pixels of its colour, expected at least %d" % (what, count, minimum))
    return problems


def reply_pixels(image):
    """(success, failure) coloured pixels of the panel's reply label."""
    label = image[REPLY_ROWS[0]:REPLY_ROWS[1], REPLY_COLUMNS[0]:REPLY_COLUMNS[1]]
    return pixels_near(label, TRACKING_RGB), pixels_near(label, FAILURE_RGB)


def free_display():
    """Numbers from FIRST_DISPLAY on whose X lock file and socket are absent."""
    for n in range(FIRST_DISPLAY, FIRST_DISPLAY + 60):
        if not os.path.exists("/tmp/.X%d-lock" % n) and not os.path.exists("/tmp/.X11-unix/X%d" % n):
            yield n


def x_server_answers(display):
    return subprocess.run(["xdpyinfo", "-display", display], stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode == 0


def click(display, x, y):
    """A left click at (x, y) through the XTest extension (libXtst comes with x11-utils)."""
    x11 = ctypes.cdll.LoadLibrary("libX11.so.6")
    xtst = ctypes.cdll.LoadLibrary("libXtst.so.6")
    x11.XOpenDisplay.restype = ctypes.c_void_p
    connection = x11.XOpenDisplay(display.encode())
    if not connection:
        raise RuntimeError("cannot open X display " + display)
    connection = ctypes.c_void_p(connection)
    try:
        xtst.XTestFakeMotionEvent(connection, -1, x, y, 0)
        x11.XSync(connection, 0)
        # Qt picks the widget under the pointer from the motion event: let it
        # arrive before the press, or the press lands on the old hover widget.
        time.sleep(0.2)
        xtst.XTestFakeButtonEvent(connection, 1, 1, 0)
        xtst.XTestFakeButtonEvent(connection, 1, 0, 0)
        x11.XSync(connection, 0)
    finally:
        x11.XCloseDisplay(connection)


def stop_process(process, first_signal=signal.SIGINT, timeout=5.0):
    if process is None or process.poll() is not None:
        return
    process.send_signal(first_signal)
    try:
        process.wait(timeout)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def rviz_subscriptions(master):
    """Topics a node named RVIZ_NODE* subscribes to, per the master."""
    try:
        _, subscribers, _ = master.getSystemState()
    except Exception:
        return set()
    return {topic for topic, nodes in subscribers
            if any(node.lstrip("/").startswith(RVIZ_NODE) for node in nodes)}


class RvizScreenshotTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node("rviz_screenshot_test")
        cls.work_dir = tempfile.mkdtemp(prefix="tag_amcl_rviz_")
        cls.results_dir = os.path.join(rospkg.get_test_results_dir(), PKG)
        os.makedirs(cls.results_dir, exist_ok=True)
        cls.screenshot = os.path.join(cls.results_dir, "rviz_screenshot.png")
        cls.xvfb = cls.rviz = None
        cls.display = None
        cls.setup_error = None
        cls.subscribed = set()
        cls.tracking_status = None
        cls.picture = None
        cls.problems = ["no screenshot taken"]
        cls.rviz_log = ""
        cls.reseed_served = None
        cls.picture_after_click = None
        cls.rviz_alive_after_click = False
        cls.reply = (0, 0)
        try:
            missing = [p for p in ("Xvfb", "rviz", "import", "convert", "xdpyinfo") if shutil.which(p) is None]
            if missing:
                raise RuntimeError("missing programs %s (scripts/install_deps.sh installs them)" % missing)
            cls.status = TopicLog("/tag_amcl/status", LocalizationStatus)
            cls.rosout = RosoutLog()
            cls._start_x()
            cls._start_rviz()
            cls._wait_and_shoot()
            cls._click_reseed()
        except Exception as e:  # reported by every test below
            cls.setup_error = "%s: %s" % (type(e).__name__, e)
        finally:
            cls._stop_all()
            cls.rviz_log = cls._read_rviz_log()
        print("rviz_screenshot: screenshot %s, rviz log in %s" % (cls.screenshot, cls.work_dir))

    @classmethod
    def tearDownClass(cls):
        cls._stop_all()

    # --- the programs under test ---------------------------------------------------

    @classmethod
    def _start_x(cls):
        xvfb_log = cls.xvfb_log = open(os.path.join(cls.work_dir, "xvfb.log"), "w")
        for n in free_display():
            display = ":%d" % n
            process = subprocess.Popen(
                ["Xvfb", display, "-screen", "0", "%dx%dx24" % SCREEN, "-nolisten", "tcp"],
                stdout=xvfb_log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
            # Ready once it answers; exited: someone took the number first.
            if wait_until(lambda: process.poll() is not None or x_server_answers(display),
                          X_START_TIMEOUT, period=0.05) and process.poll() is None:
                cls.xvfb, cls.display = process, display
                return
            stop_process(process, signal.SIGTERM)
        raise RuntimeError("no Xvfb could start on displays :%d and up (see %s)"
                           % (FIRST_DISPLAY, xvfb_log.name))

    @classmethod
    def _start_rviz(cls):
        config = os.path.join(package_source_dir(), "config", "rviz", "tag_amcl.rviz")
        home = os.path.join(cls.work_dir, "home")  # rviz writes ~/.rviz: keep it out of the user's home
        runtime = os.path.join(cls.work_dir, "runtime")
        os.makedirs(home)
        os.makedirs(runtime, mode=0o700)
        env = dict(os.environ, DISPLAY=cls.display, HOME=home, XDG_RUNTIME_DIR=runtime,
                   LIBGL_ALWAYS_SOFTWARE="1")
        env.setdefault("ROS_HOME", os.path.join(os.environ.get("HOME", home), ".ros"))
        cls.rviz_stdout = os.path.join(cls.work_dir, "rviz.stdout")
        cls.rviz_stderr = os.path.join(cls.work_dir, "rviz.stderr")
        with open(cls.rviz_stdout, "w") as out, open(cls.rviz_stderr, "w") as err:
            cls.rviz = subprocess.Popen(["rviz", "-d", config, "__name:=" + RVIZ_NODE], env=env,
                                        stdout=out, stderr=err, stdin=subprocess.DEVNULL)

    @classmethod
    def _wait_and_shoot(cls):
        master = rosgraph.Master(rospy.get_name())
        wanted = set(CONFIG_TOPICS)

        def all_subscribed():
            if cls.rviz.poll() is not None:
                raise RuntimeError("rviz exited with code %d" % cls.rviz.returncode)
            cls.subscribed = rviz_subscriptions(master)
            return wanted <= cls.subscribed

        wait_until(all_subscribed, RVIZ_SUBSCRIBE_TIMEOUT, period=0.1)

        cls.tracking_status = cls.status.wait_for(
            lambda s: s.state == LocalizationStatus.TRACKING and 0.0 <= s.last_seed_age <= FRESH_SEED_AGE,
            timeout=TRACKING_TIMEOUT)
        if cls.tracking_status is None:
            last = cls.status.last()
            raise RuntimeError("tag_amcl never reported TRACKING just after a tag seed within %.0f s "
                               "(last status: %s)" % (TRACKING_TIMEOUT, last.state_name if last else "none"))

        # rviz draws at a few frames per second on software GL: shoot until the
        # picture shows everything (it is kept either way).
        def good_picture():
            if cls.rviz.poll() is not None:
                raise RuntimeError("rviz exited with code %d" % cls.rviz.returncode)
            subprocess.run(["import", "-display", cls.display, "-window", "root", cls.screenshot],
                           check=True, stderr=subprocess.DEVNULL)
            cls.picture = read_screenshot(cls.screenshot)
            cls.problems = picture_problems(cls.picture)
            return not cls.problems

        wait_until(good_picture, PICTURE_TIMEOUT, period=0.3)

    @classmethod
    def _click_reseed(cls):
        start = cls.rosout.count()
        click(cls.display, *RESEED_BUTTON)
        cls.reseed_served = cls.rosout.find(RESEED_LOG, node="/tag_amcl", min_level=Log.INFO,
                                            start=start, timeout=SERVICE_TIMEOUT)
        after = os.path.join(cls.results_dir, "rviz_screenshot_after_reseed.png")

        # The reply, and the system drawn again: right after the re-seed the
        # scan-fit cloud can be one update away from fitting the walls.
        def reply_and_system_shown():
            subprocess.run(["import", "-display", cls.display, "-window", "root", after],
                           check=True, stderr=subprocess.DEVNULL)
            cls.picture_after_click = read_screenshot(after)
            cls.reply = reply_pixels(cls.picture_after_click)
            return max(cls.reply) >= MIN_REPLY_PIXELS and not picture_problems(cls.picture_after_click)

        wait_until(reply_and_system_shown, SERVICE_TIMEOUT, period=0.3)
        cls.rviz_alive_after_click = cls.rviz.poll() is None

    @classmethod
    def _stop_all(cls):
        stop_process(cls.rviz, signal.SIGINT)
        stop_process(cls.xvfb, signal.SIGTERM)
        if getattr(cls, "xvfb_log", None) is not None:
            cls.xvfb_log.close()

    @classmethod
    def _read_rviz_log(cls):
        text = ""
        for path in (getattr(cls, "rviz_stdout", None), getattr(cls, "rviz_stderr", None)):
            if path and os.path.exists(path):
                with open(path, errors="replace") as f:
                    text += f.read()
        return text

    def setUp(self):
        self.assertIsNone(self.setup_error, self.setup_error)

    # --- tests -------------------------------------------------------------------------

    def test_10_panel_class_exported(self):
        listing = subprocess.run(["rospack", "plugins", "--attrib=plugin", "rviz"],
                                 stdout=subprocess.PIPE, universal_newlines=True).stdout
        files = [line.split(None, 1)[1] for line in listing.splitlines() if line.startswith(PKG + " ")]
        self.assertEqual(len(files), 1, "rospack does not list tag_amcl's rviz plugin file:\n" + listing)
        classes = [c.get("name") for c in ElementTree.parse(files[0]).getroot().iter("class")]
        self.assertIn(PANEL_CLASS, classes, "%s declares %s" % (files[0], classes))

    def test_20_rviz_subscribes_to_every_topic_of_the_config(self):
        missing = sorted(set(CONFIG_TOPICS) - self.subscribed)
        self.assertEqual(missing, [], "rviz never subscribed to %s (it did to %s)"
                         % (missing, sorted(self.subscribed)))

    def test_30_rviz_log_has_no_loading_errors(self):
        self.assertTrue(self.rviz_log, "rviz wrote nothing (not started?)")
        failures = [line for line in self.rviz_log.splitlines() if LOADING_FAILURE.search(line)]
        self.assertEqual(failures, [], "rviz reports loading failures:\n" + "\n".join(failures))
        errors = [text for level, text in log_records(self.rviz_log)
                  if level in ("ERROR", "FATAL") and not known_harmless_error(text)]
        self.assertEqual(errors, [], "rviz logged errors:\n" + "\n".join(errors))

    def test_40_screenshot_shows_the_system(self):
        self.assertIsNotNone(self.picture, "no screenshot")
        self.assertEqual(self.picture.shape[:2], (SCREEN[1], SCREEN[0]))
        self.assertEqual(self.problems, [], "screenshot %s: %s" % (self.screenshot, "; ".join(self.problems)))

    def test_50_reseed_button_calls_the_service(self):
        self.assertIsNotNone(self.reseed_served,
                             "no '%s' from /tag_amcl within %.0f s of a click at %s (the 'Re-seed from "
                             "tags' button of the panel)" % (RESEED_LOG, SERVICE_TIMEOUT, RESEED_BUTTON))
        success, failure = self.reply
        self.assertGreaterEqual(success, MIN_REPLY_PIXELS,
                                "the panel shows no successful reply below its buttons (%d pixels of the "
                                "success colour, %d of the failure colour): see %s"
                                % (success, failure, self.screenshot.replace(".png", "_after_reseed.png")))
        self.assertTrue(self.rviz_alive_after_click, "rviz exited after the click")
        self.assertEqual(picture_problems(self.picture_after_click), [],
                         "after the click rviz no longer shows the system")


if __name__ == "__main__":
    rostest.rosrun(PKG, "rviz_screenshot", RvizScreenshotTest)
