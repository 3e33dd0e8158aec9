#pragma once
// An independent, exact laser simulator for tests: rays are traversed cell by
// cell through the grid (Amanatides & Woo, "A fast voxel traversal algorithm",
// 1987), so a range is the exact distance to the boundary of the first
// occupied cell. It shares no code with the core's ray casting.

#include <cmath>
#include <limits>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {
namespace testing {

// Distance from (wx, wy) (map frame) along `angle` (map frame) to the first
// cell that is occupied (or, with stop_at_unknown, not free); max_range when
// nothing is hit within max_range or the ray leaves the map.
inline double ExactRange(const OccupancyMap& map, double wx, double wy, double angle,
                         double max_range, bool stop_at_unknown = false) {
  const Pose2 grid_from_map = map.origin().inverse();
  double gx, gy;
  grid_from_map.transformPoint(wx, wy, &gx, &gy);
  const double res = map.resolution();
  const double px = gx / res, py = gy / res;
  const double a = angle - map.origin().yaw;
  const double dx = std::cos(a), dy = std::sin(a);
  int i = static_cast<int>(std::floor(px)), j = static_cast<int>(std::floor(py));
  const int step_i = dx > 0 ? 1 : -1, step_j = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double t_delta_x = dx != 0.0 ? 1.0 / std::fabs(dx) : inf;
  const double t_delta_y = dy != 0.0 ? 1.0 / std::fabs(dy) : inf;
  double t_max_x = dx != 0.0 ? (dx > 0 ? (i + 1 - px) : (px - i)) * t_delta_x : inf;
  double t_max_y = dy != 0.0 ? (dy > 0 ? (j + 1 - py) : (py - j)) * t_delta_y : inf;
  double t = 0.0;  // in cells
  while (t * res < max_range) {
    if (!map.inBounds(i, j)) return max_range;
    const bool blocked = stop_at_unknown ? !map.isFree(i, j) : map.isOccupied(i, j);
    if (blocked) return t * res;
    if (t_max_x < t_max_y) {
      t = t_max_x;
      t_max_x += t_delta_x;
      i += step_i;
    } else {
      t = t_max_y;
      t_max_y += t_delta_y;
      j += step_j;
    }
  }
  return max_range;
}

struct ScanGeometry {
  double angle_min = -M_PI / 2;
  double angle_increment = M_PI / 90;  // 2 degrees
  int beam_count = 91;
  double range_min = 0.05;
  double range_max = 8.0;
  Pose2 laser_in_base;
};

// A scan with the layout of `geometry` (anything with angle_min,
// angle_increment, range_min, range_max and laser_in_base), no ranges yet.
template <class Geometry>
LaserScan EmptyScanOf(const Geometry& geometry) {
  LaserScan scan;
  scan.angle_min = geometry.angle_min;
  scan.angle_increment = geometry.angle_increment;
  scan.range_min = geometry.range_min;
  scan.range_max = geometry.range_max;
  scan.laser_in_base = geometry.laser_in_base;
  return scan;
}

// The scan a perfect laser at `base_in_map` would return.
inline LaserScan SimulateScan(const OccupancyMap& map, const Pose2& base_in_map,
                              const ScanGeometry& geometry) {
  LaserScan scan = EmptyScanOf(geometry);
  const Pose2 laser_in_map = base_in_map * geometry.laser_in_base;
  for (int k = 0; k < geometry.beam_count; ++k) {
    const double angle = laser_in_map.yaw + geometry.angle_min + k * geometry.angle_increment;
    scan.ranges.push_back(static_cast<float>(
        ExactRange(map, laser_in_map.x, laser_in_map.y, angle, geometry.range_max)));
  }
  return scan;
}

// Selected beams built by hand: (range, bearing) pairs in the base frame,
// laser at the base origin.
inline SelectedBeams MakeBeams(const std::vector<std::pair<double, double>>& range_bearing,
                               double range_max) {
  SelectedBeams beams;
  beams.range_max = range_max;
  for (const auto& [r, b] : range_bearing) {
    beams.range.push_back(static_cast<float>(r));
    beams.bearing.push_back(static_cast<float>(b));
    beams.end_x.push_back(static_cast<float>(r * std::cos(b)));
    beams.end_y.push_back(static_cast<float>(r * std::sin(b)));
    beams.is_max_range.push_back(r >= range_max ? 1 : 0);
  }
  return beams;
}

}  // namespace testing
}  // namespace tag_amcl
