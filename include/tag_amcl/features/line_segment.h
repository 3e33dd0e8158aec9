#pragma once
// A wall seen as a straight line segment, in the normal form of the second
// paper (Siemiątkowska, eq. 2): x cos(alpha) + y sin(alpha) = c.
//
// Lines here are *oriented*: the normal (cos alpha, sin alpha) points from the
// free side (where the observer is) into the obstacle. A laser sees a wall
// only from its free side, so the orientation is known and a scan line is
// never matched to the back face of a wall; for an observer at the frame's
// origin c > 0 is its distance to the line. (The paper keeps c >= 0 and
// alpha in [0, 2 pi), which is the same thing for an observer at the origin.)

#include <Eigen/Core>
#include <cmath>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct LineSegment {
  double alpha = 0.0;  // rad, direction of the normal, in [-pi, pi)
  double c = 0.0;      // m, x cos(alpha) + y sin(alpha) on the line: the distance when the origin is on the free side
  // Endpoints: the extreme inliers projected onto the line.
  Eigen::Vector2d start = Eigen::Vector2d::Zero();
  Eigen::Vector2d end = Eigen::Vector2d::Zero();
  int inlier_count = 0;
  double rms_residual = 0.0;  // m, perpendicular residual of the inliers
  // Covariance of (alpha, c) from the regression (rad^2, m^2, rad m).
  double var_alpha = 0.0;
  double var_c = 0.0;
  double cov_alpha_c = 0.0;

  Eigen::Vector2d normal() const { return {std::cos(alpha), std::sin(alpha)}; }
  // Unit vector along the line (normal turned by +90 degrees).
  Eigen::Vector2d direction() const { return {-std::sin(alpha), std::cos(alpha)}; }
  Eigen::Vector2d midpoint() const { return 0.5 * (start + end); }
  double length() const { return (end - start).norm(); }
  // Signed perpendicular distance of p to the line (> 0 behind the wall face).
  double signedDistance(const Eigen::Vector2d& p) const { return p.dot(normal()) - c; }
};

// The same segment with its coordinates moved from frame A to frame B, given
// `a_in_b` (pose of frame A in frame B). The covariance is carried over
// exactly: alpha shifts by the rotation, c by the translation's projection
// onto the normal, so var(c) picks up the alpha term.
inline LineSegment TransformLine(const LineSegment& line, const Pose2& a_in_b) {
  LineSegment out = line;
  out.alpha = NormalizeAngle(line.alpha + a_in_b.yaw);
  const double ca = std::cos(out.alpha), sa = std::sin(out.alpha);
  out.c = line.c + a_in_b.x * ca + a_in_b.y * sa;
  a_in_b.transformPoint(line.start.x(), line.start.y(), &out.start.x(), &out.start.y());
  a_in_b.transformPoint(line.end.x(), line.end.y(), &out.end.x(), &out.end.y());
  // c_b = c_a + t . n(alpha_b): an error in alpha moves c_b by k = t . n'(alpha_b).
  const double k = -a_in_b.x * sa + a_in_b.y * ca;
  out.var_c = line.var_c + 2.0 * k * line.cov_alpha_c + k * k * line.var_alpha;
  out.cov_alpha_c = line.cov_alpha_c + k * line.var_alpha;
  return out;
}

}  // namespace tag_amcl
