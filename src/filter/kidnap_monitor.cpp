#include "tag_amcl/filter/kidnap_monitor.h"

#include <algorithm>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

std::vector<std::string> ValidateKidnapMonitorParams(const KidnapMonitorParams& p) {
  std::vector<std::string> errors;
  if (p.persistence < 1) {
    errors.push_back("kidnap_persistence (" + std::to_string(p.persistence) + ") must be >= 1");
  }
  if (!(p.persistence_distance >= 0.0) || !std::isfinite(p.persistence_distance)) {
    errors.push_back("kidnap_persistence_distance (" + FormatNumber(p.persistence_distance) +
                     ") must be >= 0 m");
  }
  if (!(p.persistence_rotation >= 0.0) || !std::isfinite(p.persistence_rotation)) {
    errors.push_back("kidnap_persistence_rotation (" + FormatNumber(p.persistence_rotation) +
                     ") must be >= 0 rad");
  }
  if (!(p.kidnapped_sigma_xy > 0.0)) {
    errors.push_back("kidnapped_sigma_xy (" + FormatNumber(p.kidnapped_sigma_xy) + ") must be > 0 m");
  }
  if (!(p.max_scan_conflict > 0.0 && p.max_scan_conflict <= 1.0)) {
    errors.push_back("kidnap_max_scan_conflict (" + FormatNumber(p.max_scan_conflict) +
                     ") must be in (0, 1] (1 disables)");
  }
  if (!(p.min_scan_support >= 0.0 && p.min_scan_support <= 1.0)) {
    errors.push_back("kidnap_min_scan_support (" + FormatNumber(p.min_scan_support) + ") must be in [0, 1]");
  }
  if (!(p.min_scan_fit >= 0.0 && p.min_scan_fit <= 1.0)) {
    errors.push_back("kidnap_min_scan_fit (" + FormatNumber(p.min_scan_fit) + ") must be in [0, 1]");
  }
  if (!(p.scan_fit_distance > 0.0)) {
    errors.push_back("kidnap_scan_fit_distance (" + FormatNumber(p.scan_fit_distance) +
                     ") must be > 0 m");
  }
  if (!(p.min_evidence_ratio >= 0.0)) {
    errors.push_back("kidnap_min_evidence_ratio (" + FormatNumber(p.min_evidence_ratio) +
                     ") must be >= 0");
  }
  if (p.kidnap_seed_count < 1) {
    errors.push_back("kidnap_seed_count (" + std::to_string(p.kidnap_seed_count) + ") must be >= 1");
  }
  if (!std::isfinite(p.kidnap_fallback_timeout)) {
    errors.push_back("kidnap_fallback_timeout must be finite (<= 0 disables the fallback)");
  }
  return errors;
}

void Persistence::update(bool held, bool unknown, double travelled, double rotated) {
  if (unknown) return;
  if (!held) {
    reset();
    return;
  }
  ++count_;
  distance_ += std::fabs(travelled);
  rotation_ += std::fabs(rotated);
}

bool KidnapMonitor::seedFarFromEstimate() {
  near_seeds_in_row_ = 0;
  ++far_seeds_in_row_;
  return params_.enabled && far_seeds_in_row_ >= params_.kidnap_seed_count;
}

bool KidnapMonitor::seedNearEstimate() {
  far_seeds_in_row_ = 0;
  return ++near_seeds_in_row_ >= params_.kidnap_seed_count;
}

void KidnapMonitor::reset() {
  spread_.reset();
  conflict_.reset();
  fit_.reset();
  ratio_.reset();
  clear_.reset();
  reason_.clear();
}

std::string KidnapMonitor::held() const {
  return " for " + std::to_string(params_.persistence) + " updates and " +
         FormatNumber(params_.persistence_distance) + " m (or " +
         FormatNumber(params_.persistence_rotation) + " rad)";
}

bool KidnapMonitor::update(const KidnapEvidence& e) {
  if (!params_.enabled) return false;
  const double spread = std::max(e.sigma_x, e.sigma_y);
  spread_.update(spread > params_.kidnapped_sigma_xy, false, e.travelled, e.rotated);
  conflict_.update(e.scan_conflict > params_.max_scan_conflict, !scanVerdict(e), e.travelled, e.rotated);
  fit_.update(params_.min_scan_fit > 0.0 && e.scan_fit < params_.min_scan_fit, false, e.travelled, e.rotated);
  const bool ratio_on = params_.min_evidence_ratio > 0.0 && e.w_slow > 0.0;
  ratio_.update(ratio_on && e.w_fast / e.w_slow < params_.min_evidence_ratio, false, e.travelled,
                e.rotated);

  if (reached(spread_)) {
    reason_ = "particle spread " + FormatNumber(spread) + " m > kidnapped_sigma_xy " +
              FormatNumber(params_.kidnapped_sigma_xy) + " m" + held();
  } else if (reached(conflict_)) {
    reason_ = FormatNumber(100.0 * e.scan_conflict) +
              " % of the beams that reach the map pass through mapped walls at the estimate (> " +
              FormatNumber(100.0 * params_.max_scan_conflict) + " %)" + held();
  } else if (reached(fit_)) {
    reason_ = "only " + FormatNumber(100.0 * e.scan_fit) + " % of the beams fit the map at the estimate (< " +
              FormatNumber(100.0 * params_.min_scan_fit) + " %)" + held();
  } else if (reached(ratio_)) {
    reason_ = "w_fast / w_slow " + FormatNumber(e.w_fast / e.w_slow) + " < kidnap_min_evidence_ratio " +
              FormatNumber(params_.min_evidence_ratio) + held();
  } else {
    return false;
  }
  const std::string reason = reason_;
  reset();
  reason_ = reason;
  return true;
}

bool KidnapMonitor::cleared(const KidnapEvidence& e) {
  const double spread = std::max(e.sigma_x, e.sigma_y);
  const bool ratio_low = params_.min_evidence_ratio > 0.0 && e.w_slow > 0.0 &&
                         e.w_fast / e.w_slow < params_.min_evidence_ratio;
  const bool bad = spread > params_.kidnapped_sigma_xy ||
                   (scanVerdict(e) && e.scan_conflict > params_.max_scan_conflict) ||
                   (params_.min_scan_fit > 0.0 && e.scan_fit < params_.min_scan_fit) || ratio_low;
  // The scan must say so: a scan without verdict neither clears nor resets.
  clear_.update(!bad, params_.max_scan_conflict < 1.0 && !scanVerdict(e), e.travelled, e.rotated);
  if (!reached(clear_)) return false;
  reason_ = "the scan fits the map at the tracked pose again (" + FormatNumber(100.0 * e.scan_conflict) +
            " % of the beams through mapped walls, spread " + FormatNumber(spread) + " m)" + held() +
            ": kidnap suspicion cleared";
  clear_.reset();
  return true;
}

}  // namespace tag_amcl
