#pragma once
// Robot pose from all visible known tags: with two usable tags the dual-tag
// solver (dual_tag_solver.h); with three or more, RANSAC over pairs (each
// pair's dual-tag pose is a hypothesis, its inliers the tags whose residual
// |R p + t - m| is at most params.inlier_distance), then the closed-form
// weighted 2D rigid alignment (rigid_alignment_2d.h) over the inliers with
// weights 1 / sigma(range, incidence)^2.
//
// Covariance: sigma(range, incidence) propagated through the alignment, multiplied by
// max(1, chi2 / (2n - 3)) with chi2 = sum_i |residual_i|^2 / sigma_i^2 when
// more than two tags are used, so a fit worse than the noise model grows it.

#include <vector>

#include "tag_amcl/common/random.h"
#include "tag_amcl/tags/tag_map.h"
#include "tag_amcl/tags/tag_observation.h"
#include "tag_amcl/tags/tag_pose_solution.h"
#include "tag_amcl/tags/tag_solver_params.h"

namespace tag_amcl {

// Observations of tags not in `tag_map` are ignored; observations that are
// not finite, beyond params.max_range or repeated are listed in
// rejected_ids, as are RANSAC outliers. `rng` draws the pairs only when there
// are more pairs than params.ransac_max_iterations (otherwise every pair is
// tried).
TagPoseSolution SolveMultiTag(const std::vector<TagObservation>& observations,
                              const TagMap& tag_map, const TagSolverParams& params, Rng& rng);

}  // namespace tag_amcl
