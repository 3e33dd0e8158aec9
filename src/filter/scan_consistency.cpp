#include "tag_amcl/filter/scan_consistency.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

namespace {

// True when the ray from (x, y) along (c, s) meets an occupied cell before
// `length`. Steps by the distance field (never over an occupied cell centre
// by more than a corner), unknown cells are transparent: a SLAM map's
// unknown is where it has no evidence, not a wall.
bool MeetsOccupiedBefore(const OccupancyMap& map, const LikelihoodField& field, double x, double y,
                         double c, double s, double length) {
  const double res = map.resolution();
  double t = 0.0;
  while (t < length) {
    const double px = x + c * t, py = y + s * t;
    int i, j;
    map.worldToCell(px, py, &i, &j);
    if (!map.inBounds(i, j)) return false;
    if (map.isOccupied(i, j)) return true;
    t += std::max(field.distance(i, j) - 0.75 * res, 0.5 * res);
  }
  return false;
}

}  // namespace

ScanConsistency MeasureScanConsistency(const OccupancyMap& map, const LikelihoodField& field,
                                       const SelectedBeams& beams, const Pose2& base_in_map,
                                       double fit_distance) {
  ScanConsistency result;
  if (map.empty()) return result;
  double ox, oy;
  base_in_map.transformPoint(beams.laser_in_base.x, beams.laser_in_base.y, &ox, &oy);
  for (size_t k = 0; k < beams.size(); ++k) {
    if (beams.is_max_range[k]) continue;
    double ex, ey;
    base_in_map.transformPoint(beams.end_x[k], beams.end_y[k], &ex, &ey);
    if (field.distanceAt(ex, ey) <= fit_distance) {
      ++result.fit;
      continue;
    }
    const double dx = ex - ox, dy = ey - oy;
    const double range = std::hypot(dx, dy);
    if (!(range > fit_distance)) {
      ++result.short_of_map;
      continue;
    }
    if (MeetsOccupiedBefore(map, field, ox, oy, dx / range, dy / range, range - fit_distance)) {
      ++result.through;
    } else {
      ++result.short_of_map;
    }
  }
  return result;
}

}  // namespace tag_amcl
