# The landmark measurement plugin (Siemiątkowska: laser lines, omnicamera
# vertical edges, their intersections; main-direction heading) for
# tag_amcl_node. Load it in the node's namespace after its own parameters:
#   <node pkg="tag_amcl" type="tag_amcl_node" name="tag_amcl">
#     <rosparam file="$(find tag_amcl)/config/robotino.yaml" command="load"/>
#     <rosparam file="$(find tag_amcl)/config/landmarks.yaml" command="load"/>
#   </node>
# The same file works for `tag_amcl_sim_run --landmarks config/landmarks.yaml`.
# Relative paths are relative to the tag_amcl package directory. Angles in
# radians. Every key with its default: docs/features.md.
measurement_plugins:
  - {name: landmarks, type: tag_amcl/LandmarkMeasurementModel}
landmarks:
  # Omnicamera: calibration (unified model), frames from omnicam/image_raw;
  # its mount from tf (base_link <- the images' frame_id) unless
  # omnicam_mount_x/_y/_yaw are given.
  use_omnicam: true
  omnicam_calibration: config/cameras/omnicam.yaml
  image_topic: omnicam/image_raw
  max_frame_age: 0.25        # s, frames further than this from the scan are not used
  # Feature map: built from the occupancy map at start-up, or loaded.
  # Vertical edges that the map cannot show (door frames painted on walls)
  # need a loaded file: `tag_amcl_sim_run --scenario S --params P --landmarks default
  # --save-feature-map F --duration 0.1` writes one for a simulated world.
  feature_map_file: ""
  save_feature_map: ""
  cell_size: 0.5             # m
  face_offset: 0.5           # walls on cell faces (simulator maps); 0 for SLAM maps (Intel, ACES)
  # Weighting (eq. 3): map/model uncertainty added to each measured feature.
  sigma_alpha: 0.0262        # rad (1.5 deg)
  sigma_c: 0.05              # m
  sigma_point: 0.10          # m
  line_weight: 1.0
  point_weight: 1.0
  # Heading correction from the walls' main directions.
  heading_correction: true
  heading_sigma: 0.01745     # rad (1 deg), the particles' yaw spread around the measured heading
  heading_max_sigma_xy: 0.5  # m, offered only while the set is this concentrated
  heading_max_sigma_yaw: 0.2618  # rad (15 deg)
