#pragma once
// The simulator's plain outputs as ROS messages. Free functions, no state.

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>

#include <Eigen/Geometry>

#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/sim/sim_outputs.h"

namespace tag_amcl {

ros::Time ToRosTime(SimTime stamp);

sensor_msgs::LaserScan ToLaserScanMsg(const SimScan& scan);
// nav_msgs/Odometry with the variances on the diagonal (x 0, y 7, yaw 35;
// z, roll, pitch get 1e6: not measured by a planar base).
nav_msgs::Odometry ToOdometryMsg(const SimOdometry& odometry);
// odom -> base_link.
geometry_msgs::TransformStamped ToOdomTransformMsg(const SimOdometry& odometry);
// base_link in map (zero covariance: it is the truth).
nav_msgs::Odometry ToGroundTruthMsg(const SimGroundTruth& truth);
// Copies the pixels (step = width * channels).
sensor_msgs::Image ToImageMsg(const SimImage& image);
sensor_msgs::CameraInfo ToCameraInfoMsg(const CameraCalibration& calibration, const std::string& frame_id,
                                        SimTime stamp);
geometry_msgs::TransformStamped ToTransformMsg(const Eigen::Isometry3d& child_in_parent,
                                               const std::string& parent, const std::string& child,
                                               SimTime stamp);

}  // namespace tag_amcl
