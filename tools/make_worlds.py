#!/usr/bin/env python3
"""Generates the simulator's worlds: maps/<name>.{pgm,yaml} and scenarios/<name>.yaml.

One definition per world (obstacles, stations, paints, path, sensors) is
rasterised into the map_server map AND written into the scenario, so the
machines the laser sees, the machines the localizer's map has and the
machines the cameras draw are the same rectangles. Every rectangle lies on
cell boundaries (multiples of the resolution from the map origin), so the
ray caster's exact distances are the rectangles' distances.

Usage:  tools/make_worlds.py            (writes into the repository)
        tools/make_worlds.py --check    (exits 1 if a file would change)
        tools/make_worlds.py --plot DIR (also writes top-view PNGs of each world)
"""

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools.paths import ROOT  # noqa: E402
from tag_amcl_tools.plots import pyplot, save_figure  # noqa: E402

RES = 0.05

FREE, OCCUPIED, UNKNOWN = 254, 0, 205


def deg(a):
    return "%gdeg" % a


class World:
    def __init__(self, name, description, origin, size, wall_height):
        self.name = name
        self.description = description
        self.origin = origin      # (x, y) of the lower-left cell corner
        self.size = size          # (w, h) in m
        self.wall_height = wall_height
        self.solids = []          # (x0, y0, x1, y1): occupied in the map
        self.free = []            # (x0, y0, x1, y1): free in the map (the inside)
        self.regions = []         # dicts written to world.regions
        self.stations = []        # dicts written to world.stations
        self.tags = []            # dicts written to world.tags
        self.extra = {}

    def room(self, x0, y0, x1, y1, thickness):
        """A room: free inside, walls of `thickness` outside its rectangle."""
        self.free.append((x0, y0, x1, y1))
        t = thickness
        self.solids += [(x0 - t, y0 - t, x1 + t, y0), (x0 - t, y1, x1 + t, y1 + t),
                        (x0 - t, y0, x0, y1), (x1, y0, x1 + t, y1)]

    def solid(self, x0, y0, x1, y1, name=None, height=None, color=None, paint_height=None):
        self.solids.append((x0, y0, x1, y1))
        if name is not None:
            region = {"name": name, "x": [x0, x1], "y": [y0, y1]}
            if height is not None:
                region["height"] = height
            if color is not None:
                region["color"] = color
            if paint_height is not None:
                region["paint_height"] = paint_height
            self.regions.append(region)

    def paint(self, name, x0, y0, x1, y1, color, paint_height=None):
        region = {"name": name, "x": [x0, x1], "y": [y0, y1], "color": color}
        if paint_height is not None:
            region["paint_height"] = paint_height
        self.regions.append(region)

    def station(self, name, cx, cy, length, depth, front_yaw_deg, ids, height=1.2,
                color=(90, 110, 140), tag_size=0.16, spacing=0.6, center_height=0.45):
        a = math.radians(front_yaw_deg)
        c, s = abs(round(math.cos(a))), abs(round(math.sin(a)))
        hx = (depth * c + length * s) / 2.0
        hy = (depth * s + length * c) / 2.0
        self.solids.append((cx - hx, cy - hy, cx + hx, cy + hy))
        self.stations.append({"name": name, "center": [cx, cy], "size": [length, depth],
                              "front_yaw": deg(front_yaw_deg), "height": height, "color": list(color),
                              "tags": {"ids": list(ids), "family": "tag36h11", "size": tag_size,
                                       "spacing": spacing, "center_height": center_height}})

    # Map --------------------------------------------------------------------------
    def grid(self):
        w = int(round(self.size[0] / RES))
        h = int(round(self.size[1] / RES))
        xs = self.origin[0] + (np.arange(w) + 0.5) * RES
        ys = self.origin[1] + (np.arange(h) + 0.5) * RES
        gx, gy = np.meshgrid(xs, ys)
        image = np.full(gx.shape, UNKNOWN, dtype=np.uint8)
        for x0, y0, x1, y1 in self.free:
            image[(gx > x0) & (gx < x1) & (gy > y0) & (gy < y1)] = FREE
        for x0, y0, x1, y1 in self.solids:
            image[(gx > x0) & (gx < x1) & (gy > y0) & (gy < y1)] = OCCUPIED
        return image[::-1, :]  # PGM rows go top-down

    def check_aligned(self):
        for rect in self.solids + self.free:
            for k, v in enumerate(rect):
                o = self.origin[k % 2]
                cells = (v - o) / RES
                if abs(cells - round(cells)) > 1e-6:
                    raise ValueError("%s: %r is not on a cell boundary" % (self.name, rect))


def fmt(v):
    if isinstance(v, str):
        return '"%s"' % v if v.endswith("deg") else v
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return ("%.4f" % v).rstrip("0").rstrip(".") if v != int(v) else "%.1f" % v
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, fmt(x)) for k, x in v.items()) + "}"
    return str(v)


def map_yaml(world):
    return ("# Generated by tools/make_worlds.py (%s): edit there.\n"
            "image: %s.pgm\nresolution: %.3f\norigin: [%.3f, %.3f, 0.0]\n"
            "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
            % (world.name, world.name, RES, world.origin[0], world.origin[1]))


def scenario_yaml(world, robot, events, sensors, duration, seed=1, name=None, note=None, clutter=None):
    out = []
    out.append("# %s world: %s" % (world.name, world.description[0]))
    for line in world.description[1:]:
        out.append("# %s" % line)
    for line in note or []:
        out.append("# %s" % line)
    out.append("# Generated by tools/make_worlds.py: edit there and rerun it (the map is drawn")
    out.append("# from the same rectangles). Format: docs/simulator.md. Angles in radians or \"..deg\".")
    out.append("name: %s" % (name or world.name))
    out.append("seed: %d" % seed)
    out.append("start_time: 1000.0   # s, ROS time of t = 0")
    out.append("duration: %s        # s" % fmt(float(duration)))
    out.append("world:")
    out.append("  map: ../maps/%s.yaml" % world.name)
    out.append("  wall_height: %s" % fmt(float(world.wall_height)))
    for key, value in world.extra.items():
        out.append("  %s: %s" % (key, fmt(value)))
    if world.regions:
        out.append("  regions:")
        for r in world.regions:
            out.append("    - %s" % fmt(r))
    if world.stations:
        out.append("  stations:   # machines: footprint in the map, a tag pair on the front face")
        for s in world.stations:
            out.append("    - name: %s" % s["name"])
            for key in ("center", "size", "front_yaw", "height", "color"):
                out.append("      %s: %s" % (key, fmt(s[key])))
            out.append("      tags: %s" % fmt(s["tags"]))
    if world.tags:
        out.append("  tags:")
        for t in world.tags:
            out.append("    - %s" % fmt(t))
    out.append("robot:")
    out.extend("  " + line for line in robot)
    if events:
        out.append("events:")
        out.extend("  - %s" % fmt(e) for e in events)
    if clutter:
        out.append("clutter:      # what the map does not hold (docs/simulator.md)")
        for key, value in clutter.items():
            if isinstance(value, list) and value and isinstance(value[0], dict):
                out.append("  %s:" % key)
                out.extend("    - %s" % fmt(v) for v in value)
            else:
                out.append("  %s: %s" % (key, fmt(value)))
    out.append("sensors:")
    out.extend("  " + line for line in sensors)
    return "\n".join(out) + "\n"


def waypoints(points):
    lines = ["waypoints:   # [t (s), x (m), y (m), yaw]"]
    for t, x, y, yaw in points:
        lines.append("  - [%s, %s, %s, %s]" % (fmt(float(t)), fmt(float(x)), fmt(float(y)), fmt(deg(yaw))))
    return lines


def sensors_block(camera=True, camera_rate=30.0, omnicam=True, omnicam_rate=10.0, laser_max_range=None,
                  odometry_error=(1.01, 0.995, 0.002),
                  camera_comment=None, camera_timing=None):
    lines = ["laser:        # SICK S300: 270 deg, 0.5 deg steps (541 beams)",
             "  frame_id: laser",
             "  mount: {xyz: [0.12, 0.0, 0.2], rpy: [0.0, 0.0, 0.0]}",
             "  rate: 12.5",
             "  range_min: 0.05"]
    if laser_max_range is not None:
        lines += ["  range_max: %s   # S300 warning field range at 30 %% reflectivity" % fmt(float(laser_max_range))]
    else:
        lines += ["  range_max: 30.0"]
    lines += ["  range_sigma: 0.01",
              "  range_resolution: 0.01",
              "  clutter_probability: 0.002",
              "  dropout_probability: 0.001",
              "  no_return: inf",
              "odometry:     # Robotino omni drive, wheel slip + a small systematic error",
              "  model: wheel",
              "  rate: 50.0",
              "  wheel_slip_variance: 0.001",
              "  wheel_scale: [1.0, 1.0, 1.0]",
              "  translation_scale: %s" % fmt(odometry_error[0]),
              "  rotation_scale: %s" % fmt(odometry_error[1]),
              "  yaw_drift_rate: %s" % fmt(odometry_error[2]),
              "camera:       # Logitech C920 at 1280x720"]
    if camera_comment:
        lines += ["  # " + camera_comment]
    lines += ["  enabled: %s" % fmt(camera),
              "  calibration: ../config/cameras/c920_1280x720.yaml",
              "  frame_id: camera_link",
              "  optical_frame_id: camera_optical_frame",
              "  mount: {xyz: [0.1, 0.0, 0.45], rpy: [0.0, 0.0, 0.0]}",
              "  rate: %s" % fmt(float(camera_rate)),
              "  time_offset: 0.013",
              "  encoding: mono8",
              "  noise_sigma: 2.0",
              "  tag_supersampling: 8",
              "  edge_samples: 3",
              "  motion_blur: {exposure: 0.0, samples: 4}"]
    if camera_timing:
        lines += ["  latency: %s          # s, exposure -> stamp (usb_cam stamps on arrival)" % fmt(camera_timing[0]),
                  "  latency_jitter: %s   # s, standard deviation" % fmt(camera_timing[1]),
                  "  rolling_shutter: %s  # s, first to last row" % fmt(camera_timing[2])]
    lines += ["omnicam:      # camera under a hyperbolic mirror, looking up",
              "  enabled: %s" % fmt(omnicam),
              "  calibration: ../config/cameras/omnicam.yaml",
              "  frame_id: omnicam_link",
              "  mount: {xyz: [0.0, 0.0, 0.6], rpy: [0.0, 0.0, 0.0]}",
              "  rate: %s" % fmt(float(omnicam_rate)),
              "  time_offset: 0.027",
              "  encoding: mono8",
              "  noise_sigma: 2.0",
              "  edge_samples: 3",
              "ground_truth:",
              "  frame_id: map",
              "  rate: 0.0   # with every scan"]
    return lines


# --- the worlds ------------------------------------------------------------------------

def factory():
    w = World("factory", ["an open hall with seven machines, each with a dual AprilTag on its",
                          "front face, and a 60 s path through eight path points facing them in",
                          "turn (the first paper's Fig. 8 and 11)."],
              origin=(-1.0, -1.0), size=(16.0, 12.0), wall_height=3.0)
    w.room(0.0, 0.0, 14.0, 10.0, 0.25)
    # Machines (CP Factory modules) along the walls; tags 2k, 2k+1 on machine k.
    w.station("M0", 0.5, 5.0, 2.0, 1.0, 0, (0, 1))
    w.station("M1", 3.0, 9.5, 2.0, 1.0, -90, (2, 3))
    w.station("M2", 7.0, 9.5, 2.0, 1.0, -90, (4, 5), color=(140, 95, 80))
    w.station("M3", 11.0, 9.5, 2.0, 1.0, -90, (6, 7))
    w.station("M4", 13.5, 5.0, 2.0, 1.0, 180, (8, 9), color=(110, 130, 90))
    w.station("M5", 10.0, 0.5, 2.0, 1.0, 90, (10, 11))
    w.station("M6", 4.0, 0.5, 2.0, 1.0, 90, (12, 13), color=(140, 95, 80))
    # A conveyor island in the middle and two pillars (no tags).
    w.solid(5.5, 4.6, 8.5, 5.4, name="conveyor", height=0.9, color=[70, 70, 75])
    w.solid(8.85, 7.85, 9.15, 8.15, name="pillar_1", color=[170, 170, 160])
    w.solid(6.85, 2.05, 7.15, 2.35, name="pillar_2", color=[170, 170, 160])
    # A door on the south wall and one on the east wall (paint only).
    w.paint("door_south", 6.5, -0.25, 7.5, 0.0, [100, 72, 52], paint_height=2.1)
    w.paint("door_east", 14.0, 1.5, 14.25, 2.5, [100, 72, 52], paint_height=2.1)
    w.check_aligned()
    path = [(0, 2.8, 5.0, 180), (2, 2.8, 5.0, 180),       # P1: M0
            (6, 3.0, 7.0, 90), (8, 3.0, 7.0, 90),         # P2: M1
            (16, 7.0, 7.0, 90), (18, 7.0, 7.0, 90),       # P3: M2 (strafing right)
            (26, 11.0, 7.0, 90), (28, 11.0, 7.0, 90),     # P4: M3
            (33, 11.2, 5.0, 0), (35, 11.2, 5.0, 0),       # P5: M4
            (40, 10.0, 3.0, -90), (42, 10.0, 3.0, -90),   # P6: M5
            (52, 4.0, 3.0, -90), (54, 4.0, 3.0, -90),     # P7: M6 (strafing)
            (59, 3.2, 5.8, -180), (60, 3.2, 5.8, -180)]   # P8: M0 again
    return w, waypoints(path), [], sensors_block(), 60.0


def trap():
    w = World("trap", ["a rectangle bounded by boxes inside a hall, symmetric under a 180 deg",
                       "turn about its centre (boxes, machines, walls), with tags only on the two",
                       "machines: LiDAR alone cannot tell a pose from its turned twin (the first",
                       "paper's Fig. 12 and 16)."],
              origin=(-5.5, -4.5), size=(11.0, 9.0), wall_height=3.0)
    # The hall's walls are drawn (the cameras see them over the boxes) but only
    # the inside of the ring is free in the map: the robot is never outside
    # it, and global localization should not look there.
    t = 0.25
    w.solids += [(-5.0 - t, -4.0 - t, 5.0 + t, -4.0), (-5.0 - t, 4.0, 5.0 + t, 4.0 + t),
                 (-5.0 - t, -4.0, -5.0, 4.0), (5.0, -4.0, 5.0 + t, 4.0)]
    w.free.append((-3.0, -2.0, 3.0, 2.0))
    # The ring of 0.5 m cardboard boxes around the free rectangle [-3, 3] x [-2, 2],
    # each box painted a little differently (their joints show as vertical edges).
    # The shade depends on |x| + |y| of the box centre, so a box and its turned
    # twin look alike too.
    shades = ([160, 124, 84], [172, 136, 94], [150, 116, 80])
    k = 0

    def box(x0, y0):
        nonlocal k
        shade = shades[int(round((abs(x0 + 0.25) + abs(y0 + 0.25)) / 0.5)) % 3]
        w.solid(x0, y0, x0 + 0.5, y0 + 0.5, name="box_%d" % k, height=0.8, color=shade)
        k += 1

    for i in range(14):  # bottom and top rows, x from -3.5 to 3.5
        box(-3.5 + 0.5 * i, -2.5)
    for i in range(14):
        box(3.0 - 0.5 * i, 2.0)
    for j in range(8):   # left and right columns, y from -2 to 2
        box(3.0, -2.0 + 0.5 * j)
    for j in range(8):
        box(-3.5, 1.5 - 0.5 * j)
    # Two loose boxes inside, one the other's twin.
    w.solid(-1.5, 0.8, -1.0, 1.3, name="box_in_a", height=0.8, color=[160, 124, 84])
    w.solid(1.0, -1.3, 1.5, -0.8, name="box_in_b", height=0.8, color=[160, 124, 84])
    # The machines at the two short ends, facing each other.
    w.station("S1", -2.6, 0.0, 1.6, 0.8, 0, (0, 1), height=1.2)
    w.station("S2", 2.6, 0.0, 1.6, 0.8, 180, (2, 3), height=1.2)
    w.check_aligned()
    path = [(0, -0.8, 0.0, 180), (3, -0.8, 0.0, 180),     # P1: S1
            (9, -0.5, 1.5, 90), (11, -0.5, 1.5, 90),      # P2
            (16, 0.8, 1.5, 0), (18, 0.8, 1.5, 0),         # P3
            (23, 1.0, 0.0, 0), (26, 1.0, 0.0, 0),         # P4: S2
            (32, 0.5, -1.5, -90), (34, 0.5, -1.5, -90),   # P5
            (40, -0.8, -1.5, -180), (42, -0.8, -1.5, -180),  # P6
            (47, -1.2, -0.5, -180), (50, -1.2, -0.5, -180),  # P7: S1
            (56, 0.0, 0.0, 0), (60, 0.0, 0.0, 0)]         # P8: S2
    return w, waypoints(path), [], sensors_block(), 60.0


def corridor():
    w = World("corridor", ["a 40 m corridor, 2 m wide, with straight walls and closed doors",
                           "painted flush on them: along the corridor the 2D scan is the same",
                           "everywhere (the laser's 8 m never reaches the ends from the driven",
                           "part), while the door frames are vertical edges in the omnicamera",
                           "(the second paper's Fig. 3 and 4)."],
              origin=(-0.5, -0.5), size=(41.0, 3.0), wall_height=2.6)
    w.room(0.0, 0.0, 40.0, 2.0, 0.2)
    # Doors (0.9 m) at irregular places on both walls, each with a frame.
    north = [3.1, 7.4, 11.0, 14.6, 19.9, 23.2, 28.5, 31.0, 35.6]
    south = [5.2, 9.6, 13.3, 17.1, 21.8, 26.4, 29.7, 33.9]
    for side, xs in (("n", north), ("s", south)):
        y0, y1 = (2.0, 2.2) if side == "n" else (-0.2, 0.0)
        for i, x in enumerate(xs):
            w.paint("frame_%s%d" % (side, i), x - 0.1, y0, x + 1.0, y1, [185, 188, 192], paint_height=2.15)
            w.paint("door_%s%d" % (side, i), x, y0, x + 0.9, y1, [96, 70, 50], paint_height=2.05)
    w.extra["wall_color"] = [214, 208, 190]
    w.check_aligned()
    robot = ["velocity:     # along the centre line, then a turn on the spot and a strafe",
             "  start: [10.0, 1.0, 0.0]",
             "  commands:   # [duration (s), vx (m/s), vy (m/s), wz]",
             "    - [45.0, 0.4, 0.0, 0.0]",
             "    - [5.0, 0.0, 0.0, \"36deg\"]",
             "    - [5.0, 0.0, 0.0, \"36deg\"]",
             "    - [5.0, 0.0, 0.1, 0.0]"]
    sensors = sensors_block(camera=False, camera_rate=30.0, omnicam=True, omnicam_rate=10.0,
                            laser_max_range=8.0)
    return w, robot, [], sensors, 60.0


def distance_sweep():
    w = World("distance_sweep", ["two tags on a wall and the robot facing them with its camera",
                                 "1, 2, 3, 4 and 5 m from the wall, 6 s at each distance (the first",
                                 "paper's Fig. 18 and 19)."],
              origin=(-0.5, -2.5), size=(8.0, 5.0), wall_height=2.6)
    w.room(0.0, -2.0, 7.0, 2.0, 0.25)
    # The tags on the wall x = 0 (its face), facing +x, 0.6 m apart at camera height.
    for tag_id, y in ((0, 0.3), (1, -0.3)):
        w.tags.append({"id": tag_id, "family": "tag36h11", "size": 0.16, "position": [0.0, y, 0.45],
                       "rpy": [0.0, 0.0, 0.0]})
    w.check_aligned()
    camera_x = 0.1  # camera_link ahead of base_link
    path = []
    t = 0.0
    for k, d in enumerate((1, 2, 3, 4, 5)):
        x = d + camera_x
        if k > 0:
            t += 2.0  # drive back 1 m
        path.append((t, x, 0.0, 180))
        t += 6.0
        path.append((t, x, 0.0, 180))
    sensors = sensors_block(omnicam=False)
    return w, waypoints(path), [], sensors, t


# Assumed Robotino top speeds for the camera timing scenario (issue 12, item 4).
TOP_SPEED = 1.0      # m/s
TOP_YAW_RATE = 1.5   # rad/s


def factory_latency():
    """The factory hall, a closed lap at top speed with turns on the spot, and a
    USB camera's timing: 100 +- 20 ms latency, 30 ms rolling shutter."""
    w, _, events, _, _ = factory()
    v, wz = TOP_SPEED, TOP_YAW_RATE
    full, quarter = 2.0 * math.pi / wz, 0.5 * math.pi / wz

    def turn(sign, duration):
        return "    - [%.6f, 0.0, 0.0, %.6f]" % (duration, sign * wz)

    def move(duration, vx, vy):
        return "    - [%.6f, %.6f, %.6f, 0.0]" % (duration, vx, vy)

    lap = [turn(1, full),          # at (4, 3) facing M6 (south): a full turn on the spot
           move(6.0, 0.0, v),      # strafe east to (10, 3), still facing M6 then M5
           turn(-1, full),         # facing M5: a full turn the other way
           turn(1, quarter),       # face east (M4)
           move(2.0, 0.0, v),      # strafe north to (10, 5)
           move(1.0, v, 0.0),      # forward to (11, 5), 2 m from M4
           turn(1, full),
           turn(1, quarter),       # face north (M3)
           move(2.0, v, 0.0),      # forward to (11, 7), 2 m from M3
           move(8.0, 0.0, v),      # strafe west to (3, 7) past M3, M2, M1
           turn(-1, full),         # facing M1
           turn(1, quarter),       # face west (M0)
           move(2.0, 0.0, v),      # strafe south to (3, 5), 2 m from M0
           turn(1, full),
           move(2.0, 0.0, v),      # strafe south to (3, 3)
           turn(1, quarter),       # face south (M6)
           move(1.0, 0.0, v)]      # strafe east back to (4, 3)
    laps = 6
    robot = ["velocity:     # %d closed laps at %g m/s and %g rad/s (turns on the spot), %.1f s each"
             % (laps, v, wz, 5 * full + 4 * quarter + 24.0),
             "  start: [4.0, 3.0, \"-90deg\"]",
             "  commands:   # [duration (s), vx (m/s), vy (m/s), wz (rad/s)]"] + lap * laps
    sensors = sensors_block(camera_timing=(0.1, 0.02, 0.03))
    return w, robot, events, sensors, 300.0


WORLDS = [factory, trap, corridor, distance_sweep]

# Scenarios that reuse a world (and its map) with other events:
# (scenario name, world, note, events, duration).
KIDNAP = {"type": "kidnap", "t": 21.0, "path_time": 40.0}
VARIANTS = [
    ("factory_kidnap", factory,
     ["Variant: a kidnap at t = 21 s, while driving from M2 to M3 facing north, to",
      "the path point in front of M5 (path time 40 s): tags in view right after."],
     [KIDNAP], 45.0),
    ("factory_kidnap_blind", factory,
     ["Variant: the same kidnap with the camera off from the kidnap for 35 s, so no",
      "tag is seen: the localizer must fall back to global localization."],
     [KIDNAP, {"type": "dropout", "sensor": "camera", "start": 21.0, "end": 56.0}], 60.0),
    ("factory_kidnap_multi", factory,
     ["Variant: four kidnaps along the path (the kidnap experiment of",
      "tools/run_experiments.py): t = 12 s (path time 12, facing M1-M2) to M5",
      "(path time 40, tags in view at once); t = 20 s to the way from M2 to M3",
      "(path time 22: no tag in view until about 2 s later); t = 30 s back to P1",
      "in front of M0 (path time 1); t = 45 s to P7 in front of M6 (path time 53)."],
     [{"type": "kidnap", "t": 12.0, "path_time": 40.0},
      {"type": "kidnap", "t": 20.0, "path_time": 22.0},
      {"type": "kidnap", "t": 30.0, "path_time": 1.0},
      {"type": "kidnap", "t": 45.0, "path_time": 53.0}], 55.0),
    ("factory_latency", factory_latency,
     ["Variant: six closed laps at the Robotino's (assumed) top speeds, 1 m/s and",
      "1.5 rad/s, with full turns on the spot in front of the machines, and the",
      "camera of a USB driver: stamped 100 +- 20 ms after the exposure, rolling",
      "shutter 30 ms (issue 12, item 4; tools/camera_timing_experiment.py)."],
     [], 300.0),
]
# The factory as it is on a busy day: eight people (three of them walking to
# points beside the robot's path, crossing its view and standing next to it),
# four pallets parked in free space, machine M2 moved 0.5 m east and the south
# door open, none of it in the map the localizer is given.
FACTORY_CLUTTER = {
    "people": 8, "near_robot": 3, "radius": [0.15, 0.25], "speed": [0.5, 1.2], "pause_max": 4.0,
    "objects": [{"name": "pallet_1", "x": [1.0, 2.2], "y": [7.0, 8.0]},
                {"name": "pallet_2", "x": [12.3, 13.0], "y": [7.5, 8.7]},
                {"name": "pallet_3", "x": [8.8, 9.6], "y": [1.2, 2.0]},
                {"name": "box_1", "x": [5.0, 5.8], "y": [5.8, 6.3]}],
    "cleared": [{"name": "door_south_open", "x": [6.5, 7.5], "y": [-0.25, 0.0]},
                {"name": "M2_old_place", "x": [6.0, 6.5], "y": [9.0, 9.97]}],
    "filled": [{"name": "M2_new_place", "x": [8.0, 8.5], "y": [9.0, 9.97]}],
}
CLUTTER_VARIANTS = [
    ("factory_clutter", factory,
     ["Variant: the hall on a busy day (FACTORY_CLUTTER in tools/make_worlds.py): people,",
      "pallets, machine M2 moved 0.5 m, the south door open; none of it in the map."],
     [], 60.0),
    ("factory_clutter_kidnap_blind", factory,
     ["Variant: factory_clutter with the kidnap of factory_kidnap_blind (camera off from",
      "the kidnap for 35 s): the scan must tell the kidnap from the clutter."],
     [KIDNAP, {"type": "dropout", "sensor": "camera", "start": 21.0, "end": 56.0}], 60.0),
]
ROBOT_RADIUS = 0.23  # m, Robotino's footprint


def check_path(world, robot_lines):
    """Every pose of a waypoint path keeps the robot's footprint off the obstacles."""
    if not robot_lines[0].startswith("waypoints"):
        return
    pts = []
    for line in robot_lines[1:]:
        v = line.strip()[3:-1].split(",")
        pts.append((float(v[0]), float(v[1]), float(v[2])))
    for (t0, x0, y0), (t1, x1, y1) in zip(pts, pts[1:]):
        for f in np.linspace(0.0, 1.0, 50):
            x, y = x0 + f * (x1 - x0), y0 + f * (y1 - y0)
            for rx0, ry0, rx1, ry1 in world.solids:
                dx = max(rx0 - x, 0.0, x - rx1)
                dy = max(ry0 - y, 0.0, y - ry1)
                if math.hypot(dx, dy) < ROBOT_RADIUS:
                    raise ValueError("%s: the path at t = %.2f (%.2f, %.2f) hits %r"
                                     % (world.name, t0 + f * (t1 - t0), x, y, (rx0, ry0, rx1, ry1)))


def write(path, content, check, changed):
    mode = "wb" if isinstance(content, bytes) else "w"
    old = None
    if os.path.exists(path):
        with open(path, "rb" if mode == "wb" else "r") as f:
            old = f.read()
    if old == content:
        return
    changed.append(path)
    if not check:
        with open(path, mode) as f:
            f.write(content)


def plot(world, robot_lines, directory):
    plt = pyplot()
    image = world.grid()
    extent = (world.origin[0], world.origin[0] + world.size[0], world.origin[1], world.origin[1] + world.size[1])
    fig, ax = plt.subplots(figsize=(6, 6 * world.size[1] / world.size[0] + 0.6), dpi=80)
    ax.imshow(image, cmap="gray", extent=extent, vmin=0, vmax=255)
    for s in world.stations:
        ax.annotate(s["name"], s["center"], color="tab:blue", ha="center", va="center", fontsize=8)
    pts = [l for l in robot_lines if l.strip().startswith("- [")]
    xy = []
    for l in pts:
        v = l.strip()[3:-1].split(",")
        try:
            xy.append((float(v[1]), float(v[2])))
        except ValueError:
            pass
    if xy and robot_lines[0].startswith("waypoints"):
        xy = np.array(xy)
        ax.plot(xy[:, 0], xy[:, 1], "-o", color="tab:red", ms=3, lw=1)
    ax.set_title(world.name)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    save_figure(fig, os.path.join(directory, world.name + "_map.png"))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="only check that the files are up to date")
    parser.add_argument("--plot", metavar="DIR", help="write a top view PNG of each world into DIR")
    args = parser.parse_args()
    changed = []
    for make in WORLDS:
        world, robot, events, sensors, duration = make()
        check_path(world, robot)
        image = world.grid()
        pgm = b"P5\n%d %d\n255\n" % (image.shape[1], image.shape[0]) + image.tobytes()
        write(os.path.join(ROOT, "maps", world.name + ".pgm"), pgm, args.check, changed)
        write(os.path.join(ROOT, "maps", world.name + ".yaml"), map_yaml(world), args.check, changed)
        write(os.path.join(ROOT, "scenarios", world.name + ".yaml"),
              scenario_yaml(world, robot, events, sensors, duration), args.check, changed)
        if args.plot:
            os.makedirs(args.plot, exist_ok=True)
            plot(world, robot, args.plot)
    for name, make, note, events, duration in VARIANTS:
        world, robot, _, sensors, _ = make()
        write(os.path.join(ROOT, "scenarios", name + ".yaml"),
              scenario_yaml(world, robot, events, sensors, duration, name=name, note=note),
              args.check, changed)
    # A worn robot: odometry 10 % long, 10 % short in rotation, turning 0.1 rad/s while it moves
    # (for alphas set too small, issue 12).
    world, robot, _, _, _ = factory()
    write(os.path.join(ROOT, "scenarios", "factory_odometry_bias.yaml"),
          scenario_yaml(world, robot, [], sensors_block(odometry_error=(1.1, 0.9, 0.1)), 60.0,
                        name="factory_odometry_bias",
                        note=["Variant: the odometry 10 % long, 10 % short in rotation and drifting 0.1 rad/s",
                              "in yaw while moving (a worn robot): for odometry noise set too small."]),
          args.check, changed)
    for name, make, note, events, duration in CLUTTER_VARIANTS:
        world, robot, _, sensors, _ = make()
        write(os.path.join(ROOT, "scenarios", name + ".yaml"),
              scenario_yaml(world, robot, events, sensors, duration, name=name, note=note,
                            clutter=FACTORY_CLUTTER),
              args.check, changed)
    for path in changed:
        print(("out of date: " if args.check else "wrote ") + os.path.relpath(path, ROOT))
    if args.check and changed:
        sys.exit(1)


if __name__ == "__main__":
    main()
