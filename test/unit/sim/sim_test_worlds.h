#pragma once
// Worlds built in code for the simulator's tests: a rectangular room whose
// walls lie on cell boundaries, so distances to them are known exactly.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tag_amcl/map/occupancy_map.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {
namespace testing {

// A room with free inside [x0, x1] x [y0, y1] and walls `thickness` thick
// around it, at `resolution`, the map origin `margin` outside the walls.
// All values must be multiples of the resolution.
inline OccupancyMap BoxRoomMap(double x0, double y0, double x1, double y1, double resolution = 0.05,
                               double thickness = 0.2, const Pose2& origin_offset = Pose2()) {
  const double margin = 0.5;
  const double ox = x0 - thickness - margin, oy = y0 - thickness - margin;
  const int w = static_cast<int>(std::lround((x1 - x0 + 2 * (thickness + margin)) / resolution));
  const int h = static_cast<int>(std::lround((y1 - y0 + 2 * (thickness + margin)) / resolution));
  std::vector<int8_t> cells(static_cast<size_t>(w) * h, -1);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      const double cx = ox + (i + 0.5) * resolution, cy = oy + (j + 0.5) * resolution;
      const bool inside = cx > x0 && cx < x1 && cy > y0 && cy < y1;
      const bool wall = cx > x0 - thickness && cx < x1 + thickness && cy > y0 - thickness &&
                        cy < y1 + thickness && !inside;
      cells[static_cast<size_t>(j) * w + i] = inside ? 0 : wall ? 100 : -1;
    }
  }
  // origin_offset lets a test rotate/shift the whole grid (origin pose).
  const Pose2 origin = origin_offset * Pose2(ox, oy, 0.0);
  return OccupancyMap(w, h, resolution, origin, std::move(cells));
}

// The map with every cell whose centre lies in [x0, x1] x [y0, y1] occupied.
inline OccupancyMap WithSolid(const OccupancyMap& map, double x0, double y0, double x1, double y1) {
  std::vector<int8_t> cells = map.cells();
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      double x, y;
      map.cellCenter(i, j, &x, &y);
      if (x > x0 && x < x1 && y > y0 && y < y1) cells[map.index(i, j)] = 100;
    }
  }
  return OccupancyMap(map.width(), map.height(), map.resolution(), map.origin(), std::move(cells));
}

// World parameters with no stations or tags, for a map built in code.
inline WorldParams PlainWorldParams(double wall_height = 2.5) {
  WorldParams p;
  p.map_yaml = "<built in the test>";
  p.wall_height = wall_height;
  return p;
}

// Distance from (x, y) inside the rectangle [x0, x1] x [y0, y1] to its
// boundary along heading a.
inline double AnalyticRange(double x, double y, double a, double x0, double y0, double x1, double y1) {
  const double c = std::cos(a), s = std::sin(a);
  double t = std::numeric_limits<double>::infinity();
  if (c > 1e-12) t = std::min(t, (x1 - x) / c);
  if (c < -1e-12) t = std::min(t, (x0 - x) / c);
  if (s > 1e-12) t = std::min(t, (y1 - y) / s);
  if (s < -1e-12) t = std::min(t, (y0 - y) / s);
  return t;
}

}  // namespace testing
}  // namespace tag_amcl
