#pragma once
// The one way a scan reaches the Localizer. tag_amcl_node, the offline bag
// runner and the simulated run hand it a scan already in base_link terms
// (LaserScan::laser_in_base; the shells refuse tilted mounts when they
// convert) and a way to look odometry up; it applies the policy they share:
//   - a scan older than the newest one processed by more than
//     stale_scan_age is refused (odometry no longer holds it; a slightly
//     older one is harmless);
//   - odometry is looked up at the scan's stamp + odom_time_offset; a scan
//     without odometry is refused and changes nothing;
//   - otherwise a caller's hook runs (a pending saved pose, tag seed or start
//     pose: it sees the odometry the filter will see), then
//     Localizer::processScan, timed.
// Not thread-safe.

#include <cstdint>
#include <functional>
#include <string>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/filter/localizer.h"

namespace tag_amcl {

struct ScanDriverParams {
  double stale_scan_age = 1.0;    // s (> 0)
  double odom_time_offset = 0.0;  // s, added to a scan's stamp for its odometry (amcl's stamps: 0)
};

// The odometry pose (base in odom) at the scan's stamp + `offset` seconds.
// The shell adds the offset to its own exact stamp (a ROS stamp's
// nanoseconds do not survive a round trip through a double). False, with
// why in *error, when odometry does not cover that time.
using OdometryAtScan = std::function<bool(double offset, Pose2* odom_pose, std::string* error)>;

enum class ScanOutcome { kProcessed,
                         kStale,
                         kNoOdometry };

struct DrivenScan {
  ScanOutcome outcome = ScanOutcome::kStale;
  Pose2 odom_pose;              // processed: the odometry the filter saw
  ScanUpdate update;            // processed: what the filter did
  double filter_seconds = 0.0;  // processed: wall time in Localizer::processScan
  std::string error;            // kNoOdometry: why
  bool processed() const { return outcome == ScanOutcome::kProcessed; }
};

class ScanDriver {
 public:
  // Runs once odometry is known, before the filter sees the scan.
  using BeforeUpdate = std::function<void(const Pose2& odom_pose)>;

  // Throws std::invalid_argument for stale_scan_age <= 0 or a non-finite
  // offset.
  explicit ScanDriver(const ScanDriverParams& params);

  // Whether a scan stamped `stamp` (s) would be refused as stale.
  bool isStale(double stamp) const;
  // The scan through `localizer` (the node replaces its Localizer when a new
  // map arrives; the driver's stamps carry over).
  DrivenScan process(Localizer* localizer, const LaserScan& scan, const OdometryAtScan& odometry,
                     const BeforeUpdate& before_update = nullptr);
  // Forgets the newest stamp (time jumped backwards); the counts stay.
  void resetStamps() { has_processed_stamp_ = false; }

  bool hasProcessed() const { return has_processed_stamp_; }
  double newestStamp() const { return newest_stamp_; }  // s, valid when hasProcessed()
  uint64_t scansProcessed() const { return scans_processed_; }
  const ScanDriverParams& params() const { return params_; }

 private:
  ScanDriverParams params_;
  bool has_processed_stamp_ = false;
  double newest_stamp_ = 0.0;
  uint64_t scans_processed_ = 0;
};

}  // namespace tag_amcl
