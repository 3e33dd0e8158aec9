#pragma once
// Checks of incoming stamps and scans before anything uses them. Each returns
// why the message cannot be used ("" when it can), in words a log line can
// carry. Images: image_checks.h.

#include <ros/time.h>
#include <sensor_msgs/LaserScan.h>

#include <string>

namespace tag_amcl {

// Seconds from `reference` to `stamp`. ros::Time's own subtraction throws for
// stamps more than 2^31 s apart (a corrupt or uninitialised header); this
// cannot.
inline double SecondsAfter(const ros::Time& stamp, const ros::Time& reference) {
  return stamp.toSec() - reference.toSec();
}

// A stamp more than max_ahead seconds after the clock `now` (a driver with a
// broken clock, a corrupt header) or taken before there is a clock at all
// (use_sim_time without /clock). Such a stamp must never become the
// reference that later messages are compared with.
std::string StampProblem(const ros::Time& stamp, const ros::Time& now, double max_ahead);

// The most beams a scan may have: planar lasers give up to a few thousand.
constexpr size_t kMaxScanBeams = 16384;

// Geometry a scan must have: finite angle_min / angle_increment / range_min /
// range_max, range_min < range_max, angle_increment != 0, ranges at most
// kMaxScanBeams, and the number of ranges matching (angle_max - angle_min) /
// angle_increment + 1 within one beam (drivers round either way; a negative
// increment with angle_min > angle_max is a scan sweeping clockwise).
// Intensities are not checked: they are not used (see IntensitiesProblem).
std::string LaserScanProblem(const sensor_msgs::LaserScan& msg);
// Whether any range is finite and within [range_min, range_max].
bool HasUsableRange(const sensor_msgs::LaserScan& msg);
// Intensities must be empty or one per range. Not a reason to drop the scan.
std::string IntensitiesProblem(const sensor_msgs::LaserScan& msg);

}  // namespace tag_amcl
