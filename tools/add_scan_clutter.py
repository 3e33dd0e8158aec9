#!/usr/bin/env python3
"""Adds synthetic clutter to the laser scans of a bag: people and boxes the
map does not hold, as a laser sees them (issue 12, item 5).

Every scan keeps a set of objects in the laser frame, each a disc of 0.3-0.6 m
at some bearing and distance in front of what the laser measured there; a
beam through an object ends on its near surface. Objects live for a few
seconds (a person walking past, a box parked) and drift in bearing; new ones
appear until the share of shortened beams reaches --fraction. Every other
message is copied unchanged, so the bag plays exactly as before.

    add_scan_clutter.py IN.bag OUT.bag --fraction 0.3 [--seed 0] [--scan-topic /scan]

Prints the share of beams shortened (mean over scans). Deterministic for a
seed. Exit 2 on bad input.
"""

import argparse
import math
import os
import random
import sys

TOOLS = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, TOOLS)

from tag_amcl_tools import InputFileError  # noqa: E402
from tag_amcl_tools.bag_rewrite import rewrite_bag  # noqa: E402

MIN_WIDTH, MAX_WIDTH = 0.3, 0.6   # m, a person to a pallet
MIN_RANGE = 0.4                   # m, nearest an object stands to the laser
LIFETIME = (1.0, 6.0)             # s, how long an object stays
DRIFT = 0.3                       # rad/s, how fast its bearing changes at most


class ClutterObject:
    def __init__(self, rng, bearing, range_, now):
        self.bearing = bearing
        self.range = range_
        self.radius = 0.5 * rng.uniform(MIN_WIDTH, MAX_WIDTH)
        self.expires = now + rng.uniform(*LIFETIME)
        self.drift = rng.uniform(-DRIFT, DRIFT)

    def hit(self, angle):
        """Range at which a beam at `angle` meets the disc, or None."""
        off = self.range * math.sin(angle - self.bearing)
        if abs(off) >= self.radius or math.cos(angle - self.bearing) <= 0.0:
            return None
        along = self.range * math.cos(angle - self.bearing)
        return along - math.sqrt(self.radius * self.radius - off * off)


class ScanCluttering:
    """Stateful: objects persist from scan to scan."""

    def __init__(self, fraction, seed):
        if not 0.0 <= fraction < 1.0:
            raise InputFileError(f"--fraction {fraction} must be in [0, 1)")
        self.fraction = fraction
        self.rng = random.Random(seed)
        self.objects = []
        self.last_stamp = None

    def apply(self, ranges, angle_min, angle_increment, range_min, range_max, stamp):
        """Returns (new ranges, number of beams shortened)."""
        dt = 0.0 if self.last_stamp is None else max(0.0, min(1.0, stamp - self.last_stamp))
        self.last_stamp = stamp
        self.objects = [o for o in self.objects if o.expires > stamp]
        for o in self.objects:
            o.bearing += o.drift * dt
        n = len(ranges)
        valid = [i for i, r in enumerate(ranges)
                 if math.isfinite(r) and range_min <= r < range_max and r > MIN_RANGE + 0.3]
        out = list(ranges)
        hit = [False] * n
        for o in self.objects:
            self._occlude(o, out, hit, angle_min, angle_increment)
        tries = 0
        while valid and sum(hit) < self.fraction * n and tries < 50:
            tries += 1
            i = self.rng.choice(valid)
            bearing = angle_min + i * angle_increment
            # In front of the measured surface, with room for the disc.
            o = ClutterObject(self.rng, bearing, self.rng.uniform(MIN_RANGE, ranges[i] - 0.3), stamp)
            self.objects.append(o)
            self._occlude(o, out, hit, angle_min, angle_increment)
        return out, sum(hit)

    @staticmethod
    def _occlude(obj, ranges, hit, angle_min, angle_increment):
        """Shortens the beams `obj` stops, only over its angular extent."""
        if obj.range <= obj.radius or angle_increment <= 0.0:
            return
        half = math.asin(obj.radius / obj.range)
        first = max(0, int(math.floor((obj.bearing - half - angle_min) / angle_increment)))
        last = min(len(ranges) - 1, int(math.ceil((obj.bearing + half - angle_min) / angle_increment)))
        for i in range(first, last + 1):
            h = obj.hit(angle_min + i * angle_increment)
            r = ranges[i]
            if h is not None and h > 0.0 and (not math.isfinite(r) or h < r):
                ranges[i] = h
                hit[i] = True


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("input")
    parser.add_argument("output")
    parser.add_argument("--fraction", type=float, required=True,
                        help="share of each scan's beams to shorten, in [0, 1)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--scan-topic", default="/scan")
    args = parser.parse_args(argv)
    try:
        clutter = ScanCluttering(args.fraction, args.seed)
        counts = {"scans": 0, "share": 0.0}

        def change(topic, msg):
            if topic != args.scan_topic:
                return
            ranges, shortened = clutter.apply(list(msg.ranges), msg.angle_min, msg.angle_increment,
                                              msg.range_min, msg.range_max, msg.header.stamp.to_sec())
            msg.ranges = ranges
            counts["scans"] += 1
            counts["share"] += shortened / max(1, len(ranges))
        rewrite_bag(args.input, args.output, change)
        scans, total_share = counts["scans"], counts["share"]
        if scans == 0:
            raise InputFileError(f"{args.input}: no messages on {args.scan_topic}")
        print(f"{scans} scans, {100.0 * total_share / scans:.1f} % of the beams shortened on average "
              f"-> {args.output}")
        return 0
    except InputFileError as e:
        print(f"add_scan_clutter: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
