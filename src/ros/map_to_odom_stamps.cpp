#include "tag_amcl/ros/map_to_odom_stamps.h"

#include <algorithm>

namespace tag_amcl {
namespace {

constexpr double kShortOfTolerance = 1e-6;  // s
constexpr size_t kRemembered = 8;           // scans from several lasers may interleave

}  // namespace

std::vector<ros::Time> MapToOdomStamps::next(const ros::Time& scan_stamp) {
  std::vector<ros::Time> stamps;
  if (!wasSent(scan_stamp)) stamps.push_back(scan_stamp);
  if (tolerance_ > kShortOfTolerance) {
    const ros::Time post_dated = scan_stamp + ros::Duration(tolerance_ - kShortOfTolerance);
    if (!wasSent(post_dated)) stamps.push_back(post_dated);
  }
  for (const ros::Time& stamp : stamps) remember(stamp);
  return stamps;
}

bool MapToOdomStamps::wasSent(const ros::Time& stamp) const {
  return std::find(sent_.begin(), sent_.end(), stamp) != sent_.end();
}

void MapToOdomStamps::remember(const ros::Time& stamp) {
  sent_.push_back(stamp);
  if (sent_.size() > kRemembered) sent_.pop_front();
}

}  // namespace tag_amcl
