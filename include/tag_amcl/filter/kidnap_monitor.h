#pragma once
// Decides, after each filter update while TRACKING, whether the robot has
// been kidnapped (carried away, or the filter locked onto a wrong pose).
// Evidence, each of which must hold for `persistence` updates in a row:
//   - spread: the set's sigma_x or sigma_y above kidnapped_sigma_xy (the
//     paper's variance test: particles scatter once the scan stops fitting);
//   - scan fit: fewer than min_scan_fit of the beams end within
//     scan_fit_distance of an obstacle when cast from the estimate (a filter
//     that converged on the wrong pose has a small spread: the fit sees it);
//   - evidence ratio: w_fast / w_slow below min_evidence_ratio (only with
//     amcl's recovery averages on).
// Tag seeds that disagree with the estimate (Localizer's Mahalanobis gate)
// declare KIDNAPPED at once after kidnap_seed_count in a row; the Localizer
// counts those, the monitor only compares.

#include <cmath>
#include <string>
#include <vector>

namespace tag_amcl {

struct KidnapMonitorParams {
  bool enabled = true;                   // ~kidnap_detection
  int persistence = 3;                   // updates a condition must hold
  double kidnapped_sigma_xy = 0.5;       // m
  // Fraction of beams, 0 disables the test. 0.6: a kidnap to a place without
  // tags in view kept a fit of 0.36-0.52 in the factory (0.35 missed it),
  // while nominal driving never went below 0.967 in 30 simulated minutes
  // and the real Intel and ACES logs never below 0.73 (docs/experiments.md).
  double min_scan_fit = 0.6;
  double scan_fit_distance = 0.25;       // m
  double min_evidence_ratio = 0.0;       // w_fast / w_slow, 0 disables the test
  int kidnap_seed_count = 2;             // inconsistent seeds in a row
  // s in KIDNAPPED without any tag seed before uniform global localization;
  // <= 0: never fall back.
  double kidnap_fallback_timeout = 10.0;
};

std::vector<std::string> ValidateKidnapMonitorParams(const KidnapMonitorParams& params);

struct KidnapEvidence {
  double sigma_x = 0.0, sigma_y = 0.0;   // m, whole-set spread after the update
  double scan_fit = 1.0;                 // fraction of beams that fit at the estimate
  double w_slow = 0.0, w_fast = 0.0;     // recovery averages (0 when off)
};

class KidnapMonitor {
 public:
  explicit KidnapMonitor(const KidnapMonitorParams& params) : params_(params) {}

  // One filter update while TRACKING; true when the robot is now believed
  // kidnapped (reason() says why).
  bool update(const KidnapEvidence& evidence);
  // Called when tracking (re)starts: counters back to zero.
  void reset();

  const std::string& reason() const { return reason_; }
  const KidnapMonitorParams& params() const { return params_; }

 private:
  KidnapMonitorParams params_;
  int spread_count_ = 0, fit_count_ = 0, ratio_count_ = 0;
  std::string reason_;
};

}  // namespace tag_amcl
