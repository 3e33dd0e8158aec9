#pragma once
// One robot localizer, ROS-free: what ROS amcl's laserReceived does, as a
// class tag_amcl_node, tag_amcl_offline and the simulated run feed through
// one ScanDriver (scan_driver.h), so they give the same results for the
// same inputs and seed.
//
// Per scan: if the odometry moved more than update_min_d / update_min_a since
// the last filter update (or an update is forced), apply the motion model,
// weigh by the scan, resample every resample_interval updates and recompute
// the estimate. Between updates the estimate moves with odometry through the
// map -> odom transform.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/camera_time_offset_estimator.h"
#include "tag_amcl/filter/kidnap_monitor.h"
#include "tag_amcl/filter/kidnap_recovery.h"
#include "tag_amcl/filter/localization_state.h"
#include "tag_amcl/filter/motion_model.h"
#include "tag_amcl/filter/particle_filter.h"
#include "tag_amcl/filter/particle_reweighter.h"
#include "tag_amcl/filter/scan_consistency.h"
#include "tag_amcl/filter/sensor_model.h"
#include "tag_amcl/filter/tag_seed.h"
#include "tag_amcl/map/likelihood_field.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

struct LocalizerParams {
  ParticleFilterParams filter;
  MotionModelParams motion;
  LaserModelParams laser;
  double update_min_d = 0.2;          // m (amcl: update_min_d)
  double update_min_a = M_PI / 6.0;   // rad (amcl: update_min_a)
  int resample_interval = 2;          // filter updates per resampling (amcl)
  uint64_t random_seed = 0;           // seed of the one Rng
  // CONVERGING/GLOBAL -> TRACKING once the whole set is this tight.
  double converged_sigma_xy = 0.25;   // m
  double converged_sigma_yaw = 0.15;  // rad
  TagSeedParams seeding;
  CameraTimeOffsetEstimatorParams camera_time_offset_estimator;
  KidnapMonitorParams kidnap;
  KidnapRecoveryParams recovery;
};

std::vector<std::string> ValidateLocalizerParams(const LocalizerParams& params);

struct ScanUpdate {
  bool filter_updated = false;  // motion + measurement ran on this scan
  bool resampled = false;
  int valid_beams = 0;          // valid readings in the scan
  int used_beams = 0;           // beams scored
  bool seed_applied = false;    // a queued tag seed was applied before the update
  SeedOutcome seed_outcome = SeedOutcome::kIgnored;
  double seed_mahalanobis2 = 0.0;  // squared distance of the seed from the estimate (not when seeded)
  double scan_fit = 0.0;        // fraction of the scored beams that fit the map at the estimate
  ScanConsistency consistency;  // the scan at the estimate (after the update)
  bool kidnap_declared = false;     // the state became KIDNAPPED on this scan
  bool kidnap_cleared = false;      // KIDNAPPED -> TRACKING: the tracked pose fits again
  bool recovered = false;           // KIDNAPPED -> TRACKING: a recovery hypothesis replaced the set
  bool expanded = false;            // TRACKING: the local expansion replaced a drifted set
  bool fell_back_to_global = false; // KIDNAPPED too long without a tag seed: global localization
  int reweighted = 0;               // reweighters that added evidence on this update
  bool heading_hint_applied = false;
};

class Localizer {
 public:
  // Throws std::invalid_argument with the validation messages when params are
  // wrong. The map is shared (the node may replace it by a new Localizer).
  Localizer(const LocalizerParams& params, std::shared_ptr<const OccupancyMap> map);

  // A pose belief (base_link in map) from the user or a seed. State ->
  // CONVERGING, or TRACKING when the covariance is already tight.
  void setPose(const Pose2& base_in_map, const Eigen::Matrix3d& covariance);
  // The same with `particles` particles (-1: max_particles).
  void setPose(const Pose2& base_in_map, const Eigen::Matrix3d& covariance, int particles);
  // Uniform particles over free space; false when the map has no free cell.
  bool globalLocalization();
  // The next scan updates the filter even without motion (amcl service).
  void requestNoMotionUpdate() { force_update_ = true; }
  // Back to UNINITIALIZED (e.g. time jumped backwards).
  void reset();
  // New parameters (live reconfiguration) that keep the particle set, the
  // state and the estimate: the motion and sensor models are rebuilt (the
  // likelihood field only when its distance changed), the filter, kidnap
  // monitor and recovery take their new bounds from the next update on.
  // random_seed and the particle filter's bin size stay as they were.
  // Throws std::invalid_argument with the validation messages.
  void reconfigure(const LocalizerParams& params);

  // Queues a tag seed (replacing one still queued); the next processScan
  // moves it through odometry from its image stamp to the scan's odometry
  // pose and applies it before the filter update. In any state but TRACKING
  // (or after requestReseed) the seed replaces the set by
  // seeding.seed_particles particles; while TRACKING it is compared with the
  // estimate (consistent: optionally fused; inconsistent: counted).
  void submitTagSeed(const TagSeed& seed);
  bool hasPendingSeed() const { return has_pending_seed_; }
  // The next seed replaces the particle set whatever the state.
  void requestReseed() { reseed_requested_ = true; }
  // Seeds matter now: the next one would replace the set (not TRACKING, or
  // requestReseed), or the last one disagreed with the estimate (one more
  // may declare a kidnap). What a tag detector runs at full rate for.
  bool wantsSeed() const { return seedReplacesSet() || kidnap_monitor_.farSeedsInRow() > 0; }
  // More evidence at every filter update (measurement plugins), in the order
  // added; the localizer shares ownership.
  void addReweighter(std::shared_ptr<ParticleReweighter> reweighter) {
    reweighters_.push_back(std::move(reweighter));
  }
  size_t reweighterCount() const { return reweighters_.size(); }

  // Seeds in a row that disagreed with the estimate (0 after a consistent one
  // or a re-seed): the kidnap monitor's evidence.
  int inconsistentSeedsInRow() const { return kidnap_monitor_.farSeedsInRow(); }
  // The offset to add to an image stamp before looking its odometry up:
  // the estimate once it reports (estimate_camera_time_offset), else
  // seeding.camera_time_offset.
  double cameraTimeOffset() const;
  // The estimator fed by the seeds while TRACKING (reporting() once it has
  // enough turning seen).
  const CameraTimeOffsetEstimator& cameraTimeOffsetEstimator() const { return offset_estimator_; }
  // Why the state last changed, in words ("" before the first change).
  const std::string& transitionReason() const { return transition_reason_; }

  // `odom_pose` is base_link in odom at the scan's stamp.
  ScanUpdate processScan(const Pose2& odom_pose, const LaserScan& scan);

  LocalizationState state() const { return state_; }
  bool initialized() const { return state_ != LocalizationState::kUninitialized; }
  // True once an estimate exists (after the first scan following a pose).
  bool hasEstimate() const { return has_estimate_; }

  // Estimate at the last filter update: base_link in map and its covariance
  // (x, y, yaw; heaviest cluster).
  const Pose2& estimate() const { return estimate_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  // Robot pose in the map for an odometry pose, through map -> odom.
  Pose2 poseAt(const Pose2& odom_pose) const { return map_to_odom_ * odom_pose; }
  const Pose2& mapToOdom() const { return map_to_odom_; }

  const ParticleSet& particles() const { return filter_.particles(); }
  ParticleSpread spread() const { return filter_.spread(); }
  double wSlow() const { return filter_.wSlow(); }
  double wFast() const { return filter_.wFast(); }
  const LocalizerParams& params() const { return params_; }
  const OccupancyMap& map() const { return *map_; }
  const LikelihoodField& likelihoodField() const { return field_; }
  // The recovery hypotheses that run while KIDNAPPED (empty otherwise).
  const KidnapRecovery& recovery() const { return recovery_; }
  uint64_t updateCount() const { return update_count_; }

 private:
  bool seedReplacesSet() const {
    return reseed_requested_ || !has_estimate_ || state_ != LocalizationState::kTracking;
  }
  void updateEstimate(const Pose2& odom_pose);
  void updateState();
  SeedOutcome applySeed(const TagSeed& seed, const Pose2& odom_pose, double stamp,
                        ScanUpdate* result);
  ReweightContext reweightContext(const Pose2& odom_pose, const LaserScan& scan) const;
  // The first reweighter's heading hint, if any, redraws every particle's yaw.
  bool applyHeadingHint(const ReweightContext& context);
  void monitorKidnap(double stamp, double travelled, double rotated, ScanUpdate* result);
  void declareKidnapped(double stamp, const std::string& reason, ScanUpdate* result);
  void expandWhileTracking(const KidnapEvidence& evidence, ScanUpdate* result);
  void adoptRecoverySet();
  void reweightBySeed(const Pose2& seed, const Eigen::Matrix3d& covariance);

  LocalizerParams params_;
  std::shared_ptr<const OccupancyMap> map_;
  Rng rng_;
  LikelihoodField field_;
  std::unique_ptr<MotionModel> motion_model_;
  std::unique_ptr<SensorModel> sensor_model_;
  ParticleFilter filter_;
  BeamSelectionParams beam_selection_;
  SelectedBeams beams_;

  LocalizationState state_ = LocalizationState::kUninitialized;
  bool has_odom_reference_ = false;  // amcl: pf_init_
  Pose2 odom_at_last_update_;        // amcl: pf_odom_pose_
  bool force_update_ = false;
  int resample_count_ = 0;
  uint64_t update_count_ = 0;
  bool has_estimate_ = false;
  Pose2 estimate_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Zero();
  Pose2 map_to_odom_;

  bool has_pending_seed_ = false;
  TagSeed pending_seed_;
  bool reseed_requested_ = false;
  CameraTimeOffsetEstimator offset_estimator_;

  std::vector<std::shared_ptr<ParticleReweighter>> reweighters_;
  KidnapMonitor kidnap_monitor_;
  KidnapRecovery recovery_;
  bool kidnapped_by_seeds_ = false;  // the tag seeds, not the scan, declared KIDNAPPED
  Persistence expansion_trigger_;    // moderate scan conflict while TRACKING
  Persistence expansion_calm_;       // the conflict back down while expanding
  std::string transition_reason_;
};

}  // namespace tag_amcl
