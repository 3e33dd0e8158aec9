#include "tag_amcl/filter/kidnap_monitor.h"

#include <algorithm>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

std::vector<std::string> ValidateKidnapMonitorParams(const KidnapMonitorParams& p) {
  std::vector<std::string> errors;
  if (p.persistence < 1) {
    errors.push_back("kidnap_persistence (" + std::to_string(p.persistence) + ") must be >= 1");
  }
  if (!(p.kidnapped_sigma_xy > 0.0)) {
    errors.push_back("kidnapped_sigma_xy (" + FormatNumber(p.kidnapped_sigma_xy) + ") must be > 0 m");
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

void KidnapMonitor::reset() {
  spread_count_ = fit_count_ = ratio_count_ = 0;
  reason_.clear();
}

bool KidnapMonitor::update(const KidnapEvidence& e) {
  if (!params_.enabled) return false;
  const double spread = std::max(e.sigma_x, e.sigma_y);
  spread_count_ = spread > params_.kidnapped_sigma_xy ? spread_count_ + 1 : 0;
  fit_count_ = params_.min_scan_fit > 0.0 && e.scan_fit < params_.min_scan_fit ? fit_count_ + 1 : 0;
  const bool ratio_on = params_.min_evidence_ratio > 0.0 && e.w_slow > 0.0;
  ratio_count_ = ratio_on && e.w_fast / e.w_slow < params_.min_evidence_ratio ? ratio_count_ + 1 : 0;

  const std::string held = " for " + std::to_string(params_.persistence) + " updates";
  if (spread_count_ >= params_.persistence) {
    reason_ = "particle spread " + FormatNumber(spread) + " m > kidnapped_sigma_xy " +
              FormatNumber(params_.kidnapped_sigma_xy) + " m" + held;
  } else if (fit_count_ >= params_.persistence) {
    reason_ = "only " + FormatNumber(100.0 * e.scan_fit) + " % of the beams fit the map at the estimate (< " +
              FormatNumber(100.0 * params_.min_scan_fit) + " %)" + held;
  } else if (ratio_count_ >= params_.persistence) {
    reason_ = "w_fast / w_slow " + FormatNumber(e.w_fast / e.w_slow) + " < kidnap_min_evidence_ratio " +
              FormatNumber(params_.min_evidence_ratio) + held;
  } else {
    return false;
  }
  spread_count_ = fit_count_ = ratio_count_ = 0;
  return true;
}

}  // namespace tag_amcl
