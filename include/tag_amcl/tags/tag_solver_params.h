#pragma once
// Parameters shared by the tag pose solvers: the per-tag position noise
// model, gating thresholds and RANSAC settings.

#include <string>
#include <vector>

namespace tag_amcl {

struct TagSolverParams {
  // Per-tag isotropic position noise of a detected tag centre in base_link,
  // range r (m, floor plane) and incidence theta (rad, 0 = head-on):
  //   sigma = (position_sigma_base + position_sigma_per_m r + position_sigma_per_m2 r^2)
  //           * (1 + position_sigma_incidence_gain (1 - cos theta)).
  // Fitted (docs/tags.md, "Noise model") to the error along the line of
  // sight of 1257 tag views on rendered C920 frames (0.16 m tags, 1-5 m,
  // 0-60 deg, the shipped detector settings: quad_decimate 1.5, quad_sigma
  // 0.8, corners refined by the pattern alignment): 0.010 mm + 0 r +
  // 0.408 mm r^2, gain 0.51; the rendered error is 4.5x below the real
  // rotation series' (same apparent tag size), so the constants here are the
  // rendered ones times 4.5, rounded
  // (tools/fit_tag_noise.py samples.csv --rotation-series rotation.csv):
  // 2 mm at 1 m, 17 mm at 3 m, 48 mm at 5 m head-on, a quarter more at
  // 60 deg. Depth error of a 4-corner pose grows as r^2 (apparent size ~
  // 1/r, depth ~ r), and with the incidence (the tag's image narrows). The
  // error across the line of sight is ~50x smaller: isotropic is
  // conservative there.
  double position_sigma_base = 0.00005;      // m (fit at its 0.01 mm bound; > 0 keeps weights finite)
  double position_sigma_per_m = 0.0;         // m per m of range (fit: 0)
  double position_sigma_per_m2 = 0.0019;     // m per m^2 of range
  double position_sigma_incidence_gain = 0.5;  // > -1 (sigma stays positive at 90 deg)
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

  // The model above; `incidence` in rad (its absolute value is used).
  double positionSigma(double range, double incidence = 0.0) const;
};

// Messages naming field, value and rule; empty when the parameters are valid.
std::vector<std::string> ValidateTagSolverParams(const TagSolverParams& params);

}  // namespace tag_amcl
