# The factory tag map with one wrong entry: tag 1 (station M0) listed 1 m
# away from where it is (y 5.3 -> 6.3). tag_seeding.test checks that the
# tag localizer rejects and reports it instead of using it.
tags:
  - {id: 0, family: tag36h11, size: 0.16, x: 1, y: 4.7, z: 0.45, yaw: "0deg", station: M0}
  - {id: 1, family: tag36h11, size: 0.16, x: 1, y: 6.3, z: 0.45, yaw: "0deg", station: M0}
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
