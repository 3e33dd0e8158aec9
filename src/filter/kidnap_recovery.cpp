#include "tag_amcl/filter/kidnap_recovery.h"

#include <cmath>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

std::vector<std::string> ValidateKidnapRecoveryParams(const KidnapRecoveryParams& p) {
  std::vector<std::string> errors;
  if (p.particles < 0 || p.particles > 1000000) {
    errors.push_back("kidnap_recovery_particles (" + std::to_string(p.particles) +
                     ") must be in [0, 1000000] (0 disables)");
  }
  if (p.particles > 0 && (p.min_particles < 1 || p.min_particles > p.particles)) {
    errors.push_back("kidnap_recovery_min_particles (" + std::to_string(p.min_particles) +
                     ") must be in [1, kidnap_recovery_particles (" + std::to_string(p.particles) + ")]");
  }
  auto fraction = [&](const char* name, double v) {
    if (!(v >= 0.0 && v <= 1.0)) errors.push_back(std::string(name) + " (" + FormatNumber(v) + ") must be in [0, 1]");
  };
  fraction("kidnap_recovery_local_fraction", p.local_fraction);
  fraction("kidnap_recovery_inject_fraction", p.inject_fraction);
  if (!(p.local_sigma_xy > 0.0) || !std::isfinite(p.local_sigma_xy)) {
    errors.push_back("kidnap_recovery_local_sigma_xy (" + FormatNumber(p.local_sigma_xy) + ") must be > 0 m");
  }
  if (!(p.local_sigma_yaw > 0.0) || !std::isfinite(p.local_sigma_yaw)) {
    errors.push_back("kidnap_recovery_local_sigma_yaw (" + FormatNumber(p.local_sigma_yaw) + ") must be > 0 rad");
  }
  if (!(p.switch_margin > 0.0 && p.switch_margin <= 1.0)) {
    errors.push_back("kidnap_recovery_switch_margin (" + FormatNumber(p.switch_margin) + ") must be in (0, 1]");
  }
  if (p.switch_persistence < 1) {
    errors.push_back("kidnap_recovery_switch_persistence (" + std::to_string(p.switch_persistence) +
                     ") must be >= 1");
  }
  if (!(p.expansion_conflict > 0.0 && p.expansion_conflict <= 1.0)) {
    errors.push_back("kidnap_expansion_conflict (" + FormatNumber(p.expansion_conflict) + ") must be in (0, 1] (1 disables)");
  }
  if (p.expansion_persistence < 1) {
    errors.push_back("kidnap_expansion_persistence (" + std::to_string(p.expansion_persistence) + ") must be >= 1");
  }
  if (!(p.expansion_distance >= 0.0) || !std::isfinite(p.expansion_distance)) {
    errors.push_back("kidnap_expansion_distance (" + FormatNumber(p.expansion_distance) + ") must be >= 0 m");
  }
  if (!(p.switch_distance >= 0.0) || !std::isfinite(p.switch_distance)) {
    errors.push_back("kidnap_recovery_switch_distance (" + FormatNumber(p.switch_distance) + ") must be >= 0 m");
  }
  return errors;
}

KidnapRecovery::KidnapRecovery(const KidnapRecoveryParams& params, const OccupancyMap& map, uint64_t seed)
    : params_(params), map_(map), rng_(seed) {}

void KidnapRecovery::setParams(const KidnapRecoveryParams& params) {
  params_ = params;
  if (filter_) {  // its free space stays; the bounds apply from its next resampling
    ParticleFilterParams p = filter_->params();
    p.min_particles = params_.min_particles;
    p.max_particles = params_.particles;
    filter_->setParams(p);
  }
}

KidnapRecovery::~KidnapRecovery() = default;

Pose2 KidnapRecovery::localSample(const Pose2& around) {
  return Pose2(around.x + rng_.gaussian(params_.local_sigma_xy),
               around.y + rng_.gaussian(params_.local_sigma_xy),
               NormalizeAngle(around.yaw + rng_.gaussian(params_.local_sigma_yaw)));
}

void KidnapRecovery::start(const Pose2& tracked, bool local_only) {
  if (!enabled()) return;
  local_only_ = local_only;
  if (!filter_) {
    ParticleFilterParams p;
    p.min_particles = params_.min_particles;
    p.max_particles = params_.particles;
    filter_ = std::make_unique<ParticleFilter>(p, map_, &rng_);
  }
  ParticleSet& set = filter_->mutableParticles();
  set.resize(params_.particles);
  const bool global = filter_->hasFreeSpace() && !local_only_;
  for (size_t i = 0; i < set.size(); ++i) {
    const bool local = !global || rng_.uniform() < params_.local_fraction;
    set.setPose(i, local ? localSample(tracked) : filter_->sampleFreeSpace());
  }
  set.setUniformWeights();
  better_.reset();
  best_ = tracked;
  best_consistency_ = ScanConsistency();
  reason_.clear();
  active_ = true;
}

void KidnapRecovery::stop() { active_ = false; }

const ParticleSet& KidnapRecovery::particles() const {
  static const ParticleSet kEmpty;
  return filter_ ? filter_->particles() : kEmpty;
}

void KidnapRecovery::applyMotion(const MotionModel& model, const Pose2& odom_before, const Pose2& odom_now) {
  if (active_) filter_->applyMotion(model, odom_before, odom_now);
}

bool KidnapRecovery::update(SensorModel* sensor, const SelectedBeams& beams, const LikelihoodField& field,
                            double fit_distance, double max_scan_conflict, const Pose2& tracked,
                            const ScanConsistency& tracked_consistency, double travelled, double rotated,
                            double converged_sigma_xy, double converged_sigma_yaw) {
  if (!active_ || !filter_->applyMeasurement(sensor, beams)) return false;
  const std::vector<PoseCluster> clusters = filter_->clusters();
  bool better = false;
  if (!clusters.empty()) {
    const PoseCluster& c = clusters.front();
    best_ = c.mean;
    best_consistency_ = MeasureScanConsistency(map_, field, beams, best_, fit_distance);
    const bool tight = std::sqrt(c.covariance(0, 0)) <= converged_sigma_xy &&
                       std::sqrt(c.covariance(1, 1)) <= converged_sigma_xy &&
                       std::sqrt(c.covariance(2, 2)) <= converged_sigma_yaw;
    // Better than the tracked pose, and not itself contradicted by the scan.
    better = tight && best_consistency_.conflict() <= max_scan_conflict &&
             best_consistency_.score() >= tracked_consistency.score() + params_.switch_margin;
  }
  better_.update(better, false, travelled, rotated);
  const bool switch_now = better_.reached(params_.switch_persistence, params_.switch_distance, 2.0);

  filter_->resample();
  ParticleSet& set = filter_->mutableParticles();
  const bool global = filter_->hasFreeSpace() && !local_only_;
  for (size_t i = 0; i < set.size(); ++i) {
    if (rng_.uniform() >= params_.inject_fraction) continue;
    const bool local = !global || rng_.uniform() < params_.local_fraction;
    set.setPose(i, local ? localSample(tracked) : filter_->sampleFreeSpace());
  }
  if (!switch_now) return false;
  reason_ = std::string(local_only_ ? "local expansion" : "recovered without tags") + ": the hypothesis at (" + FormatNumber(best_.x) + ", " +
            FormatNumber(best_.y) + ") explained the scans better than the tracked pose (score " +
            FormatNumber(best_consistency_.score()) + " vs " + FormatNumber(tracked_consistency.score()) +
            ") for " + std::to_string(better_.count()) + " updates over " + FormatNumber(better_.distance()) +
            " m";
  return true;
}

}  // namespace tag_amcl
