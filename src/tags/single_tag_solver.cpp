#include "tag_amcl/tags/single_tag_solver.h"

#include <cmath>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/tags/pose_covariance_propagation.h"

namespace tag_amcl {

namespace {

// Eq. 15: measurement (x, y, normal yaw) of the tag in base_link -> base in map.
Pose2 SingleTagPose(const Pose2& tag_in_map, const Eigen::VectorXd& tag_in_base) {
  return tag_in_map * Pose2(tag_in_base[0], tag_in_base[1], tag_in_base[2]).inverse();
}

}  // namespace

TagPoseSolution SolveSingleTag(const TagObservation& observation, const TagMapEntry& tag_in_map,
                               const TagSolverParams& params) {
  const std::string name = "tag " + std::to_string(observation.id);
  if (!observation.position_in_base.allFinite() || !std::isfinite(observation.normal_yaw_in_base)) {
    return TagPoseSolution::Refuse(name + ": measured position or normal yaw is not finite");
  }
  if (!tag_in_map.poseInMap().isFinite()) {
    return TagPoseSolution::Refuse(name + ": map pose is not finite");
  }
  const double range = observation.range();
  if (range > params.max_range) {
    return TagPoseSolution::Refuse(name + " at range " + FormatNumber(range) +
                                   " m is beyond max_range (" + FormatNumber(params.max_range) +
                                   " m)");
  }
  Eigen::VectorXd measurement(3);
  measurement << observation.position_in_base.x(), observation.position_in_base.y(),
      observation.normal_yaw_in_base;
  const Pose2 map_pose = tag_in_map.poseInMap();
  const auto solve = [&](const Eigen::VectorXd& m) { return SingleTagPose(map_pose, m); };

  TagPoseSolution solution;
  solution.ok = true;
  solution.base_in_map = solve(measurement);
  const double sigma = params.positionSigma(range, observation.incidence);
  Eigen::VectorXd variances(3);
  variances << sigma * sigma, sigma * sigma, params.normal_yaw_sigma * params.normal_yaw_sigma;
  solution.covariance = PropagatePoseCovariance(solve, measurement, variances);
  solution.used_ids = {observation.id};
  return solution;
}

}  // namespace tag_amcl
