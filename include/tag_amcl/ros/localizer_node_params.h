#pragma once
// Every parameter of tag_amcl_node (and tag_amcl_offline), with ROS amcl's
// names where amcl has the concept, mapped in this one place.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tag_amcl/filter/localizer.h"
#include "tag_amcl/ros/param_reader.h"

namespace tag_amcl {

struct LocalizerNodeParams {
  LocalizerParams localizer;
  std::string global_frame_id = "map";     // amcl
  std::string odom_frame_id = "odom";      // amcl
  std::string base_frame_id = "base_link"; // amcl
  double transform_tolerance = 0.1;        // s, amcl: map->odom is post-dated by this
  bool tf_broadcast = true;                // amcl
  // amcl: true: the map comes on the `map` topic; false: it is requested once
  // from the `static_map` service. amcl's default is false; ours is true, as
  // the topic serves map_server and SLAM nodes alike. Unused with map_file.
  bool use_map_topic = true;
  bool first_map_only = false;             // amcl: later maps on the topic are ignored
  std::string map_file;                    // ours: map_server YAML loaded by the node
  double gui_publish_rate = -1.0;          // Hz cap on particlecloud, amcl (-1: every update)
  // Initial pose (amcl: initial_pose_x/y/a, initial_cov_xx/yy/aa). Unlike amcl,
  // without any initial_pose_* key the node starts UNINITIALIZED and waits
  // for initialpose, a tag seed or global_localization.
  bool has_initial_pose = false;
  Pose2 initial_pose;
  Eigen::Matrix3d initial_covariance = Eigen::Vector3d(0.25, 0.25, std::pow(M_PI / 12.0, 2)).asDiagonal();
  bool global_localization_on_start = false;  // ours
  // amcl: Hz at which the estimate is stored as ~initial_pose_* / ~initial_cov_*
  // while TRACKING, so that a restarted node resumes (<= 0: never). Beside
  // them the node writes ~saved_pose (pose_saver.h), read back by the node.
  double save_pose_rate = 0.5;
  // Beam angles: replace the scan's angle_increment (0: keep). For logs whose
  // LaserScan increment is known wrong (the Freiburg logs: see data README).
  double laser_angle_increment_override = 0.0;
  // Odometry is looked up at scan stamp + this offset (s). For drivers whose
  // odometry stamps lag or lead the laser's (ACES log: -0.08 s). 0: as amcl.
  double odom_time_offset = 0.0;
  // How long a scan may wait for its odometry tf before it is dropped (s, ROS
  // time). Logged bags deliver tf late: up to 3 s in the Intel log.
  double scan_tf_timeout = 5.0;
  double diagnostics_sigma_xy_warn = 0.5;  // m, /diagnostics warns above this spread
};

// Reads every key (defaults for the absent ones); appends one readable
// message per bad value to *errors.
LocalizerNodeParams LoadLocalizerNodeParams(ParamReader* reader, std::vector<std::string>* errors);

}  // namespace tag_amcl
