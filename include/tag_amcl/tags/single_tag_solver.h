#pragma once
// Robot pose from one tag's full measured pose (paper 000, §3.3, eqs. 13-15):
//   T_map^base = T_map^tag * (T_base^tag)^-1,
// with T_map^tag the tag's map pose (x, y, yaw of its normal) and T_base^tag
// its measured floor-plane pose in base_link. Kept for comparison with the
// dual-tag solver: an error eps in the measured normal yaw moves the position
// by about range * eps (eq. 17).

#include "tag_amcl/tags/tag_map.h"
#include "tag_amcl/tags/tag_observation.h"
#include "tag_amcl/tags/tag_pose_solution.h"
#include "tag_amcl/tags/tag_solver_params.h"

namespace tag_amcl {

// Refuses non-finite input (position or normal yaw) and a tag beyond
// params.max_range. Covariance: isotropic position noise sigma(range, incidence) and
// params.normal_yaw_sigma on the normal yaw, propagated through eq. 15.
TagPoseSolution SolveSingleTag(const TagObservation& observation, const TagMapEntry& tag_in_map,
                               const TagSolverParams& params = TagSolverParams());

}  // namespace tag_amcl
