# tag_amcl_node parameters for a FESTO Robotino: omnidirectional base, SICK
# S300 (270°, 541 beams at 0.5°, 12.5 Hz), odometry tf odom -> base_link from
# the Robotino driver. Load into the node's private namespace:
#   <rosparam file="$(find tag_amcl)/config/robotino.yaml" command="load"/>
global_frame_id: map
odom_frame_id: odom
base_frame_id: base_link
transform_tolerance: 0.2

# Holonomic base: the omni model with the strafe term (alpha5). The
# "-corrected" variant treats the alphas as variances (amcl's legacy "omni"
# uses them as standard deviations).
odom_model_type: omni-corrected
odom_alpha1: 0.1   # rotation noise from rotation
odom_alpha2: 0.1   # rotation noise from translation
odom_alpha3: 0.1   # translation noise from translation
odom_alpha4: 0.1   # translation noise from rotation
odom_alpha5: 0.1   # strafe noise from translation

min_particles: 200
max_particles: 3000
kld_err: 0.01
kld_z: 0.99
update_min_d: 0.1
update_min_a: 0.15
resample_interval: 1
recovery_alpha_slow: 0.0
recovery_alpha_fast: 0.0

# likelihood_field_prob: the log-sum of the beam likelihoods. Sharper than
# amcl's likelihood_field (1 + sum p^3), which on the simulated factory let the
# Robotino's strafing yaw drift pull the estimate 0.13 m ahead (prob: 0.03 m).
laser_model_type: likelihood_field_prob
laser_max_beams: 90
laser_min_range: 0.1
laser_max_range: -1.0     # the scan's own range_max
laser_z_hit: 0.95
laser_z_rand: 0.05
laser_sigma_hit: 0.1
laser_likelihood_max_dist: 2.0

gui_publish_rate: 5.0
random_seed: 0
