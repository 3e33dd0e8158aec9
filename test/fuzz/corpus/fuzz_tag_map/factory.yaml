# Tag map of the factory world (scenarios/factory.yaml): the dual tag on the front
# face of each station, ids[0] on the left and ids[1] on the right as seen facing
# the machine. Derived from the station footprints there (face centre = center +
# normal * depth / 2, tags at -/+ spacing / 2 along the face; src/sim/world.cpp).
# Keys per tag: id, family (default tag36h11), size (m, printed black border edge),
# x, y, z (m, tag centre in map), yaw (rad or "..deg": direction of the tag's
# outward normal), station (the machine it is mounted on). Loader: tags/tag_map.h.
tags:
  - {id: 0, family: tag36h11, size: 0.16, x: 1, y: 4.7, z: 0.45, yaw: "0deg", station: M0}
  - {id: 1, family: tag36h11, size: 0.16, x: 1, y: 5.3, z: 0.45, yaw: "0deg", station: M0}
  - {id: 2, family: tag36h11, size: 0.16, x: 2.7, y: 9, z: 0.45, yaw: "-90deg", station: M1}
  - {id: 3, family: tag36h11, size: 0.16, x: 3.3, y: 9, z: 0.45, yaw: "-90deg", station: M1}
  - {id: 4, family: tag36h11, size: 0.16, x: 6.7, y: 9, z: 0.45, yaw: "-90deg", station: M2}
  - {id: 5, family: tag36h11, size: 0.16, x: 7.3, y: 9, z: 0.45, yaw: "-90deg", station: M2}
  - {id: 6, family: tag36h11, size: 0.16, x: 10.7, y: 9, z: 0.45, yaw: "-90deg", station: M3}
  - {id: 7, family: tag36h11, size: 0.16, x: 11.3, y: 9, z: 0.45, yaw: "-90deg", station: M3}
  - {id: 8, family: tag36h11, size: 0.16, x: 13, y: 5.3, z: 0.45, yaw: "180deg", station: M4}
  - {id: 9, family: tag36h11, size: 0.16, x: 13, y: 4.7, z: 0.45, yaw: "180deg", station: M4}
  - {id: 10, family: tag36h11, size: 0.16, x: 10.3, y: 1, z: 0.45, yaw: "90deg", station: M5}
  - {id: 11, family: tag36h11, size: 0.16, x: 9.7, y: 1, z: 0.45, yaw: "90deg", station: M5}
  - {id: 12, family: tag36h11, size: 0.16, x: 4.3, y: 1, z: 0.45, yaw: "90deg", station: M6}
  - {id: 13, family: tag36h11, size: 0.16, x: 3.7, y: 1, z: 0.45, yaw: "90deg", station: M6}
