#include "tag_amcl/features/line_point_set.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

void ScanToLinePoints(const LaserScan& scan, const ScanPointParams& params, LinePointSet* out) {
  out->clear();
  const double lo = params.min_range > 0.0 ? std::max(params.min_range, scan.range_min) : scan.range_min;
  const double hi = params.max_range > 0.0 ? std::min(params.max_range, scan.range_max) : scan.range_max;
  const Pose2& mount = scan.laser_in_base;
  const double step = std::fabs(scan.angle_increment);
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    const double r = scan.ranges[k];
    if (!std::isfinite(r) || r < lo || r > hi || r >= scan.range_max) continue;
    const double a = mount.yaw + scan.angle_min + static_cast<double>(k) * scan.angle_increment;
    const double fx = std::cos(a), fy = std::sin(a);
    out->add(mount.x + r * fx, mount.y + r * fy, fx, fy, r * step);
  }
}

}  // namespace tag_amcl
