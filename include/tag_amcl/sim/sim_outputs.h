#pragma once
// What the simulator emits, as plain data (no ROS): one struct per message a
// real Robotino would publish. The ROS front ends convert them one to one
// (tag_amcl/ros/sim_msg_conversion.h).

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/sim/robot_path.h"
#include "tag_amcl/sim/sim_time.h"

namespace tag_amcl {

// sensor_msgs/LaserScan.
struct SimScan {
  SimTime stamp = 0;
  std::string frame_id;
  float angle_min = 0, angle_max = 0, angle_increment = 0;
  float time_increment = 0, scan_time = 0;
  float range_min = 0, range_max = 0;
  std::vector<float> ranges;
};

// nav_msgs/Odometry and the odom -> base_link transform.
struct SimOdometry {
  SimTime stamp = 0;
  std::string frame_id, child_frame_id;
  Pose2 pose;        // child in frame
  BodyTwist twist;   // in child
  double pose_variance_xy = 0, pose_variance_yaw = 0;
  double twist_variance_xy = 0, twist_variance_yaw = 0;
};

// The truth: base_link in map, and its body-frame velocity.
struct SimGroundTruth {
  SimTime stamp = 0;
  std::string frame_id, child_frame_id;
  Pose2 pose;
  BodyTwist twist;
};

// sensor_msgs/Image (CV_8UC1 for mono8, CV_8UC3 for bgr8).
struct SimImage {
  SimTime stamp = 0;
  // When the centre row was exposed (the truth of a camera with latency;
  // equal to stamp for an ideal camera). Not published.
  SimTime exposure_stamp = 0;
  std::string frame_id;
  std::string encoding;
  cv::Mat image;
};

// A sensor mount: parent -> child, constant.
struct SimStaticTransform {
  std::string parent, child;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // child in parent
};

}  // namespace tag_amcl
