# The landmark measurement plugin for a robot on a SLAM map (an occupancy
# grid rasterised from laser hits: GMapping, Cartographer, slam_toolbox),
# laser lines only. Defaults measured on the Intel and ACES logs (issue 13,
# docs/features.md "Real buildings"); load after the node's parameters:
#   <rosparam file="$(find tag_amcl)/config/landmarks_slam.yaml" command="load"/>
# Offline: tag_amcl_offline ... --landmarks config/landmarks_slam.yaml
measurement_plugins:
  - {name: landmarks, type: tag_amcl/LandmarkMeasurementModel}
landmarks:
  use_omnicam: false         # a bag of these robots has no omnicamera; true with one (and its calibration)
  omnicam_calibration: config/cameras/omnicam.yaml
  face_offset: 0.0           # SLAM maps: walls at the hit cells' centres
  cell_size: 0.5             # m
  # Weighting: the lines are a second view of the beams the likelihood
  # field already scores. They count where that field is weak: along a
  # corridor (the scan's lines all one way), the lines across it.
  # sigma_alpha, sigma_c: the spread of the lines' residuals against the map
  # at the filter's poses on Intel / ACES (robust sd 1.9 / 1.4 deg, 51 / 52 mm).
  sigma_alpha: 0.0262        # rad (1.5 deg)
  sigma_c: 0.05              # m
  line_weight: 0.1           # walls the likelihood field already holds (1 counts the beams twice)
  degenerate_ratio: 0.1      # lines' smaller/larger eigenvalue below this: a corridor
  degenerate_line_weight: 1.0
  # Heading correction: gated, a nudge of half the particles.
  heading_correction: true
  heading_sigma: 0.01745     # rad (1 deg)
  heading_gate: 0.0873       # rad (5 deg)
  heading_max_second_peak: 0.7
  heading_min_map_clarity: 0.5
  heading_mix: 0.5           # half the set redrawn around the hint, half keeps the motion model's yaw
  heading_stand_down_after: 3
  heading_stand_down_updates: 50
  main_direction_min_scan_length: 4.0  # m of walls in the scan
