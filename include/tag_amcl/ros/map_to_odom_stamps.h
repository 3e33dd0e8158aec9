#pragma once
// The stamps at which map -> odom is sent for a scan. Two:
//  - the scan's own: a lookup at the scan's stamp (a costmap, move_base, a
//    recorder) returns this scan's correction exactly, not a blend with the
//    correction of the scan before, which is what post-dating alone gives;
//  - post-dated by transform_tolerance, as amcl: lookups at "now" keep
//    succeeding until the next scan. It is 1 us short of stamp + tolerance, so
//    that the next scan of a laser whose period is the tolerance (a simulator's
//    10 Hz laser, the default 0.1 s) does not fall on a stamp already sent.
// tf2 ignores a second transform at a stamp it holds (every listener logs
// TF_REPEATED_DATA), so a stamp sent recently is never returned again.

#include <ros/time.h>

#include <deque>
#include <vector>

namespace tag_amcl {

class MapToOdomStamps {
 public:
  explicit MapToOdomStamps(double transform_tolerance) : tolerance_(transform_tolerance) {}

  // The stamps to send for a scan at `scan_stamp`, oldest first (none, one or two).
  std::vector<ros::Time> next(const ros::Time& scan_stamp);
  void setTolerance(double transform_tolerance) { tolerance_ = transform_tolerance; }
  // Time jumped back: earlier stamps say nothing about the new timeline.
  void clear() { sent_.clear(); }

 private:
  bool wasSent(const ros::Time& stamp) const;
  void remember(const ros::Time& stamp);

  double tolerance_;
  std::deque<ros::Time> sent_;  // the last few stamps sent
};

}  // namespace tag_amcl
