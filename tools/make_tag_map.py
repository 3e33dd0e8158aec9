#!/usr/bin/env python3
"""Writes the tag map of a scenario's stations (tag_amcl_tools/tag_map.py) to stdout.

Usage: tools/make_tag_map.py scenarios/trap.yaml > config/tags/trap.yaml
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))

from tag_amcl_tools import scenario as scn  # noqa: E402
from tag_amcl_tools.tag_map import tag_map_yaml  # noqa: E402


def main():
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    scenario = scn.load(sys.argv[1])
    name = scenario["name"]
    header = ["Tag map of the %s world (scenarios/%s.yaml): the dual tag on the front" % (name, name),
              "face of each station, ids[0] on the left and ids[1] on the right as seen facing",
              "the machine. Derived from the station footprints there by",
              "tools/make_tag_map.py (face centre = center + normal * depth / 2, tags at",
              "-/+ spacing / 2 along the face; src/sim/world.cpp). Keys: config/tags/factory.yaml."]
    sys.stdout.write(tag_map_yaml(scenario, header))
    return 0


if __name__ == "__main__":
    sys.exit(main())
