"""A tag map (config/tags/*.yaml, loader tags/tag_map.h) derived from a
scenario's stations, the way the simulator places the tags (src/sim/world.cpp):
face centre = center + normal * depth / 2, ids[0] at -spacing / 2 and ids[1]
at +spacing / 2 along right = (-sin, cos) of the front yaw, at center_height
(tools/make_tag_map.py writes one).
"""

import math

from tag_amcl_tools import scenario as scn


def num(v):
    text = ("%.4f" % v).rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def tags_of(scenario):
    """[(id, family, size, x, y, z, yaw_deg, station)] of the stations' dual tags."""
    out = []
    for s in scenario["world"].get("stations", []) or []:
        yaw = scn.angle(s["front_yaw"])
        depth = float(s["size"][1])
        c, sn = math.cos(yaw), math.sin(yaw)
        fx, fy = s["center"][0] + c * depth / 2, s["center"][1] + sn * depth / 2
        t = s["tags"]
        for k, tag_id in enumerate(t["ids"]):
            off = (-0.5 if k == 0 else 0.5) * float(t["spacing"])
            out.append((int(tag_id), t.get("family", "tag36h11"), float(t["size"]),
                        fx - sn * off, fy + c * off, float(t["center_height"]),
                        math.degrees(yaw), s["name"]))
    return out


def tag_map_yaml(scenario, header):
    lines = ["# " + h for h in header]
    lines.append("tags:")
    for tag_id, family, size, x, y, z, yaw_deg, station in tags_of(scenario):
        lines.append('  - {id: %d, family: %s, size: %s, x: %s, y: %s, z: %s, yaw: "%sdeg", station: %s}'
                     % (tag_id, family, num(size), num(x), num(y), num(z), num(yaw_deg), station))
    return "\n".join(lines) + "\n"
