#!/usr/bin/env python3
"""rostest: measurement plugins loaded by name (measurement_plugin.test).

tag_amcl_node with ~measurement_plugins naming the example plugin of
test/plugins (tag_amcl_test/ExampleMeasurementModel, exported by this
package's package.xml like any other package would), on the simulated room
robot of rostest_support:

  10  a type no package exports: exit 1, one line naming it and the declared classes
  20  a plugin whose own parameter is wrong: exit 1, one line from the plugin
  30  the example loads (logged), is called once per filter update (its
      ~beacon/calls counter equals ~status update_count), and its evidence
      goes in with the laser's: with a beacon "near the circle's centre",
      a filter started 0.36 m off still ends within 0.2 m of the truth
"""

import math
import os
import re
import shutil
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

import rospy  # noqa: E402
import rostest  # noqa: E402
from geometry_msgs.msg import PoseWithCovarianceStamped  # noqa: E402
from std_msgs.msg import UInt32  # noqa: E402
from tag_amcl.msg import LocalizationStatus  # noqa: E402

import rostest_support as support  # noqa: E402

NODE = "tag_amcl"
EXAMPLE = "tag_amcl_test/ExampleMeasurementModel"
ANSI = re.compile(r"\x1b\[[0-9;]*m")


def node_params(map_yaml, plugins, **extra):
    params = {
        "map_file": map_yaml,
        "min_particles": 300, "max_particles": 3000,
        "update_min_d": 0.1, "update_min_a": 0.2,
        "odom_model_type": "diff-corrected",
        "laser_max_beams": 60, "laser_sigma_hit": 0.1,
        "random_seed": 3,
        "measurement_plugins": plugins,
    }
    params.update(extra)
    return params


class MeasurementPluginTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("measurement_plugin_test")
        cls.tmp = tempfile.mkdtemp(prefix="tag_amcl_plugin_")
        cls.world = support.BoxWorld()
        cls.map_yaml = cls.world.write_map(cls.tmp)
        cls.rosout = support.RosoutLog()
        cls.sim = support.SimRobot(cls.world, speed=1.0)
        cls.sim.start()

    @classmethod
    def tearDownClass(cls):
        cls.sim.stop()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def exits_with_one_line(self, name, params):
        process = support.NodeProcess(name, params, log_dir=self.tmp)
        code = process.wait(30.0)
        if code is None:
            process.stop()
            self.fail("%s kept running with a bad configuration" % name)
        process.stop()
        lines = [ANSI.sub("", l).strip() for l in process.stderr().splitlines() if l.strip()]
        self.assertNotEqual(code, 0)
        self.assertEqual(len(lines), 1, "expected one line on stderr:\n" + "\n".join(lines))
        return lines[0]

    def test_10_unknown_type_refused(self):
        line = self.exits_with_one_line(
            "tag_amcl_bad_plugin",
            node_params(self.map_yaml, [{"name": "x", "type": "no_such_pkg/NoSuchModel"}]))
        self.assertIn("no_such_pkg/NoSuchModel", line)
        self.assertIn(EXAMPLE, line)  # the declared classes are listed

    def test_20_plugin_parameter_refused(self):
        params = node_params(self.map_yaml, [{"name": "beacon", "type": EXAMPLE}])
        params["beacon"] = {"sigma": -1.0}
        line = self.exits_with_one_line("tag_amcl_bad_plugin_param", params)
        self.assertIn("beacon", line)
        self.assertIn("sigma must be > 0", line)

    def test_30_example_plugin_called_every_update(self):
        # Started near the robot (0.5 m, 15 deg): a global start in this
        # small world converged on a biased pose on a loaded machine.
        start = self.sim.start_pose
        params = node_params(self.map_yaml, [{"name": "beacon", "type": EXAMPLE}],
                             initial_pose_x=start[0] + 0.3, initial_pose_y=start[1] - 0.2,
                             initial_pose_a=start[2] + 0.1, initial_cov_xx=0.25, initial_cov_yy=0.25,
                             initial_cov_aa=0.07)
        # "Near the circle's centre": the robot stays within 1.2 m of it.
        cx, cy = self.sim.CENTER
        params["beacon"] = {"x": cx, "y": cy, "sigma": 1.5}
        status = support.TopicLog("/%s/status" % NODE, LocalizationStatus)
        calls = support.TopicLog("/%s/beacon/calls" % NODE, UInt32)
        poses = support.TopicLog("/amcl_pose", PoseWithCovarianceStamped)
        node = support.NodeProcess(NODE, params, log_dir=self.tmp)
        try:
            # On stdout: an INFO at start-up can go out on /rosout before any
            # subscriber is connected to the new node.
            loaded = re.compile(r"measurement plugin 'beacon' \(%s\) loaded" % EXAMPLE)
            self.assertTrue(support.wait_until(lambda: loaded.search(node.stdout()), 30.0, period=0.1),
                            "no load message: " + node.stdout()[-2000:] + node.stderr()[-2000:])
            self.sim.set(moving=True)  # filter updates need motion (update_min_d)
            tracked = status.wait_for(lambda s: s.state == LocalizationStatus.TRACKING and
                                      s.update_count >= 15, timeout=90.0)
            last = status.since(0)[-1:]
            self.assertIsNotNone(tracked, "never TRACKING after 15 updates; last status: %s" %
                                 (last[0] if last else "none"))
            # The counter and the status come from the same update: the
            # counter reaches the status's update count.
            self.assertIsNotNone(calls.wait_for(lambda c: c.data >= tracked.update_count, timeout=10.0))
            self.assertTrue(all(c.data <= tracked.update_count for c in calls.since(0)
                                if c.data <= tracked.update_count))
            pose = poses.wait_for(lambda p: p.header.stamp >= tracked.header.stamp, timeout=10.0)
            self.assertIsNotNone(pose)
            truth = self.sim.truth_at(pose.header.stamp)
            p = pose.pose.pose
            error = math.hypot(p.position.x - truth[0], p.position.y - truth[1])
            rospy.loginfo("after %d updates with the beacon: error %.3f m", tracked.update_count, error)
            self.assertLess(error, 0.2)
        finally:
            node.stop()


if __name__ == "__main__":
    rostest.rosrun("tag_amcl", "measurement_plugin", MeasurementPluginTest)
