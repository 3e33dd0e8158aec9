#include "tag_amcl/filter/localizer.h"

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tag_amcl {

std::vector<std::string> ValidateLocalizerParams(const LocalizerParams& p) {
  std::vector<std::string> errors = ValidateParticleFilterParams(p.filter);
  for (auto& e : ValidateMotionModelParams(p.motion)) errors.push_back(e);
  for (auto& e : ValidateLaserModelParams(p.laser)) errors.push_back(e);
  if (!(p.update_min_d >= 0.0) || !std::isfinite(p.update_min_d)) {
    errors.push_back("update_min_d (" + std::to_string(p.update_min_d) + ") must be >= 0");
  }
  if (!(p.update_min_a >= 0.0) || !std::isfinite(p.update_min_a)) {
    errors.push_back("update_min_a (" + std::to_string(p.update_min_a) + ") must be >= 0");
  }
  if (p.resample_interval < 1) {
    errors.push_back("resample_interval (" + std::to_string(p.resample_interval) + ") must be >= 1");
  }
  if (!(p.converged_sigma_xy > 0.0) || !(p.converged_sigma_yaw > 0.0)) {
    errors.push_back("converged_sigma_xy and converged_sigma_yaw must be > 0");
  }
  for (auto& e : ValidateTagSeedParams(p.seeding)) errors.push_back(e);
  for (auto& e : ValidateCameraTimeOffsetEstimatorParams(p.camera_time_offset_estimator)) errors.push_back(e);
  for (auto& e : ValidateKidnapMonitorParams(p.kidnap)) errors.push_back(e);
  for (auto& e : ValidateKidnapRecoveryParams(p.recovery)) errors.push_back(e);
  return errors;
}

namespace {

// m: seeds further than this from the estimate do not feed the time offset estimator.
constexpr double kMaxOffsetSeedDistance = 0.5;

const LocalizerParams& Validated(const LocalizerParams& params) {
  const std::vector<std::string> errors = ValidateLocalizerParams(params);
  ThrowIfInvalid("", errors);
  return params;
}

}  // namespace

Localizer::Localizer(const LocalizerParams& params, std::shared_ptr<const OccupancyMap> map)
    : params_(Validated(params)),
      map_(std::move(map)),
      rng_(params.random_seed),
      field_(*map_, params.laser.likelihood_max_dist),
      motion_model_(CreateMotionModel(params.motion)),
      sensor_model_(CreateSensorModel(params.laser, *map_, field_)),
      filter_(params.filter, *map_, &rng_),
      offset_estimator_(params.camera_time_offset_estimator),
      kidnap_monitor_(params.kidnap),
      // Its own stream: the tracked set's draws do not depend on the recovery.
      recovery_(params.recovery, *map_, params.random_seed ^ 0x9e3779b97f4a7c15ULL) {
  beam_selection_ = params.laser.beams;
  beam_selection_.keep_max_range = sensor_model_->usesMaxRangeReadings();
}

void Localizer::setPose(const Pose2& base_in_map, const Eigen::Matrix3d& covariance) {
  setPose(base_in_map, covariance, -1);
}

void Localizer::setPose(const Pose2& base_in_map, const Eigen::Matrix3d& covariance, int particles) {
  filter_.initGaussian(base_in_map, covariance, particles);
  // amcl: the next scan re-anchors odometry and updates without motion.
  has_odom_reference_ = false;
  resample_count_ = 0;
  const bool tight = std::sqrt(covariance(0, 0)) <= params_.converged_sigma_xy &&
                     std::sqrt(covariance(1, 1)) <= params_.converged_sigma_xy &&
                     std::sqrt(covariance(2, 2)) <= params_.converged_sigma_yaw;
  state_ = tight ? LocalizationState::kTracking : LocalizationState::kConverging;
  kidnap_monitor_.reset();
  kidnap_monitor_.forgetSeeds();  // they disagreed with the estimate this pose replaces
  recovery_.stop();
  expansion_trigger_.reset();
  transition_reason_ = "pose given";
}

void Localizer::reconfigure(const LocalizerParams& requested) {
  LocalizerParams next = Validated(requested);
  next.random_seed = params_.random_seed;
  next.filter.bin_size = params_.filter.bin_size;
  if (next.laser.likelihood_max_dist != params_.laser.likelihood_max_dist) {
    field_ = LikelihoodField(*map_, next.laser.likelihood_max_dist);
  }
  motion_model_ = CreateMotionModel(next.motion);
  sensor_model_ = CreateSensorModel(next.laser, *map_, field_);
  beam_selection_ = next.laser.beams;
  beam_selection_.keep_max_range = sensor_model_->usesMaxRangeReadings();
  filter_.setParams(next.filter);
  kidnap_monitor_.setParams(next.kidnap);
  recovery_.setParams(next.recovery);
  next.camera_time_offset_estimator = params_.camera_time_offset_estimator;  // its samples stay valid
  params_ = next;
}

bool Localizer::globalLocalization() {
  if (!filter_.initUniform()) return false;
  has_odom_reference_ = false;
  resample_count_ = 0;
  state_ = LocalizationState::kGlobal;
  kidnap_monitor_.reset();
  kidnap_monitor_.forgetFarSeeds();
  recovery_.stop();
  transition_reason_ = "global localization";
  return true;
}

void Localizer::reset() {
  state_ = LocalizationState::kUninitialized;
  has_odom_reference_ = false;
  has_estimate_ = false;
  force_update_ = false;
  resample_count_ = 0;
  filter_.mutableParticles().resize(0);
  map_to_odom_ = Pose2();
  has_pending_seed_ = false;
  reseed_requested_ = false;
  kidnap_monitor_.reset();
  kidnap_monitor_.forgetFarSeeds();
  recovery_.stop();
  transition_reason_ = "reset";
}

double Localizer::cameraTimeOffset() const {
  if (params_.seeding.estimate_camera_time_offset && offset_estimator_.reporting()) {
    return offset_estimator_.offset();
  }
  return params_.seeding.camera_time_offset;
}

void Localizer::submitTagSeed(const TagSeed& seed) {
  pending_seed_ = seed;
  has_pending_seed_ = true;
}

SeedOutcome Localizer::applySeed(const TagSeed& seed, const Pose2& odom_pose, double stamp,
                                 ScanUpdate* result) {
  double* mahalanobis2 = &result->seed_mahalanobis2;
  const TagSeedParams& p = params_.seeding;
  if (!p.use_tag_seeds || !seed.base_in_map.isFinite() || !seed.odom_at_stamp.isFinite() ||
      !seed.covariance.allFinite()) {
    return SeedOutcome::kIgnored;
  }
  // The seed holds at the image stamp; odometry carries it to this scan.
  const Pose2 seed_now = seed.base_in_map * Between(seed.odom_at_stamp, odom_pose);
  Eigen::Matrix3d covariance = 0.5 * (seed.covariance + seed.covariance.transpose());
  const double floors[3] = {p.seed_min_sigma_xy, p.seed_min_sigma_xy, p.seed_min_sigma_yaw};
  for (int i = 0; i < 3; ++i) covariance(i, i) = std::max(covariance(i, i), floors[i] * floors[i]);

  // Anything but TRACKING: GLOBAL lasts only until the next scan, after
  // which a uniform search (global localization, the kidnap fallback) is
  // CONVERGING, and a seed must end it rather than be compared with it.
  if (seedReplacesSet()) {
    const LocalizationState before = state_;
    setPose(seed_now, covariance, p.seed_particles);
    filter_.setParticleCeiling(p.seed_particles);
    reseed_requested_ = false;
    kidnap_monitor_.forgetFarSeeds();
    transition_reason_ = before == LocalizationState::kKidnapped ? "re-seeded from tags after the kidnap"
                                                                 : "seeded from tags";
    return SeedOutcome::kSeeded;
  }
  const Pose2 estimate_now = poseAt(odom_pose);
  const Eigen::Vector3d d(seed_now.x - estimate_now.x, seed_now.y - estimate_now.y,
                          AngleDiff(seed_now.yaw, estimate_now.yaw));
  Eigen::Matrix3d timing = Eigen::Matrix3d::Zero();
  if (seed.has_motion && std::isfinite(seed.yaw_rate) && std::isfinite(seed.vx) && std::isfinite(seed.vy)) {
    // The seed's time is uncertain: the motion over that uncertainty is
    // part of its error (same time error for position and yaw: rank one).
    const bool estimated = p.estimate_camera_time_offset && offset_estimator_.reporting();
    const double offset_sigma = estimated ? offset_estimator_.offsetSigma() : p.camera_time_offset_sigma;
    const double sigma_t2 = p.seed_stamp_sigma * p.seed_stamp_sigma + offset_sigma * offset_sigma;
    const double c = std::cos(seed.base_in_map.yaw), s = std::sin(seed.base_in_map.yaw);
    const Eigen::Vector3d j(c * seed.vx - s * seed.vy, s * seed.vx + c * seed.vy, seed.yaw_rate);
    timing = sigma_t2 * j * j.transpose();
    // Turning, a rolling shutter shears the tags in the image: the seed's
    // position is worse in proportion to the yaw rate.
    const double turning_xy = p.seed_yaw_rate_sigma_xy * seed.yaw_rate;
    timing(0, 0) += turning_xy * turning_xy;
    timing(1, 1) += turning_xy * turning_xy;
    // Near-certain position residuals only: a wrong tag solution or a real
    // kidnap must not teach the estimator.
    if (std::hypot(d.x(), d.y()) <= kMaxOffsetSeedDistance) {
      offset_estimator_.add(d.z(), seed.yaw_rate, seed.applied_time_offset);
    }
  }
  const Eigen::Matrix3d combined = covariance + timing + covariance_;
  *mahalanobis2 = d.dot(combined.ldlt().solve(d));
  if (!(*mahalanobis2 <= p.seed_consistency_chi2)) {
    const double off_xy = std::hypot(d.x(), d.y()), off_yaw = std::fabs(d.z());
    if (off_xy <= p.seed_correction_distance && off_yaw <= p.seed_correction_yaw) {
      // Near: the tags correct a drifted estimate, persistently.
      if (kidnap_monitor_.seedNearEstimate()) {
        const int count = kidnap_monitor_.nearSeedsInRow();
        setPose(seed_now, covariance, p.seed_particles);  // forgets the seeds
        filter_.setParticleCeiling(p.seed_particles);
        transition_reason_ = std::to_string(count) + " tag seeds in a row " + FormatNumber(off_xy) + " m / " +
                             FormatNumber(off_yaw * 180.0 / M_PI) +
                             " deg from the estimate: re-seeded while tracking (a correction, not a kidnap)";
        return SeedOutcome::kSeeded;
      }
      return SeedOutcome::kInconsistent;
    }
    // A filter locked onto a wrong pose has a small spread; disagreeing tags
    // are the evidence variance cannot give.
    if (kidnap_monitor_.seedFarFromEstimate()) {
      declareKidnapped(stamp,
                       std::to_string(kidnap_monitor_.farSeedsInRow()) +
                           " tag seeds in a row disagree with the estimate (squared Mahalanobis "
                           "distance " + std::to_string(static_cast<int>(*mahalanobis2)) + " > " +
                           std::to_string(static_cast<int>(p.seed_consistency_chi2)) + ")",
                       result);
      kidnapped_by_seeds_ = true;
    }
    return SeedOutcome::kInconsistent;
  }
  kidnap_monitor_.forgetSeeds();
  if (p.seed_fusion == SeedFusion::kReweight) reweightBySeed(seed_now, covariance + timing);
  return SeedOutcome::kConsistent;
}

void Localizer::reweightBySeed(const Pose2& seed, const Eigen::Matrix3d& covariance) {
  const Eigen::Matrix3d information = covariance.inverse();
  ParticleSet& set = filter_.mutableParticles();
  double* w = set.weight();
  for (size_t i = 0; i < set.size(); ++i) {
    const Eigen::Vector3d d(set.x()[i] - seed.x, set.y()[i] - seed.y,
                            AngleDiff(set.yaw()[i], seed.yaw));
    w[i] *= std::exp(-0.5 * d.dot(information * d));
  }
  set.normalizeWeights();
}

ScanUpdate Localizer::processScan(const Pose2& odom_pose, const LaserScan& scan) {
  ScanUpdate result;
  if (has_pending_seed_) {
    has_pending_seed_ = false;
    result.seed_applied = true;
    result.seed_outcome = applySeed(pending_seed_, odom_pose, scan.stamp, &result);
  }
  if (!initialized()) return result;
  if (state_ == LocalizationState::kKidnapped && kidnap_monitor_.fallbackDue(scan.stamp) && globalLocalization()) {
    result.fell_back_to_global = true;
    transition_reason_ = "no tag seed within kidnap_fallback_timeout (" +
                         FormatNumber(params_.kidnap.kidnap_fallback_timeout) +
                         " s) of the kidnap: uniform global localization";
  }

  bool update = false;
  bool moved = false;  // the motion model was applied (not the first scan)
  double travelled = 0.0, rotated = 0.0;  // odometry since the last update
  if (!has_odom_reference_) {
    // First scan after (re)initialisation: anchor odometry, weigh, no motion.
    odom_at_last_update_ = odom_pose;
    has_odom_reference_ = true;
    update = true;
  } else {
    const double dx = odom_pose.x - odom_at_last_update_.x;
    const double dy = odom_pose.y - odom_at_last_update_.y;
    const double da = AngleDiff(odom_pose.yaw, odom_at_last_update_.yaw);
    // The distance travelled, as amcl's documentation says. (amcl's code tests
    // |dx| and |dy| separately, so a diagonal move of 1.41·update_min_d can
    // pass without an update.)
    update = std::hypot(dx, dy) > params_.update_min_d || std::fabs(da) > params_.update_min_a ||
             force_update_;
    if (update) {
      filter_.applyMotion(*motion_model_, odom_at_last_update_, odom_pose);
      recovery_.applyMotion(*motion_model_, odom_at_last_update_, odom_pose);
      moved = true;
      travelled = std::hypot(dx, dy);
      rotated = da;
    }
  }
  force_update_ = false;
  if (!update) return result;
  odom_at_last_update_ = odom_pose;
  // What the measurement plugins see of this update (built once for both hooks).
  const ReweightContext context =
      reweighters_.empty() ? ReweightContext() : reweightContext(odom_pose, scan);
  if (moved) result.heading_hint_applied = applyHeadingHint(context);

  result.valid_beams = SelectBeams(scan, beam_selection_, &beams_);
  result.used_beams = static_cast<int>(beams_.size());
  result.filter_updated = true;
  ++update_count_;
  // A scan without usable beams still carries the motion; it just cannot
  // reweigh (the shell warns).
  const bool weighed = filter_.applyMeasurement(sensor_model_.get(), beams_);
  for (const auto& r : reweighters_) {
    if (r->reweight(context, &filter_.mutableParticles())) ++result.reweighted;
  }
  // The estimate comes from the weighted posterior, before resampling: the
  // resampled set describes the same belief with added sampling noise (amcl
  // takes its estimate after resampling).
  updateEstimate(odom_pose);
  if (weighed) {
    result.consistency = MeasureScanConsistency(*map_, field_, beams_, estimate_,
                                                params_.kidnap.scan_fit_distance);
    result.scan_fit = result.consistency.fitFraction();
  }
  if (weighed && ++resample_count_ % params_.resample_interval == 0) {
    result.resampled = filter_.resample();
  }
  // The fallback's GLOBAL state is published once before the set narrows.
  if (!result.fell_back_to_global) updateState();
  if (weighed) monitorKidnap(scan.stamp, travelled, rotated, &result);
  return result;
}

bool Localizer::applyHeadingHint(const ReweightContext& context) {
  for (const auto& r : reweighters_) {
    HeadingHint hint;
    if (!r->headingHint(context, filter_.particles(), &hint) || !std::isfinite(hint.yaw) ||
        !(hint.sigma >= 0.0)) {
      continue;
    }
    // A nudge (issue 13): a fraction of the set is redrawn around the hint,
    // chosen at random, the rest keeps the motion model's yaw; the laser
    // model then weighs both, so a wrong hint loses only the redrawn part.
    const double fraction = std::clamp(std::isfinite(hint.fraction) ? hint.fraction : 0.0, 0.0,
                                       HeadingHint::kMaxHeadingHintFraction);
    if (!(fraction > 0.0)) continue;
    ParticleSet& set = filter_.mutableParticles();
    for (size_t i = 0; i < set.size(); ++i) {
      if (rng_.uniform() < fraction) set.yaw()[i] = NormalizeAngle(hint.yaw + rng_.gaussian(hint.sigma));
    }
    return true;  // one heading: the first reweighter that offers it
  }
  return false;
}

ReweightContext Localizer::reweightContext(const Pose2& odom_pose, const LaserScan& scan) const {
  ReweightContext context;
  context.stamp = scan.stamp;
  context.scan = &scan;
  context.odom_pose = odom_pose;
  context.has_estimate = has_estimate_;
  context.estimate = has_estimate_ ? poseAt(odom_pose) : Pose2();
  return context;
}

void Localizer::declareKidnapped(double stamp, const std::string& reason, ScanUpdate* result) {
  state_ = LocalizationState::kKidnapped;
  kidnap_monitor_.kidnappedAt(stamp);
  kidnapped_by_seeds_ = false;
  result->kidnap_declared = true;
  transition_reason_ = reason;
  kidnap_monitor_.reset();
  // Keep the tracked set; search beside it (a false alarm then costs nothing).
  if (has_estimate_) recovery_.start(estimate_);
}

void Localizer::adoptRecoverySet() {
  filter_.mutableParticles() = recovery_.particles();
  filter_.mutableParticles().normalizeWeights();
  filter_.setParticleCeiling(0);
  recovery_.stop();
  updateEstimate(odom_at_last_update_);
}

void Localizer::expandWhileTracking(const KidnapEvidence& e, ScanUpdate* result) {
  const KidnapRecoveryParams& p = params_.recovery;
  // Part of the monitor: kidnap_detection false is the plain filter.
  if (!params_.kidnap.enabled || !recovery_.enabled() || !(p.expansion_conflict < 1.0)) return;
  const bool verdict = kidnap_monitor_.scanVerdict(e);
  if (!recovery_.active()) {
    expansion_trigger_.update(e.scan_conflict > p.expansion_conflict, !verdict, e.travelled, e.rotated);
    if (expansion_trigger_.reached(p.expansion_persistence, p.expansion_distance, 1.0)) {
      expansion_trigger_.reset();
      expansion_calm_.reset();
      recovery_.start(estimate_, /*local_only=*/true);
    }
    return;
  }
  // Expanding: the same rule as the recovery, silently (the state stays TRACKING).
  ScanConsistency tracked = result->consistency;
  if (recovery_.update(sensor_model_.get(), beams_, field_, params_.kidnap.scan_fit_distance,
                       params_.kidnap.max_scan_conflict, estimate_, tracked, e.travelled, e.rotated,
                       params_.converged_sigma_xy, params_.converged_sigma_yaw)) {
    adoptRecoverySet();
    transition_reason_ = recovery_.reason();
    result->expanded = true;
    return;
  }
  expansion_calm_.update(e.scan_conflict <= p.expansion_conflict, !verdict, e.travelled, e.rotated);
  if (expansion_calm_.reached(p.expansion_persistence, p.expansion_distance, 1.0)) recovery_.stop();
}

void Localizer::monitorKidnap(double stamp, double travelled, double rotated, ScanUpdate* result) {
  if (state_ != LocalizationState::kTracking && state_ != LocalizationState::kKidnapped) return;
  const ParticleSpread spread = filter_.spread();
  KidnapEvidence evidence;
  evidence.sigma_x = spread.sigma_x;
  evidence.sigma_y = spread.sigma_y;
  evidence.scan_conflict = result->consistency.conflict();
  evidence.scan_support = result->consistency.support();
  evidence.scan_fit = result->consistency.fitFraction();
  evidence.w_slow = filter_.wSlow();
  evidence.w_fast = filter_.wFast();
  evidence.travelled = travelled;
  evidence.rotated = rotated;
  if (state_ == LocalizationState::kTracking) {
    if (kidnap_monitor_.update(evidence)) {
      declareKidnapped(stamp, kidnap_monitor_.reason(), result);
    } else {
      expandWhileTracking(evidence, result);
    }
    return;
  }
  // KIDNAPPED: a recovery hypothesis that explains the scans clearly better
  // takes over; a tracked pose that fits again ends the suspicion.
  if (recovery_.active() &&
      recovery_.update(sensor_model_.get(), beams_, field_, params_.kidnap.scan_fit_distance,
                       params_.kidnap.max_scan_conflict, estimate_,
                       result->consistency, travelled, rotated, params_.converged_sigma_xy,
                       params_.converged_sigma_yaw)) {
    adoptRecoverySet();
    state_ = LocalizationState::kTracking;
    transition_reason_ = recovery_.reason();
    kidnap_monitor_.reset();
    kidnap_monitor_.forgetFarSeeds();
    result->recovered = true;
    return;
  }
  if (!kidnapped_by_seeds_ && kidnap_monitor_.cleared(evidence)) {
    recovery_.stop();
    state_ = LocalizationState::kTracking;
    transition_reason_ = kidnap_monitor_.reason();
    kidnap_monitor_.reset();
    result->kidnap_cleared = true;
  }
}

void Localizer::updateEstimate(const Pose2& odom_pose) {
  const std::vector<PoseCluster> clusters = filter_.clusters();
  if (clusters.empty()) return;
  estimate_ = clusters.front().mean;
  covariance_ = clusters.front().covariance;
  map_to_odom_ = estimate_ * odom_pose.inverse();
  has_estimate_ = true;
}

void Localizer::updateState() {
  if (state_ != LocalizationState::kGlobal && state_ != LocalizationState::kConverging) return;
  const ParticleSpread s = filter_.spread();
  if (s.sigma_x <= params_.converged_sigma_xy && s.sigma_y <= params_.converged_sigma_xy &&
      s.sigma_yaw <= params_.converged_sigma_yaw) {
    state_ = LocalizationState::kTracking;
    transition_reason_ = "particle set converged";
    kidnap_monitor_.reset();
  } else if (state_ == LocalizationState::kGlobal) {
    // The same search narrowing: keep the reason that started it (the
    // service, or the kidnap fallback) for the one log line of this change.
    state_ = LocalizationState::kConverging;
  }
}

}  // namespace tag_amcl
