#pragma once
// Parameters shared by the tag pose solvers: the per-tag position noise
// model, gating thresholds and RANSAC settings.

#include <string>
#include <vector>

namespace tag_amcl {

struct TagSolverParams {
  // Per-tag isotropic position noise of a detected tag centre in base_link:
  // sigma(range) = position_sigma_base + position_sigma_per_m * range.
  double position_sigma_base = 0.01;     // m
  double position_sigma_per_m = 0.005;   // m per m of range
  // Growth with the incidence angle theta between the tag's normal and the
  // line of sight: sigma is multiplied by
  // 1 + position_sigma_incidence_gain * (1 / cos(theta) - 1)
  // (theta clamped to position_sigma_max_incidence).
  double position_sigma_incidence_gain = 0.0;
  double position_sigma_max_incidence = 1.3;  // rad (~75 deg)
  // Noise of the measured normal yaw of one tag (single-tag solver only), rad.
  double normal_yaw_sigma = 0.035;       // ~2 deg
  // Tags farther than this from base_link are not used, m.
  double max_range = 8.0;
  // A pair whose map baseline is shorter than this is refused, m.
  double min_baseline = 0.2;
  // A pair whose observed baseline differs from its map baseline by more
  // than this is refused (wrong id, moved tag, misdetection), m.
  double baseline_tolerance = 0.1;
  // RANSAC (three or more tags): a tag is an inlier of a pair's hypothesis
  // when its residual |R p + t - m| is at most this, m.
  double inlier_distance = 0.1;
  // Pairs drawn at most; when there are no more pairs than this, every pair
  // is tried (deterministic).
  int ransac_max_iterations = 100;

  // Grows with 1 / cos(incidence) (a tag seen obliquely is foreshortened);
  // incidence in rad, 0 = head-on. Constants to be fitted (issue 4, item 3).
  double positionSigma(double range, double incidence = 0.0) const;
};

// Messages naming field, value and rule; empty when the parameters are valid.
std::vector<std::string> ValidateTagSolverParams(const TagSolverParams& params);

}  // namespace tag_amcl
