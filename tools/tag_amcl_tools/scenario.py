"""What the experiments need from a scenario file (format: docs/simulator.md)."""

import math
import os

import yaml


def angle(value):
    """A scenario angle: radians, or a string "..deg"."""
    if isinstance(value, str):
        text = value.strip()
        if text.endswith("deg"):
            return math.radians(float(text[:-3]))
        return float(text)
    return float(value)


def load(path):
    with open(path) as f:
        data = yaml.safe_load(f)
    data["_path"] = os.path.abspath(path)
    return data


def waypoints(scenario):
    """[(t, x, y, yaw)] of a waypoint path, [] for a velocity-command robot."""
    return [(float(t), float(x), float(y), angle(yaw))
            for t, x, y, yaw in scenario.get("robot", {}).get("waypoints", [])]


def path_points(scenario):
    """The path points P1..Pn: the waypoint holds (two consecutive waypoints at
    the same pose), as [(name, t_start, t_end, (x, y, yaw))]."""
    points = []
    wps = waypoints(scenario)
    for a, b in zip(wps, wps[1:]):
        same = (abs(a[1] - b[1]) < 1e-9 and abs(a[2] - b[2]) < 1e-9
                and abs(math.remainder(a[3] - b[3], 2 * math.pi)) < 1e-9)
        if same and b[0] > a[0]:
            points.append(("P%d" % (len(points) + 1), a[0], b[0], (a[1], a[2], a[3])))
    return points


def kidnap_times(scenario):
    return sorted(float(e["t"]) for e in scenario.get("events", []) or [] if e.get("type") == "kidnap")


def duration(scenario):
    return float(scenario["duration"])


def map_yaml(scenario):
    """Absolute path of the world's map_server YAML."""
    rel = scenario["world"]["map"]
    return os.path.normpath(os.path.join(os.path.dirname(scenario["_path"]), rel))
