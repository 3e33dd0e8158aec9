#include "tag_amcl/ros/message_checks.h"

#include <cmath>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

std::string StampProblem(const ros::Time& stamp, const ros::Time& now, double max_ahead) {
  if (now.isZero()) return "there is no clock yet (use_sim_time is set and nothing publishes /clock)";
  const double ahead = SecondsAfter(stamp, now);
  if (ahead > max_ahead) {
    return FormatNumbers("stamped %.3f, %.1f s ahead of the clock (%.3f)", stamp.toSec(), ahead, now.toSec());
  }
  return "";
}

std::string LaserScanProblem(const sensor_msgs::LaserScan& msg) {
  if (!std::isfinite(msg.angle_min) || !std::isfinite(msg.angle_max) || !std::isfinite(msg.angle_increment)) {
    return FormatNumbers("angle_min %g, angle_max %g, angle_increment %g must be finite", msg.angle_min,
                  msg.angle_max, msg.angle_increment);
  }
  if (msg.angle_increment == 0.0f) return "angle_increment is 0";
  if (!std::isfinite(msg.range_min) || !std::isfinite(msg.range_max) || !(msg.range_min < msg.range_max) ||
      !(msg.range_max > 0.0f)) {
    return FormatNumbers("range_min %g, range_max %g: both finite, range_min < range_max, range_max > 0",
                  msg.range_min, msg.range_max);
  }
  if (msg.ranges.size() > kMaxScanBeams) {
    return FormatNumbers("%.0f ranges (at most %.0f)", static_cast<double>(msg.ranges.size()),
                  static_cast<double>(kMaxScanBeams));
  }
  if (msg.ranges.empty()) return "";  // nothing to place; the node says "no usable range"
  const double span = static_cast<double>(msg.angle_max) - msg.angle_min;
  const double beams = span / msg.angle_increment + 1.0;
  if (!(std::fabs(beams - static_cast<double>(msg.ranges.size())) <= 1.0 + 1e-3 * beams)) {
    return FormatNumbers("%.0f ranges, but angle_min %g .. angle_max in steps of angle_increment gives %.1f",
                  static_cast<double>(msg.ranges.size()), msg.angle_min, beams) +
           (beams < 0.0 ? " (angle_increment has the wrong sign)" : " (ranges and angles disagree)");
  }
  return "";
}

bool HasUsableRange(const sensor_msgs::LaserScan& msg) {
  for (float r : msg.ranges) {
    if (std::isfinite(r) && r >= msg.range_min && r <= msg.range_max) return true;
  }
  return false;
}

std::string IntensitiesProblem(const sensor_msgs::LaserScan& msg) {
  if (msg.intensities.empty() || msg.intensities.size() == msg.ranges.size()) return "";
  return FormatNumbers("%.0f intensities for %.0f ranges (ignored)", static_cast<double>(msg.intensities.size()),
                static_cast<double>(msg.ranges.size()));
}

}  // namespace tag_amcl
