map_file: map.yaml
initial_pose_x: 0.5
initial_pose_y: 0.5
initial_pose_a: 0.0
odom_model_type: omni-corrected
laser_model_type: likelihood_field_prob
max_particles: 300
