#include "tag_amcl/filter/scan_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

ScanDriver::ScanDriver(const ScanDriverParams& params) : params_(params) {
  if (!(params_.stale_scan_age > 0.0) || !std::isfinite(params_.stale_scan_age)) {
    throw std::invalid_argument("stale_scan_age (" + FormatNumber(params_.stale_scan_age) + ") must be > 0");
  }
  if (!std::isfinite(params_.odom_time_offset)) {
    throw std::invalid_argument("odom_time_offset (" + FormatNumber(params_.odom_time_offset) + ") must be finite");
  }
}

bool ScanDriver::isStale(double stamp) const {
  return has_processed_stamp_ && newest_stamp_ - stamp > params_.stale_scan_age;
}

DrivenScan ScanDriver::process(Localizer* localizer, const LaserScan& scan, const OdometryAtScan& odometry,
                               const BeforeUpdate& before_update) {
  DrivenScan result;
  if (isStale(scan.stamp)) {
    result.outcome = ScanOutcome::kStale;
    return result;
  }
  if (!odometry(params_.odom_time_offset, &result.odom_pose, &result.error)) {
    result.outcome = ScanOutcome::kNoOdometry;
    return result;
  }
  result.outcome = ScanOutcome::kProcessed;
  newest_stamp_ = has_processed_stamp_ ? std::max(newest_stamp_, scan.stamp) : scan.stamp;
  has_processed_stamp_ = true;
  ++scans_processed_;
  if (before_update) before_update(result.odom_pose);
  const auto start = std::chrono::steady_clock::now();
  result.update = localizer->processScan(result.odom_pose, scan);
  result.filter_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace tag_amcl
