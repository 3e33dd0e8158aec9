#include "tag_amcl/filter/tag_seed.h"

#include <cmath>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

void SetSeedMotion(const Pose2& before, const Pose2& after, double dt, TagSeed* seed) {
  if (!(dt > 0.0)) return;
  const Pose2 step = Between(before, after);
  seed->has_motion = true;
  seed->vx = step.x / dt;
  seed->vy = step.y / dt;
  seed->yaw_rate = step.yaw / dt;
}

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
  if (!(std::fabs(p.camera_time_offset) <= 1.0)) {
    errors.push_back("camera_time_offset (" + FormatNumber(p.camera_time_offset) + ") must be within [-1, 1] s");
  }
  if (!(p.seed_stamp_sigma >= 0.0 && p.seed_stamp_sigma <= 1.0)) {
    errors.push_back("seed_stamp_sigma (" + FormatNumber(p.seed_stamp_sigma) + ") must be in [0, 1] s");
  }
  if (!(p.camera_time_offset_sigma >= 0.0 && p.camera_time_offset_sigma <= 1.0)) {
    errors.push_back("camera_time_offset_sigma (" + FormatNumber(p.camera_time_offset_sigma) +
                     ") must be in [0, 1] s");
  }
  if (!(p.seed_yaw_rate_sigma_xy >= 0.0 && p.seed_yaw_rate_sigma_xy <= 1.0)) {
    errors.push_back("seed_yaw_rate_sigma_xy (" + FormatNumber(p.seed_yaw_rate_sigma_xy) +
                     ") must be in [0, 1] m per rad/s");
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
