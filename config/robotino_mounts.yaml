# Sensor mounts of the Robotino as the simulator has them (scenarios/*.yaml,
# sensors.*.mount): measure yours and edit. Published as static tf by
# tag_amcl_sensor_mounts (robotino.launch). xyz in m, rpy in rad or "..deg".
# base_link: the robot's centre on the floor, x forward (REP-103/105).
mounts:
  # SICK S300, scan plane 0.2 m above the floor, 0.12 m ahead of the centre.
  - {parent: base_link, child: laser, xyz: [0.12, 0.0, 0.2], rpy: [0.0, 0.0, 0.0]}
  # Logitech C920 looking forward (camera_link: x forward, REP-103 body axes).
  - {parent: base_link, child: camera_link, xyz: [0.1, 0.0, 0.45], rpy: [0.0, 0.0, 0.0]}
  # Its optical frame (z forward, x right, y down): the images' frame_id.
  - {parent: camera_link, child: camera_optical_frame, xyz: [0.0, 0.0, 0.0], rpy: ["-90deg", 0.0, "-90deg"]}
  # Omnicamera under its mirror, on the robot's axis (the landmark plugin).
  - {parent: base_link, child: omnicam_link, xyz: [0.0, 0.0, 0.6], rpy: [0.0, 0.0, 0.0]}
