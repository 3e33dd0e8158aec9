#include "tag_amcl/filter/tag_seed.h"

#include <cmath>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

bool ParseSeedFusion(const std::string& name, SeedFusion* fusion) {
  if (name == "none") {
    *fusion = SeedFusion::kNone;
  } else if (name == "reweight") {
    *fusion = SeedFusion::kReweight;
  } else {
    return false;
  }
  return true;
}

std::string ToString(SeedFusion fusion) {
  return fusion == SeedFusion::kReweight ? "reweight" : "none";
}

std::vector<std::string> ValidateTagSeedParams(const TagSeedParams& p) {
  std::vector<std::string> errors;
  if (p.seed_particles < 1) {
    errors.push_back("seed_particles (" + std::to_string(p.seed_particles) + ") must be >= 1");
  }
  if (!(p.seed_min_sigma_xy >= 0.0) || !std::isfinite(p.seed_min_sigma_xy)) {
    errors.push_back("seed_min_sigma_xy (" + FormatNumber(p.seed_min_sigma_xy) + ") must be >= 0 m");
  }
  if (!(p.seed_min_sigma_yaw >= 0.0) || !std::isfinite(p.seed_min_sigma_yaw)) {
    errors.push_back("seed_min_sigma_yaw (" + FormatNumber(p.seed_min_sigma_yaw) +
                     ") must be >= 0 rad");
  }
  if (!(p.seed_correction_distance >= 0.0) || !std::isfinite(p.seed_correction_distance)) {
    errors.push_back("seed_correction_distance (" + FormatNumber(p.seed_correction_distance) + ") must be >= 0 m");
  }
  if (!(p.seed_correction_yaw >= 0.0) || !std::isfinite(p.seed_correction_yaw)) {
    errors.push_back("seed_correction_yaw (" + FormatNumber(p.seed_correction_yaw) + ") must be >= 0 rad");
  }
  if (!(p.seed_consistency_chi2 > 0.0)) {
    errors.push_back("seed_consistency_chi2 (" + FormatNumber(p.seed_consistency_chi2) +
                     ") must be > 0");
  }
  return errors;
}

std::string ToString(SeedOutcome outcome) {
  switch (outcome) {
    case SeedOutcome::kSeeded: return "seeded";
    case SeedOutcome::kConsistent: return "consistent";
    case SeedOutcome::kInconsistent: return "inconsistent";
    case SeedOutcome::kIgnored: return "ignored";
  }
  return "unknown";
}

}  // namespace tag_amcl
