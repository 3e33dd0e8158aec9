#include "tag_amcl/ros/sim_msg_conversion.h"

#include <cstring>

#include "tag_amcl/ros/msg_conversion.h"

namespace tag_amcl {
namespace {

void FillTwist(const BodyTwist& t, geometry_msgs::Twist* msg) {
  msg->linear.x = t.vx;
  msg->linear.y = t.vy;
  msg->angular.z = t.wz;
}

// The stamp and the two frames of a message from a simulated pose (an
// odometry or the ground truth: stamp, frame_id, child_frame_id).
template <typename SimPose, typename Msg>
void FillStampAndFrames(const SimPose& s, Msg* msg) {
  msg->header.stamp = ToRosTime(s.stamp);
  msg->header.frame_id = s.frame_id;
  msg->child_frame_id = s.child_frame_id;
}

// Stamp, frames, pose and twist of a simulated pose; no covariance.
template <typename SimPose>
nav_msgs::Odometry OdometryMsgOf(const SimPose& s) {
  nav_msgs::Odometry msg;
  FillStampAndFrames(s, &msg);
  msg.pose.pose = ToPoseMsg(s.pose);
  FillTwist(s.twist, &msg.twist.twist);
  return msg;
}

}  // namespace

ros::Time ToRosTime(SimTime stamp) {
  ros::Time t;
  t.fromNSec(static_cast<uint64_t>(stamp));
  return t;
}

sensor_msgs::LaserScan ToLaserScanMsg(const SimScan& scan) {
  sensor_msgs::LaserScan msg;
  msg.header.stamp = ToRosTime(scan.stamp);
  msg.header.frame_id = scan.frame_id;
  msg.angle_min = scan.angle_min;
  msg.angle_max = scan.angle_max;
  msg.angle_increment = scan.angle_increment;
  msg.time_increment = scan.time_increment;
  msg.scan_time = scan.scan_time;
  msg.range_min = scan.range_min;
  msg.range_max = scan.range_max;
  msg.ranges = scan.ranges;
  return msg;
}

nav_msgs::Odometry ToOdometryMsg(const SimOdometry& o) {
  nav_msgs::Odometry msg = OdometryMsgOf(o);
  constexpr double kNotMeasured = 1e6;
  for (int k : {14, 21, 28}) {
    msg.pose.covariance[k] = kNotMeasured;
    msg.twist.covariance[k] = kNotMeasured;
  }
  msg.pose.covariance[0] = msg.pose.covariance[7] = o.pose_variance_xy;
  msg.pose.covariance[35] = o.pose_variance_yaw;
  msg.twist.covariance[0] = msg.twist.covariance[7] = o.twist_variance_xy;
  msg.twist.covariance[35] = o.twist_variance_yaw;
  return msg;
}

geometry_msgs::TransformStamped ToOdomTransformMsg(const SimOdometry& o) {
  geometry_msgs::TransformStamped msg;
  FillStampAndFrames(o, &msg);
  msg.transform = ToTransformMsg(o.pose);
  return msg;
}

nav_msgs::Odometry ToGroundTruthMsg(const SimGroundTruth& g) { return OdometryMsgOf(g); }

sensor_msgs::Image ToImageMsg(const SimImage& image) {
  sensor_msgs::Image msg;
  msg.header.stamp = ToRosTime(image.stamp);
  msg.header.frame_id = image.frame_id;
  msg.height = static_cast<uint32_t>(image.image.rows);
  msg.width = static_cast<uint32_t>(image.image.cols);
  msg.encoding = image.encoding;
  msg.is_bigendian = 0;
  const size_t row_bytes = static_cast<size_t>(image.image.cols) * image.image.elemSize();
  msg.step = static_cast<uint32_t>(row_bytes);
  msg.data.resize(row_bytes * image.image.rows);
  for (int r = 0; r < image.image.rows; ++r) {
    std::memcpy(&msg.data[r * row_bytes], image.image.ptr(r), row_bytes);
  }
  return msg;
}

sensor_msgs::CameraInfo ToCameraInfoMsg(const CameraCalibration& c, const std::string& frame_id, SimTime stamp) {
  sensor_msgs::CameraInfo msg;
  msg.header.stamp = ToRosTime(stamp);
  msg.header.frame_id = frame_id;
  msg.width = static_cast<uint32_t>(c.width);
  msg.height = static_cast<uint32_t>(c.height);
  msg.distortion_model = c.distortion_model == "none" ? "plumb_bob" : c.distortion_model;
  msg.D.assign(5, 0.0);
  for (size_t k = 0; k < c.D.size() && k < 5; ++k) msg.D[k] = c.D[k];
  for (int r = 0; r < 3; ++r) {
    for (int q = 0; q < 3; ++q) {
      msg.K[r * 3 + q] = c.K(r, q);
      msg.R[r * 3 + q] = c.R(r, q);
    }
    for (int q = 0; q < 4; ++q) msg.P[r * 4 + q] = c.P(r, q);
  }
  return msg;
}

geometry_msgs::TransformStamped ToTransformMsg(const Eigen::Isometry3d& t, const std::string& parent,
                                               const std::string& child, SimTime stamp) {
  geometry_msgs::TransformStamped msg;
  msg.header.stamp = ToRosTime(stamp);
  msg.header.frame_id = parent;
  msg.child_frame_id = child;
  msg.transform.translation.x = t.translation().x();
  msg.transform.translation.y = t.translation().y();
  msg.transform.translation.z = t.translation().z();
  const Eigen::Quaterniond q(t.linear());
  msg.transform.rotation.x = q.x();
  msg.transform.rotation.y = q.y();
  msg.transform.rotation.z = q.z();
  msg.transform.rotation.w = q.w();
  return msg;
}

}  // namespace tag_amcl
