#pragma once
// One detected tag as the solvers see it: its centre projected onto the
// floor plane in base_link and, for the single-tag solver, the yaw of its
// normal (pointing out of the face) in base_link.

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <string>

namespace tag_amcl {

struct TagObservation {
  int id = 0;
  std::string family = "tag36h11";
  Eigen::Vector2d position_in_base = Eigen::Vector2d::Zero();  // m, x forward, y left
  // rad, yaw of the tag's outward normal in base_link; NaN when not measured
  // (the dual and multi-tag solvers never use it).
  double normal_yaw_in_base = std::numeric_limits<double>::quiet_NaN();
  // m, the tag centre in base_link before projection onto the floor (z: its
  // height); zero when the observation was not made from an image.
  Eigen::Vector3d center_in_base = Eigen::Vector3d::Zero();
  // rad, angle between the tag's normal and the line of sight from the
  // camera to the tag centre (0 = seen head-on); feeds the noise model.
  double incidence = 0.0;

  double range() const { return position_in_base.norm(); }
};

}  // namespace tag_amcl
