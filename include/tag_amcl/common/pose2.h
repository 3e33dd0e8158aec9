#pragma once
// A rigid transform / pose in the plane (SE(2)): translation in metres, yaw in
// radians (REP-103: x forward, y left, yaw counter-clockwise).

#include <cmath>

#include "tag_amcl/common/angles.h"

namespace tag_amcl {

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;

  Pose2() = default;
  Pose2(double x_in, double y_in, double yaw_in) : x(x_in), y(y_in), yaw(yaw_in) {}

  // Composition: (*this) ∘ other, i.e. `other` expressed in this pose's frame
  // moved into the parent frame.
  Pose2 operator*(const Pose2& other) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * other.x - s * other.y, y + s * other.x + c * other.y,
            NormalizeAngle(yaw + other.yaw)};
  }

  Pose2 inverse() const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {-c * x - s * y, s * x - c * y, NormalizeAngle(-yaw)};
  }

  // Transforms a point given in this pose's frame into the parent frame.
  void transformPoint(double px, double py, double* out_x, double* out_y) const {
    const double c = std::cos(yaw), s = std::sin(yaw);
    *out_x = x + c * px - s * py;
    *out_y = y + s * px + c * py;
  }

  bool isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw); }
};

// Relative motion from `from` to `to` expressed in the frame of `from`.
inline Pose2 Between(const Pose2& from, const Pose2& to) { return from.inverse() * to; }

}  // namespace tag_amcl
