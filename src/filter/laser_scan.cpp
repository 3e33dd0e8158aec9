#include "tag_amcl/filter/laser_scan.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

int SelectBeams(const LaserScan& scan, const BeamSelectionParams& params, SelectedBeams* out) {
  out->clear();
  out->laser_in_base = scan.laser_in_base;
  // amcl: the parameters may only narrow the sensor's own limits.
  const double range_min =
      params.min_range > 0.0 ? std::max<double>(scan.range_min, params.min_range) : scan.range_min;
  const double range_max =
      params.max_range > 0.0 ? std::min<double>(scan.range_max, params.max_range) : scan.range_max;
  out->range_max = range_max;
  if (!(range_max > 0.0) || params.max_beams <= 0) return 0;

  // Valid readings first, then an even pick among them. A thread-local index
  // buffer keeps this allocation-free after the first scan.
  thread_local std::vector<int> valid;
  valid.clear();
  const int n = static_cast<int>(scan.ranges.size());
  for (int k = 0; k < n; ++k) {
    const float r = scan.ranges[k];
    if (!std::isfinite(r) || r < range_min || r > range_max) continue;
    if (r >= range_max && !params.keep_max_range) continue;
    valid.push_back(k);
  }
  const int n_valid = static_cast<int>(valid.size());
  const int n_pick = std::min(n_valid, params.max_beams);
  const double c = std::cos(scan.laser_in_base.yaw), s = std::sin(scan.laser_in_base.yaw);
  for (int m = 0; m < n_pick; ++m) {
    // Evenly spaced over [0, n_valid-1], both ends included (as amcl's step).
    const int pos = n_pick == 1 ? n_valid / 2
                                : static_cast<int>(std::lround(
                                      static_cast<double>(m) * (n_valid - 1) / (n_pick - 1)));
    const int k = valid[pos];
    const double r = scan.ranges[k];
    const double bearing_laser = scan.angle_min + k * scan.angle_increment;
    const double lx = r * std::cos(bearing_laser), ly = r * std::sin(bearing_laser);
    out->range.push_back(static_cast<float>(r));
    out->bearing.push_back(static_cast<float>(NormalizeAngle(bearing_laser + scan.laser_in_base.yaw)));
    out->end_x.push_back(static_cast<float>(scan.laser_in_base.x + c * lx - s * ly));
    out->end_y.push_back(static_cast<float>(scan.laser_in_base.y + s * lx + c * ly));
    out->is_max_range.push_back(r >= range_max ? 1 : 0);
  }
  return n_valid;
}

}  // namespace tag_amcl
