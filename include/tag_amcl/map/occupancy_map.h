#pragma once
// A 2D occupancy grid in the map_server / nav_msgs::OccupancyGrid convention:
// cell (0, 0) is the lower-left cell, its lower-left corner sits at `origin`
// (x, y, yaw) in the map frame; rows grow along the origin's +y.

#include <cmath>
#include <cstdint>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {


// floor(cells) as a cell index; a value beyond +-1e9 cells (a point far off
// any map, inf) or NaN gives -1e9, out of every map (casting such a double
// to int is undefined).
inline int CellIndexOf(double cells) {
  const double f = std::floor(cells);
  return f >= -1e9 && f <= 1e9 ? static_cast<int>(f) : -1000000000;
}

class OccupancyMap {
 public:
  OccupancyMap() = default;
  // `cells` row-major, size width*height, values in {-1 unknown, 0..100 occupancy}
  // as in nav_msgs/OccupancyGrid (graded values of scale mode are kept).
  OccupancyMap(int width, int height, double resolution, const Pose2& origin,
               std::vector<int8_t> cells);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Pose2& origin() const { return origin_; }
  const std::vector<int8_t>& cells() const { return cells_; }
  bool empty() const { return cells_.empty(); }

  bool inBounds(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  int index(int i, int j) const { return j * width_ + i; }
  int8_t value(int i, int j) const { return cells_[index(i, j)]; }
  bool isFree(int i, int j) const { const int8_t v = value(i, j); return v >= 0 && v <= kFreeAtMost; }
  bool isOccupied(int i, int j) const { return value(i, j) > kOccupiedAbove; }

  // World (map frame) point -> cell indices (floor); no bounds check.
  void worldToCell(double wx, double wy, int* i, int* j) const;
  // Centre of cell (i, j) in the map frame.
  void cellCenter(int i, int j, double* wx, double* wy) const;

  // Number of free cells.
  int countFree() const;

  // Classes of the 0..100 values: as amcl, only 0 is free; occupied is > 65
  // (map_server's default occupied_thresh) so that scale-mode maps and
  // received grids with graded values keep their walls. The rest is unknown.
  static constexpr int8_t kFreeAtMost = 0;
  static constexpr int8_t kOccupiedAbove = 65;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.0;
  Pose2 origin_;
  double cos_origin_ = 1.0, sin_origin_ = 0.0;
  std::vector<int8_t> cells_;
};

}  // namespace tag_amcl
