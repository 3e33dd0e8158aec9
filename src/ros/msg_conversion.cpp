#include "tag_amcl/ros/msg_conversion.h"

#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>

#include <cmath>

namespace tag_amcl {
namespace {

// The rotation by `yaw` about z.
geometry_msgs::Quaternion YawQuaternionMsg(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2.0);
  q.w = std::cos(yaw / 2.0);
  return q;
}

}  // namespace

Pose2 ToPose2(const geometry_msgs::Pose& pose) {
  return {pose.position.x, pose.position.y, tf2::getYaw(pose.orientation)};
}

Pose2 ToPose2(const geometry_msgs::Transform& transform) {
  return {transform.translation.x, transform.translation.y, tf2::getYaw(transform.rotation)};
}

geometry_msgs::Pose ToPoseMsg(const Pose2& pose) {
  geometry_msgs::Pose msg;
  msg.position.x = pose.x;
  msg.position.y = pose.y;
  msg.orientation = YawQuaternionMsg(pose.yaw);
  return msg;
}

geometry_msgs::Transform ToTransformMsg(const Pose2& pose) {
  geometry_msgs::Transform msg;
  msg.translation.x = pose.x;
  msg.translation.y = pose.y;
  msg.rotation = YawQuaternionMsg(pose.yaw);
  return msg;
}

namespace {
constexpr int kIndex[3] = {0, 1, 5};  // x, y, yaw rows/columns of the 6x6
}  // namespace

Eigen::Matrix3d ToCovariance3(const boost::array<double, 36>& covariance) {
  Eigen::Matrix3d c;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) c(r, k) = covariance[kIndex[r] * 6 + kIndex[k]];
  }
  return c;
}

boost::array<double, 36> ToCovariance6(const Eigen::Matrix3d& c) {
  boost::array<double, 36> out{};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) out[kIndex[r] * 6 + kIndex[k]] = c(r, k);
  }
  return out;
}

OccupancyMap FromOccupancyGrid(const nav_msgs::OccupancyGrid& grid) {
  std::vector<int8_t> cells(grid.data.begin(), grid.data.end());
  return OccupancyMap(static_cast<int>(grid.info.width), static_cast<int>(grid.info.height),
                      grid.info.resolution, ToPose2(grid.info.origin), std::move(cells));
}

nav_msgs::OccupancyGrid ToOccupancyGrid(const OccupancyMap& map, const std::string& frame_id) {
  nav_msgs::OccupancyGrid grid;
  grid.header.frame_id = frame_id;
  grid.info.width = map.width();
  grid.info.height = map.height();
  grid.info.resolution = static_cast<float>(map.resolution());
  grid.info.origin = ToPoseMsg(map.origin());
  grid.data.assign(map.cells().begin(), map.cells().end());
  return grid;
}

bool ToCoreScan(const sensor_msgs::LaserScan& msg, const geometry_msgs::Transform& laser_in_base,
                double angle_increment_override, LaserScan* out) {
  tf2::Quaternion q;
  tf2::fromMsg(laser_in_base.rotation, q);
  const tf2::Matrix3x3 rotation(q);
  // Where the laser's x axis and z axis point in the base frame.
  const tf2::Vector3 x_axis = rotation * tf2::Vector3(1, 0, 0);
  const tf2::Vector3 z_axis = rotation * tf2::Vector3(0, 0, 1);
  // Also refuses a zero quaternion (NaN axes).
  if (!(std::fabs(z_axis.z()) >= 0.9)) return false;
  const bool upside_down = z_axis.z() < 0.0;

  out->stamp = msg.header.stamp.toSec();
  out->ranges = msg.ranges;
  out->range_min = msg.range_min;
  out->range_max = msg.range_max;
  const double increment = angle_increment_override > 0.0
                               ? std::copysign(angle_increment_override, msg.angle_increment)
                               : msg.angle_increment;
  out->angle_min = upside_down ? -msg.angle_min : msg.angle_min;
  out->angle_increment = upside_down ? -increment : increment;
  out->laser_in_base = Pose2(laser_in_base.translation.x, laser_in_base.translation.y,
                             std::atan2(x_axis.y(), x_axis.x()));
  return true;
}

}  // namespace tag_amcl
