#pragma once
// Recovery hypotheses while KIDNAPPED without a tag seed (docs/kidnap.md):
// says when a second particle set has found a pose that explains the scans
// clearly better than the tracked one. Never changes the tracked set's
// random stream (see below). The map must outlive it.
//
// The tracked particle set is kept and goes on tracking; beside it a second,
// fixed-size set searches: part drawn around the tracked pose (local
// expansion, as emcl2's expansion resetting), the rest uniform over free
// space, with a few fresh samples of both kinds at every update so that the
// search never freezes on one wrong place. It sees the same motion and scans
// as the tracked set. It replaces the tracked set only when its best cluster
// is tight and explains the scans clearly and persistently better
// (ScanConsistency::score() higher by switch_margin, for switch_persistence
// updates and switch_distance of travel, while passing the scan-conflict
// test itself at every one of them); a suspicion that clears, or a tag
// seed, ends it. It draws from its own random generator, so the tracked
// set's random stream, and with it its trajectory, is exactly the one
// without the recovery: a false alarm costs CPU, never the estimate.

#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/kidnap_monitor.h"
#include "tag_amcl/filter/motion_model.h"
#include "tag_amcl/filter/particle_filter.h"
#include "tag_amcl/filter/scan_consistency.h"
#include "tag_amcl/filter/sensor_model.h"

namespace tag_amcl {

struct KidnapRecoveryParams {
  // Recovery hypotheses drawn at the start; KLD sampling shrinks them to
  // min_particles as they converge. 0: none (keep the set, wait for a tag seed).
  int particles = 3000;
  int min_particles = 200;
  double local_fraction = 0.5;    // share drawn around the tracked pose; the rest uniform in free space
  double local_sigma_xy = 1.0;    // m, spread of the local share
  double local_sigma_yaw = 0.8;   // rad
  double inject_fraction = 0.05;  // share replaced by fresh hypotheses at every update
  double switch_margin = 0.15;    // score of the alternative above the tracked one's
  int switch_persistence = 5;     // updates the alternative must stay better ...
  double switch_distance = 1.0;   // ... and m travelled (or 2 rad turned) meanwhile
  // Local expansion while TRACKING (a drifting filter, e.g. odometry noise
  // set too small): a scan conflict above expansion_conflict for
  // expansion_persistence updates and expansion_distance starts the local
  // share alone, silently; it replaces the set by the same rule. 1 disables.
  double expansion_conflict = 0.1;
  int expansion_persistence = 5;
  double expansion_distance = 1.0;  // m (or 1 rad)
};

std::vector<std::string> ValidateKidnapRecoveryParams(const KidnapRecoveryParams& params);

class KidnapRecovery {
 public:
  // `map` must outlive the recovery; `seed` seeds its own generator.
  KidnapRecovery(const KidnapRecoveryParams& params, const OccupancyMap& map, uint64_t seed);
  ~KidnapRecovery();

  bool enabled() const { return params_.particles > 0; }
  // New parameters, a search under way included.
  void setParams(const KidnapRecoveryParams& params);
  bool active() const { return active_; }
  // Draws the hypotheses around `tracked` and over free space (local_only:
  // around `tracked` alone, the local expansion).
  void start(const Pose2& tracked, bool local_only = false);
  bool localOnly() const { return local_only_; }
  void stop();

  void applyMotion(const MotionModel& model, const Pose2& odom_before, const Pose2& odom_now);
  // Weighs the hypotheses by the scan, compares the best with the tracked
  // pose's consistency, resamples with fresh hypotheses. True when the best
  // alternative should replace the tracked set (reason() says why).
  // `converged_*`: how tight the best cluster must be.
  bool update(SensorModel* sensor, const SelectedBeams& beams, const LikelihoodField& field,
              double fit_distance, double max_scan_conflict, const Pose2& tracked,
              const ScanConsistency& tracked_consistency, double travelled, double rotated,
              double converged_sigma_xy, double converged_sigma_yaw);

  const ParticleSet& particles() const;
  // Best cluster of the last update (valid while active and after an update).
  const Pose2& best() const { return best_; }
  const ScanConsistency& bestConsistency() const { return best_consistency_; }
  const std::string& reason() const { return reason_; }

 private:
  Pose2 localSample(const Pose2& around);

  KidnapRecoveryParams params_;
  const OccupancyMap& map_;
  Rng rng_;
  std::unique_ptr<ParticleFilter> filter_;  // built on the first kidnap
  bool active_ = false;
  bool local_only_ = false;
  Persistence better_;
  Pose2 best_;
  ScanConsistency best_consistency_;
  std::string reason_;
};

}  // namespace tag_amcl
