#pragma once
// Runs the Localizer over a recorded bag without a ROS master, as fast as the
// CPU allows: the same inputs tag_amcl_node sees (scans, tf odom -> base_link,
// the laser mount from tf) fed through the node's ScanDriver in bag order.

#include <cstdint>
#include <functional>
#include <string>

#include "tag_amcl/filter/localizer.h"
#include "tag_amcl/ros/localizer_node_params.h"

namespace tag_amcl {

struct BagRunOptions {
  std::string bag_path;
  std::string scan_topic = "/scan";
  double start_offset = 0.0;  // s after the first scan
  double duration = -1.0;     // s of scans to process (< 0: to the end)
};

// Per processed scan (ScanDriver): its stamp, its odometry, the localizer's
// pose after it, the update result and the wall time in the filter.
struct ScanRecord {
  double stamp = 0.0;
  Pose2 odom_pose;
  Pose2 pose_in_map;
  ScanUpdate update;
  double update_ms = 0.0;
  const LaserScan* scan = nullptr;  // the scan itself, valid during the callback only
};

struct BagRunSummary {
  int scans = 0;            // scans read in the range
  int scans_processed = 0;  // scans with odometry available
  int scans_without_odometry = 0;
  int scans_stale = 0;  // older than the newest processed by more than kStaleScanAge
  int scans_malformed = 0;      // refused by LaserScanProblem
  std::string first_malformed;  // why the first of them was
  int filter_updates = 0;
  double cpu_seconds_in_filter = 0.0;
};

// Throws std::runtime_error with one line naming the bag for an unreadable or
// corrupted bag, a missing topic or one of another type, no scan in the range,
// only malformed scans, or no odometry at any scan.
// The largest uncompressed chunk a bag may claim (rosbag writes chunks of
// 768 KiB plus at most one message).
constexpr uint64_t kMaxBagChunkBytes = 1ull << 30;

// Why the bag at `path` cannot be read safely ("" when its records fit in
// the file): rosbag allocates what a record's length fields claim before
// reading, so a corrupted length would cost gigabytes. Bags of another
// version than 2.0 are left to rosbag.
std::string BagStructureProblem(const std::string& path);

BagRunSummary RunLocalizerOnBag(const BagRunOptions& options, const LocalizerNodeParams& params,
                                Localizer* localizer,
                                const std::function<void(const ScanRecord&)>& on_scan);

}  // namespace tag_amcl
