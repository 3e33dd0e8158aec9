#pragma once
// What every tag pose solver returns: the robot pose in the map with its
// (x, y, yaw) covariance, or a refusal with the reason in words.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct TagPoseSolution {
  bool ok = false;
  std::string why_not;  // set when !ok: why no pose was computed
  Pose2 base_in_map;
  // Covariance of (x [m], y [m], yaw [rad]) of base_in_map.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::vector<int> used_ids;      // tags the pose was computed from
  std::vector<int> rejected_ids;  // tags seen and known but left out (range, gating, RANSAC)
  double rms_residual = 0.0;      // m, over the used tags (0 for one or two tags)

  static TagPoseSolution Refuse(const std::string& reason) {
    TagPoseSolution s;
    s.ok = false;
    s.why_not = reason;
    return s;
  }
};

}  // namespace tag_amcl
