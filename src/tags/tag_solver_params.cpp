#include "tag_amcl/tags/tag_solver_params.h"

#include <cmath>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

double TagSolverParams::positionSigma(double range, double incidence) const {
  const double at_range = position_sigma_base + range * (position_sigma_per_m + range * position_sigma_per_m2);
  return at_range * (1.0 + position_sigma_incidence_gain * (1.0 - std::cos(incidence)));
}

std::vector<std::string> ValidateTagSolverParams(const TagSolverParams& p) {
  std::vector<std::string> errors;
  auto positive = [&](const char* name, double v, bool allow_zero) {
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0)) {
      errors.push_back(std::string("tags.") + name + " (" + FormatNumber(v) + ") must be " +
                       (allow_zero ? ">= 0" : "> 0"));
    }
  };
  positive("position_sigma_base", p.position_sigma_base, false);
  positive("position_sigma_per_m", p.position_sigma_per_m, true);
  positive("position_sigma_per_m2", p.position_sigma_per_m2, true);
  if (!std::isfinite(p.position_sigma_incidence_gain) || p.position_sigma_incidence_gain <= -1.0) {
    errors.push_back("tags.position_sigma_incidence_gain (" + FormatNumber(p.position_sigma_incidence_gain) +
                     ") must be > -1");
  }
  positive("normal_yaw_sigma", p.normal_yaw_sigma, false);
  positive("max_range", p.max_range, false);
  positive("min_baseline", p.min_baseline, false);
  positive("baseline_tolerance", p.baseline_tolerance, false);
  positive("inlier_distance", p.inlier_distance, false);
  if (p.ransac_max_iterations < 1) {
    errors.push_back("tags.ransac_max_iterations (" + std::to_string(p.ransac_max_iterations) +
                     ") must be >= 1");
  }
  return errors;
}

}  // namespace tag_amcl
