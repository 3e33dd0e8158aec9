#pragma once
// Rate-limits log lines per reason rather than per call site: a stream of
// malformed messages with two different faults gets one line for each fault
// per period, where ROS_WARN_THROTTLE would hide the second behind the first.

#include <ros/time.h>

#include <map>
#include <string>

namespace tag_amcl {

class ReasonThrottle {
 public:
  explicit ReasonThrottle(double period_seconds) : period_(period_seconds) {}
  // True when `reason` was not logged within the period (and records it now).
  bool shouldLog(const std::string& reason) {
    const ros::WallTime now = ros::WallTime::now();
    if (last_.size() > kMaxReasons) last_.clear();  // reasons carrying numbers must not grow the map
    auto it = last_.find(reason);
    if (it != last_.end() && (now - it->second).toSec() < period_) return false;
    last_[reason] = now;
    return true;
  }

 private:
  static constexpr size_t kMaxReasons = 64;
  double period_;
  std::map<std::string, ros::WallTime> last_;
};

}  // namespace tag_amcl
