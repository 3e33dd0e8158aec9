#pragma once
// Decides, after each filter update while TRACKING, whether the robot has
// been kidnapped (carried away, or the filter locked onto a wrong pose), and,
// while KIDNAPPED, whether the tracked pose explains the scans again (a false
// alarm cleared). Evidence (docs/kidnap.md says why each separates kidnap
// from clutter):
//   - spread: the set's sigma_x or sigma_y above kidnapped_sigma_xy (the
//     paper's variance test: particles scatter once the scan stops fitting);
//   - scan conflict: more than max_scan_conflict of the informative beams
//     pass *through* walls the map has, cast from the estimate
//     (ScanConsistency). Beams that end short of the map (people, pallets)
//     are neutral; with fewer than min_scan_support of the beams informative
//     the scan gives no verdict (the counts hold);
//   - scan fit (legacy, off by default): fewer than min_scan_fit of the beams
//     end near an obstacle. Clutter lowers it as much as a kidnap does;
//   - evidence ratio: w_fast / w_slow below min_evidence_ratio (only with
//     amcl's recovery averages on).
// A condition must hold for `persistence` updates in a row *and* while the
// robot travelled persistence_distance or turned persistence_rotation: a
// person walking alongside does that rarely, a wrong pose always.
// Tag seeds the Localizer's Mahalanobis gate refuses are counted here too:
// kidnap_seed_count far from the estimate in a row declare KIDNAPPED at once;
// as many near it re-seed (a correction, not a kidnap). While KIDNAPPED the
// monitor also times the fallback to global localization.

#include <cmath>
#include <string>
#include <vector>

namespace tag_amcl {

struct KidnapMonitorParams {
  bool enabled = true;                   // ~kidnap_detection
  int persistence = 3;                   // updates a condition must hold
  double persistence_distance = 0.5;     // m travelled while it holds ...
  double persistence_rotation = 1.0;     // ... or rad turned
  double kidnapped_sigma_xy = 0.5;       // m
  // Fraction of the informative beams through mapped walls; 1 disables.
  // Measured (docs/kidnap.md): right poses on Intel / ACES / the simulator
  // with and without clutter stay below 0.12 at p99.9, kidnaps lie at 0.3-0.8.
  double max_scan_conflict = 0.25;
  double min_scan_support = 0.1;         // informative share of the scan for a verdict
  double min_scan_fit = 0.0;             // legacy fit-fraction test, 0 disables
  double scan_fit_distance = 0.25;       // m, "fits" for all scan tests
  double min_evidence_ratio = 0.0;       // w_fast / w_slow, 0 disables the test
  int kidnap_seed_count = 2;             // inconsistent seeds in a row
  // s in KIDNAPPED without any tag seed or recovery before uniform global
  // localization replaces the set; <= 0 (default): never.
  double kidnap_fallback_timeout = 0.0;
};

std::vector<std::string> ValidateKidnapMonitorParams(const KidnapMonitorParams& params);

struct KidnapEvidence {
  double sigma_x = 0.0, sigma_y = 0.0;   // m, whole-set spread after the update
  double scan_conflict = 0.0;            // ScanConsistency::conflict() at the estimate
  double scan_support = 1.0;             // ScanConsistency::support()
  double scan_fit = 1.0;                 // ScanConsistency::fitFraction()
  double w_slow = 0.0, w_fast = 0.0;     // recovery averages (0 when off)
  double travelled = 0.0;                // m of odometry since the previous update
  double rotated = 0.0;                  // rad of odometry since the previous update
};

// Counts how long a condition has held, in updates and in motion.
class Persistence {
 public:
  // held: the condition holds on this update; unknown: no verdict (hold).
  void update(bool held, bool unknown, double travelled, double rotated);
  bool reached(int updates, double distance, double rotation) const {
    return count_ >= updates && (distance_ >= distance || rotation_ >= rotation);
  }
  int count() const { return count_; }
  double distance() const { return distance_; }
  void reset() { count_ = 0; distance_ = rotation_ = 0.0; }

 private:
  int count_ = 0;
  double distance_ = 0.0, rotation_ = 0.0;
};

class KidnapMonitor {
 public:
  explicit KidnapMonitor(const KidnapMonitorParams& params) : params_(params) {}

  // One filter update while TRACKING; true when the robot is now believed
  // kidnapped (reason() says why).
  bool update(const KidnapEvidence& evidence);
  // One filter update while KIDNAPPED by the scan: true once no condition
  // has held for `persistence` updates and the persistence motion (reason()
  // says so).
  bool cleared(const KidnapEvidence& evidence);
  // Called when tracking (re)starts or KIDNAPPED is declared: the scan
  // evidence's counters to zero (the seed counts and the fallback timer stay).
  void reset();

  // A refused seed far from the estimate: true once kidnap_seed_count came
  // in a row and detection is on (declare KIDNAPPED).
  bool seedFarFromEstimate();
  // A refused seed near the estimate: true once kidnap_seed_count came in a
  // row (re-seed: the tags correct a drifted estimate).
  bool seedNearEstimate();
  // A seed the gate accepted, or a pose that replaced the set: both counts restart.
  void forgetSeeds() { far_seeds_in_row_ = near_seeds_in_row_ = 0; }
  // The set was replaced by a search (global localization, a seed, a
  // recovery): the far seeds disagreed with a set that is gone.
  void forgetFarSeeds() { far_seeds_in_row_ = 0; }
  int farSeedsInRow() const { return far_seeds_in_row_; }
  int nearSeedsInRow() const { return near_seeds_in_row_; }

  // KIDNAPPED was declared at `stamp` (s, scan time).
  void kidnappedAt(double stamp) { kidnapped_since_ = stamp; }
  // While KIDNAPPED: whether kidnap_fallback_timeout (> 0) has passed since
  // it was declared, at scan time `stamp`.
  bool fallbackDue(double stamp) const {
    return params_.kidnap_fallback_timeout > 0.0 && stamp - kidnapped_since_ > params_.kidnap_fallback_timeout;
  }

  // Whether the scan conflict test gives a verdict on this evidence.
  bool scanVerdict(const KidnapEvidence& e) const {
    return params_.max_scan_conflict < 1.0 && e.scan_support >= params_.min_scan_support;
  }
  const std::string& reason() const { return reason_; }
  const KidnapMonitorParams& params() const { return params_; }
  // New thresholds; the evidence collected so far stays.
  void setParams(const KidnapMonitorParams& params) { params_ = params; }

 private:
  bool reached(const Persistence& p) const {
    return p.reached(params_.persistence, params_.persistence_distance, params_.persistence_rotation);
  }
  std::string held() const;

  KidnapMonitorParams params_;
  Persistence spread_, conflict_, fit_, ratio_, clear_;
  std::string reason_;
  int far_seeds_in_row_ = 0;     // refused seeds far from the estimate: kidnap evidence
  int near_seeds_in_row_ = 0;    // refused but near: a tracking error
  double kidnapped_since_ = 0.0;  // s
};

}  // namespace tag_amcl
