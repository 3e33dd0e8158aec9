#include "tag_amcl/tags/multi_tag_solver.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/tags/dual_tag_solver.h"
#include "tag_amcl/tags/pose_covariance_propagation.h"
#include "tag_amcl/tags/rigid_alignment_2d.h"

namespace tag_amcl {

namespace {

struct Candidate {
  const TagObservation* observation;
  const TagMapEntry* entry;
  Eigen::Vector2d in_map;
};

}  // namespace

TagPoseSolution SolveMultiTag(const std::vector<TagObservation>& observations,
                              const TagMap& tag_map, const TagSolverParams& params, Rng& rng) {
  std::vector<Candidate> candidates;
  std::vector<int> rejected;
  std::vector<std::string> reasons;
  std::set<std::pair<std::string, int>> seen;
  for (const TagObservation& o : observations) {
    const TagMapEntry* entry = tag_map.find(o.id, o.family);
    if (!entry) continue;
    const std::string name = "tag " + std::to_string(o.id);
    if (!seen.insert({o.family, o.id}).second) {
      rejected.push_back(o.id);
      reasons.push_back(name + " seen more than once");
    } else if (!o.position_in_base.allFinite()) {
      rejected.push_back(o.id);
      reasons.push_back(name + ": measured position is not finite");
    } else if (o.range() > params.max_range) {
      rejected.push_back(o.id);
      reasons.push_back(name + " at range " + FormatNumber(o.range()) +
                        " m is beyond max_range (" + FormatNumber(params.max_range) + " m)");
    } else {
      candidates.push_back({&o, entry, Eigen::Vector2d(entry->x, entry->y)});
    }
  }
  auto refuse = [&](const std::string& why) {
    TagPoseSolution s = TagPoseSolution::Refuse(why);
    s.rejected_ids = rejected;
    return s;
  };
  if (candidates.size() < 2) {
    std::string why = std::to_string(candidates.size()) +
                      " usable known tag(s): the positions of at least two are needed";
    for (const std::string& r : reasons) why += "; " + r;
    return refuse(why);
  }
  if (candidates.size() == 2) {
    TagPoseSolution s = SolveDualTag(*candidates[0].observation, *candidates[0].entry,
                                     *candidates[1].observation, *candidates[1].entry, params);
    s.rejected_ids.insert(s.rejected_ids.end(), rejected.begin(), rejected.end());
    if (!s.ok) {
      s.rejected_ids.push_back(candidates[0].observation->id);
      s.rejected_ids.push_back(candidates[1].observation->id);
    }
    return s;
  }

  // RANSAC over pairs.
  const size_t n = candidates.size();
  std::vector<std::pair<size_t, size_t>> pairs;
  const size_t pair_count = n * (n - 1) / 2;
  if (pair_count <= static_cast<size_t>(params.ransac_max_iterations)) {
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
    }
  } else {
    for (int k = 0; k < params.ransac_max_iterations; ++k) {
      const size_t i = rng.uniformIndex(static_cast<uint32_t>(n));
      size_t j = rng.uniformIndex(static_cast<uint32_t>(n - 1));
      if (j >= i) ++j;
      pairs.emplace_back(std::min(i, j), std::max(i, j));
    }
  }
  std::vector<size_t> best_inliers;
  double best_residual_sum = 0.0;
  std::string first_problem;
  for (const auto& [i, j] : pairs) {
    const Candidate& a = candidates[i];
    const Candidate& b = candidates[j];
    const std::string problem = CheckTagPair(*a.observation, *a.entry, *b.observation, *b.entry,
                                             params);
    if (!problem.empty()) {
      if (first_problem.empty()) first_problem = problem;
      continue;
    }
    Pose2 hypothesis;
    if (!DualTagPose(a.observation->position_in_base, b.observation->position_in_base, a.in_map,
                     b.in_map, &hypothesis)) {
      continue;
    }
    std::vector<size_t> inliers;
    double residual_sum = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const double r =
          AlignmentResidual(hypothesis, candidates[k].observation->position_in_base,
                            candidates[k].in_map);
      if (r <= params.inlier_distance) {
        inliers.push_back(k);
        residual_sum += r;
      }
    }
    if (inliers.size() > best_inliers.size() ||
        (inliers.size() == best_inliers.size() && residual_sum < best_residual_sum)) {
      best_inliers = inliers;
      best_residual_sum = residual_sum;
    }
  }
  if (best_inliers.size() < 2) {
    return refuse("no pair of the " + std::to_string(n) + " tags passes gating" +
                  (first_problem.empty() ? std::string() : " (e.g. " + first_problem + ")"));
  }

  // Weighted closed-form alignment over the inliers.
  const size_t m = best_inliers.size();
  std::vector<Eigen::Vector2d> in_map(m);
  std::vector<double> weights(m), sigmas(m);
  Eigen::VectorXd measurement(2 * m), variances(2 * m);
  for (size_t k = 0; k < m; ++k) {
    const Candidate& c = candidates[best_inliers[k]];
    in_map[k] = c.in_map;
    sigmas[k] = params.positionSigma(c.observation->range(), c.observation->incidence);
    weights[k] = 1.0 / (sigmas[k] * sigmas[k]);
    measurement.segment<2>(2 * k) = c.observation->position_in_base;
    variances.segment<2>(2 * k).setConstant(sigmas[k] * sigmas[k]);
  }
  const auto solve = [&](const Eigen::VectorXd& z) {
    std::vector<Eigen::Vector2d> in_base(m);
    for (size_t k = 0; k < m; ++k) in_base[k] = z.segment<2>(2 * k);
    Pose2 pose;
    AlignPoints2D(in_base, in_map, weights, &pose);
    return pose;
  };
  TagPoseSolution solution;
  solution.ok = true;
  solution.base_in_map = solve(measurement);
  solution.covariance = PropagatePoseCovariance(solve, measurement, variances);
  double chi2 = 0.0, squared_sum = 0.0;
  for (size_t k = 0; k < m; ++k) {
    const double r = AlignmentResidual(solution.base_in_map, measurement.segment<2>(2 * k),
                                       in_map[k]);
    chi2 += r * r / (sigmas[k] * sigmas[k]);
    squared_sum += r * r;
  }
  solution.rms_residual = std::sqrt(squared_sum / m);
  if (m > 2) {
    const double dof = 2.0 * m - 3.0;
    solution.covariance *= std::max(1.0, chi2 / dof);
  }
  std::vector<bool> used(n, false);
  for (size_t k : best_inliers) {
    used[k] = true;
    solution.used_ids.push_back(candidates[k].observation->id);
  }
  solution.rejected_ids = rejected;
  for (size_t k = 0; k < n; ++k) {
    if (!used[k]) solution.rejected_ids.push_back(candidates[k].observation->id);
  }
  return solution;
}

}  // namespace tag_amcl
