#!/usr/bin/env python3
"""Adds a systematic error to the odometry of a bag: the wheel odometry of a
robot with a wrong wheel radius and a heading bias (issue 12: a filter whose
alphas are set too small drifts away with it).

Every odometry increment between two consecutive odom -> base_link poses
(tf, and /odom when present) is rescaled and turned:

    d' = (scale * dx, scale * dy, dyaw * rotation_scale + yaw_per_m * |d|)

and the corrupted poses are integrated from the first one. Everything else
is copied unchanged.

    corrupt_odometry.py IN.bag OUT.bag [--scale 1.05] [--rotation-scale 1.0]
        [--yaw-per-m 0.02] [--odom-frame odom] [--base-frame base_link]

Exit 2 on bad input.
"""

import argparse
import math
import os
import sys

TOOLS = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, TOOLS)

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.bag_rewrite import rewrite_bag  # noqa: E402


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class OdometryCorruption:
    """Maps each true odometry pose (x, y, yaw) to the corrupted one, in order."""

    def __init__(self, scale, rotation_scale, yaw_per_m):
        if not (scale > 0.0 and rotation_scale > 0.0 and math.isfinite(yaw_per_m)):
            raise InputFileError("--scale and --rotation-scale must be > 0, --yaw-per-m finite")
        self.scale, self.rotation_scale, self.yaw_per_m = scale, rotation_scale, yaw_per_m
        self.last_true = None
        self.last_out = None

    def apply(self, x, y, yaw):
        if self.last_true is None:
            self.last_true = self.last_out = (x, y, yaw)
            return self.last_out
        px, py, pyaw = self.last_true
        c, s = math.cos(pyaw), math.sin(pyaw)
        dx, dy = c * (x - px) + s * (y - py), -s * (x - px) + c * (y - py)
        dyaw = math.atan2(math.sin(yaw - pyaw), math.cos(yaw - pyaw))
        d = math.hypot(dx, dy)
        dx, dy = self.scale * dx, self.scale * dy
        dyaw = self.rotation_scale * dyaw + self.yaw_per_m * d
        ox, oy, oyaw = self.last_out
        c, s = math.cos(oyaw), math.sin(oyaw)
        out = (ox + c * dx - s * dy, oy + s * dx + c * dy, math.atan2(math.sin(oyaw + dyaw), math.cos(oyaw + dyaw)))
        self.last_true, self.last_out = (x, y, yaw), out
        return out


def set_pose(translation, rotation, pose):
    translation.x, translation.y = pose[0], pose[1]
    rotation.x = rotation.y = 0.0
    rotation.z, rotation.w = math.sin(0.5 * pose[2]), math.cos(0.5 * pose[2])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--scale", type=float, default=1.05, help="translation scale of every increment")
    ap.add_argument("--rotation-scale", type=float, default=1.0, help="rotation scale of every increment")
    ap.add_argument("--yaw-per-m", type=float, default=0.02, help="rad of heading bias per metre driven")
    ap.add_argument("--odom-frame", default="odom")
    ap.add_argument("--base-frame", default="base_link")
    args = ap.parse_args(argv)
    try:
        tf_corruption = OdometryCorruption(args.scale, args.rotation_scale, args.yaw_per_m)
        odom_corruption = OdometryCorruption(args.scale, args.rotation_scale, args.yaw_per_m)
        counts = {"changed": 0}

        def change(topic, msg):
            if topic == "/tf":
                for tr in msg.transforms:
                    if (tr.header.frame_id.lstrip("/") == args.odom_frame and
                            tr.child_frame_id.lstrip("/") == args.base_frame):
                        r = tr.transform
                        set_pose(r.translation, r.rotation,
                                 tf_corruption.apply(r.translation.x, r.translation.y, yaw_of(r.rotation)))
                        counts["changed"] += 1
            elif topic == "/odom":
                p = msg.pose.pose
                set_pose(p.position, p.orientation,
                         odom_corruption.apply(p.position.x, p.position.y, yaw_of(p.orientation)))
        rewrite_bag(args.input, args.output, change)
        changed = counts["changed"]
        if changed == 0:
            raise InputFileError(f"{args.input}: no {args.odom_frame} -> {args.base_frame} transform on /tf")
        print(f"{changed} odometry poses corrupted (scale {args.scale}, rotation scale {args.rotation_scale}, "
              f"{args.yaw_per_m} rad/m) -> {args.output}")
        return 0
    except InputFileError as e:
        print(f"corrupt_odometry: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
