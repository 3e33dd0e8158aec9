#include "tag_amcl/tags/dual_tag_solver.h"

#include <cmath>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/tags/pose_covariance_propagation.h"

namespace tag_amcl {

namespace {

Eigen::Vector2d MapPosition(const TagMapEntry& e) { return {e.x, e.y}; }

std::string TagName(const TagObservation& o) { return "tag " + std::to_string(o.id); }

}  // namespace

std::string CheckTagPair(const TagObservation& a, const TagMapEntry& a_in_map,
                         const TagObservation& b, const TagMapEntry& b_in_map,
                         const TagSolverParams& params) {
  const std::string pair = "tags " + std::to_string(a.id) + " and " + std::to_string(b.id);
  for (const TagObservation* o : {&a, &b}) {
    if (!o->position_in_base.allFinite()) {
      return TagName(*o) + ": measured position is not finite";
    }
  }
  if (!std::isfinite(a_in_map.x) || !std::isfinite(a_in_map.y) || !std::isfinite(b_in_map.x) ||
      !std::isfinite(b_in_map.y)) {
    return pair + ": map position is not finite";
  }
  if (a.id == b.id && a.family == b.family) {
    return pair + ": the same tag twice, two different tags are needed";
  }
  const double map_baseline = (MapPosition(b_in_map) - MapPosition(a_in_map)).norm();
  const double observed_baseline = (b.position_in_base - a.position_in_base).norm();
  if (map_baseline < 1e-9 || observed_baseline < 1e-9) {
    return pair + " are coincident (their " + (map_baseline < 1e-9 ? "map" : "observed") +
           " positions are less than 1e-9 m apart): the rotation is undetermined";
  }
  if (map_baseline < params.min_baseline) {
    return pair + ": map baseline " + FormatNumber(map_baseline) +
           " m is shorter than min_baseline (" + FormatNumber(params.min_baseline) + " m)";
  }
  for (const TagObservation* o : {&a, &b}) {
    if (o->range() > params.max_range) {
      return TagName(*o) + " at range " + FormatNumber(o->range()) + " m is beyond max_range (" +
             FormatNumber(params.max_range) + " m)";
    }
  }
  if (std::fabs(observed_baseline - map_baseline) > params.baseline_tolerance) {
    return pair + ": observed baseline " + FormatNumber(observed_baseline) +
           " m differs from the map baseline " + FormatNumber(map_baseline) + " m by more than " +
           FormatNumber(params.baseline_tolerance) + " m (wrong id, moved tag or misdetection)";
  }
  return "";
}

bool DualTagPose(const Eigen::Vector2d& a_in_base, const Eigen::Vector2d& b_in_base,
                 const Eigen::Vector2d& a_in_map, const Eigen::Vector2d& b_in_map,
                 Pose2* base_in_map) {
  // Eq. 8: t_m = R(alpha) t, here alpha is the rotation from the observed
  // baseline (base_link) to the map baseline, i.e. the robot's yaw.
  const Eigen::Vector2d observed = b_in_base - a_in_base;
  const Eigen::Vector2d mapped = b_in_map - a_in_map;
  const double cross = observed.x() * mapped.y() - observed.y() * mapped.x();
  const double dot = observed.dot(mapped);
  if (observed.squaredNorm() == 0.0 || mapped.squaredNorm() == 0.0) return false;
  // Eq. 10 takes alpha = acos(t_m . t), which loses the sign of the angle
  // (a robot turned by +a and by -a give the same dot product); atan2 of the
  // cross and dot products gives the signed angle over the whole circle.
  const double yaw = std::atan2(cross, dot);
  // Eqs. 11-12: O_M R = O_M T + R(alpha) (T_m -> R_m). The paper anchors at
  // T2; anchoring at the midpoint of the two tags is identical on exact
  // input and shares the position noise of both tags evenly.
  const Eigen::Vector2d mid_base = 0.5 * (a_in_base + b_in_base);
  const Eigen::Vector2d mid_map = 0.5 * (a_in_map + b_in_map);
  const double c = std::cos(yaw), s = std::sin(yaw);
  base_in_map->x = mid_map.x() - (c * mid_base.x() - s * mid_base.y());
  base_in_map->y = mid_map.y() - (s * mid_base.x() + c * mid_base.y());
  base_in_map->yaw = NormalizeAngle(yaw);
  return true;
}

TagPoseSolution SolveDualTag(const TagObservation& a, const TagMapEntry& a_in_map,
                             const TagObservation& b, const TagMapEntry& b_in_map,
                             const TagSolverParams& params) {
  const std::string problem = CheckTagPair(a, a_in_map, b, b_in_map, params);
  if (!problem.empty()) return TagPoseSolution::Refuse(problem);
  const Eigen::Vector2d a_map = MapPosition(a_in_map), b_map = MapPosition(b_in_map);
  const auto solve = [&](const Eigen::VectorXd& m) {
    Pose2 pose;
    DualTagPose({m[0], m[1]}, {m[2], m[3]}, a_map, b_map, &pose);
    return pose;
  };
  Eigen::VectorXd measurement(4);
  measurement << a.position_in_base, b.position_in_base;
  TagPoseSolution solution;
  solution.ok = true;
  solution.base_in_map = solve(measurement);
  const double sa = params.positionSigma(a.range(), a.incidence);
  const double sb = params.positionSigma(b.range(), b.incidence);
  Eigen::VectorXd variances(4);
  variances << sa * sa, sa * sa, sb * sb, sb * sb;
  solution.covariance = PropagatePoseCovariance(solve, measurement, variances);
  solution.used_ids = {a.id, b.id};
  return solution;
}

}  // namespace tag_amcl
