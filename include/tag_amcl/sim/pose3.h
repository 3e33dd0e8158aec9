#pragma once
// A 3D pose written the way scenario files and URDFs write it: translation in
// metres and roll, pitch, yaw in radians with ROS's convention
// R = Rz(yaw) * Ry(pitch) * Rx(roll) (tf2::Matrix3x3::setRPY). Mount poses of
// the simulated sensors (`laser_in_base`, `camera_in_base`) use it.

#include <Eigen/Geometry>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct Pose3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;

  Eigen::Isometry3d toIsometry() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    t.translation() = Eigen::Vector3d(x, y, z);
    return t;
  }

  bool isFinite() const {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(roll) &&
           std::isfinite(pitch) && std::isfinite(yaw);
  }
};

// A planar pose as a 3D transform (z = 0, rotation about z only).
inline Eigen::Isometry3d ToIsometry3(const Pose2& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.x, pose.y, 0.0);
  return t;
}

// The rotation from a REP-103 body frame (camera_link: x forward, y left,
// z up) to its optical frame (z forward, x right, y down), i.e. the
// `camera_link -> camera_optical_frame` transform every ROS camera driver
// publishes (rpy = -pi/2, 0, -pi/2).
inline Eigen::Isometry3d OpticalFrameInBodyFrame() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << 0, 0, 1,   //
      -1, 0, 0,            //
      0, -1, 0;
  return t;
}

}  // namespace tag_amcl
