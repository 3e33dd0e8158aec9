#pragma once
// Conversions between ROS messages and core types. Free functions, no state.

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseWithCovariance.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>

#include <Eigen/Core>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

// Planar part of a 3D pose: x, y and the yaw of the rotation.
Pose2 ToPose2(const geometry_msgs::Pose& pose);
Pose2 ToPose2(const geometry_msgs::Transform& transform);
geometry_msgs::Pose ToPoseMsg(const Pose2& pose);
geometry_msgs::Transform ToTransformMsg(const Pose2& pose);

// (x, y, yaw) covariance <-> the 6x6 row-major message covariance (indices 0,
// 1, 5, 6, 7, 11, 30, 31, 35).
Eigen::Matrix3d ToCovariance3(const boost::array<double, 36>& covariance);
boost::array<double, 36> ToCovariance6(const Eigen::Matrix3d& covariance);

OccupancyMap FromOccupancyGrid(const nav_msgs::OccupancyGrid& grid);
nav_msgs::OccupancyGrid ToOccupancyGrid(const OccupancyMap& map, const std::string& frame_id);

// A LaserScan message with the laser's mount in the base frame (full 3D
// transform). The mount's yaw becomes laser_in_base.yaw; a laser mounted
// upside-down (its z axis pointing down) sweeps the other way, so its angles
// are mirrored. Returns false if the laser is tilted out of the plane
// (|z axis · up| < 0.9).
bool ToCoreScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::Transform& laser_in_base,
                double angle_increment_override, LaserScan* out);

}  // namespace tag_amcl
