# Tag map of the trap world (scenarios/trap.yaml): the dual tag on the front
# face of each station, ids[0] on the left and ids[1] on the right as seen facing
# the machine. Derived from the station footprints there by
# tools/make_tag_map.py (face centre = center + normal * depth / 2, tags at
# -/+ spacing / 2 along the face; src/sim/world.cpp). Keys: config/tags/factory.yaml.
tags:
  - {id: 0, family: tag36h11, size: 0.16, x: -2.2, y: -0.3, z: 0.45, yaw: "0deg", station: S1}
  - {id: 1, family: tag36h11, size: 0.16, x: -2.2, y: 0.3, z: 0.45, yaw: "0deg", station: S1}
  - {id: 2, family: tag36h11, size: 0.16, x: 2.2, y: 0.3, z: 0.45, yaw: "180deg", station: S2}
  - {id: 3, family: tag36h11, size: 0.16, x: 2.2, y: -0.3, z: 0.45, yaw: "180deg", station: S2}
