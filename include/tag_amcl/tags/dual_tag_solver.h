#pragma once
// Robot pose from the positions of two known tags only (paper 000, §3.2,
// eqs. 5-12): the rotation alpha that turns the observed baseline
// T2,m -> T3,m into the map baseline T2 -> T3 (eqs. 8-10), then the
// translation that lays the observed tags onto the map tags (eqs. 11-12).
// The tags' measured orientations are never used, which is the point of the
// paper: a position error of a few millimetres gives a yaw error of
// (error / baseline) instead of the single tag's normal-yaw error times range.

#include <string>

#include "tag_amcl/tags/tag_map.h"
#include "tag_amcl/tags/tag_observation.h"
#include "tag_amcl/tags/tag_pose_solution.h"
#include "tag_amcl/tags/tag_solver_params.h"

namespace tag_amcl {

// Gating of one pair; "" when the pair may be used, else the reason: a
// non-finite position, the same tag twice, coincident tags, a map baseline
// shorter than params.min_baseline, a tag beyond params.max_range, or an
// observed baseline that differs from the map baseline by more than
// params.baseline_tolerance.
std::string CheckTagPair(const TagObservation& a, const TagMapEntry& a_in_map,
                         const TagObservation& b, const TagMapEntry& b_in_map,
                         const TagSolverParams& params);

// The dual-tag pose without gating or covariance (exact input in, exact pose
// out); `ok` false only when a baseline has zero length.
bool DualTagPose(const Eigen::Vector2d& a_in_base, const Eigen::Vector2d& b_in_base,
                 const Eigen::Vector2d& a_in_map, const Eigen::Vector2d& b_in_map,
                 Pose2* base_in_map);

// Gated dual-tag solution with the covariance of isotropic tag position noise
// sigma(range, incidence) (TagSolverParams::positionSigma) propagated through the solver.
TagPoseSolution SolveDualTag(const TagObservation& a, const TagMapEntry& a_in_map,
                             const TagObservation& b, const TagMapEntry& b_in_map,
                             const TagSolverParams& params = TagSolverParams());

}  // namespace tag_amcl
