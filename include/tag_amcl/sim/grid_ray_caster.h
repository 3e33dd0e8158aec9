#pragma once
// Exact ray casting through a 2D grid (Amanatides & Woo, "A fast voxel
// traversal algorithm", Eurographics 1987): a ray visits every cell it
// crosses, in order, and the range to a cell is the distance to the cell
// boundary where the ray enters it, computed in closed form for each boundary
// (never accumulated), so a wall on a cell boundary is hit at its analytic
// distance to rounding error.
//
// The grid is the occupancy map's (origin pose with yaw, resolution) with one
// label byte per cell: 0 lets the ray through, anything else is solid. The
// renderers label cells with their material, the laser with "reaches above
// the scan plane".

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

// Where a ray enters a solid cell.
struct GridRayHit {
  bool hit = false;
  double range = 0.0;  // m from the ray origin
  int i = -1, j = -1;  // cell
  uint8_t label = 0;
  // Outward normal of the face the ray entered through, in the map frame
  // (0, 0 when the ray started inside the cell).
  double normal_x = 0.0, normal_y = 0.0;
};

class GridRayCaster {
 public:
  GridRayCaster() = default;
  // `labels` row-major, width*height, cell (0, 0) lower left (OccupancyMap's
  // layout). Throws std::invalid_argument on a size mismatch.
  GridRayCaster(int width, int height, double resolution, const Pose2& origin,
                std::vector<uint8_t> labels);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Pose2& origin() const { return origin_; }
  uint8_t label(int i, int j) const { return labels_[static_cast<size_t>(j) * width_ + i]; }

  // First solid cell along the ray from (x, y) (map frame) with heading
  // `yaw`, within max_range; hit = false if none.
  GridRayHit cast(double x, double y, double yaw, double max_range) const {
    GridRayHit result;
    traverse(x, y, std::cos(yaw), std::sin(yaw), max_range,
             [&](const GridRayHit& h, double) {
               result = h;
               return false;
             });
    return result;
  }

  // Calls visit(hit, exit_range) for every solid cell along the ray, in
  // order, until visit returns false or the ray leaves the grid or passes
  // max_range. (dir_x, dir_y) must be a unit vector in the map frame.
  template <typename Visit>
  void traverse(double x, double y, double dir_x, double dir_y, double max_range,
                Visit&& visit) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  Pose2 origin_;
  double cos_ = 1.0, sin_ = 0.0;
  std::vector<uint8_t> labels_;
};

template <typename Visit>
void GridRayCaster::traverse(double x, double y, double dir_x, double dir_y, double max_range,
                             Visit&& visit) const {
  if (width_ == 0 || height_ == 0) return;
  // Into the grid frame (origin at the lower-left corner, axes along the grid).
  const double wx = x - origin_.x, wy = y - origin_.y;
  const double px = cos_ * wx + sin_ * wy;
  const double py = -sin_ * wx + cos_ * wy;
  const double dx = cos_ * dir_x + sin_ * dir_y;
  const double dy = -sin_ * dir_x + cos_ * dir_y;
  const double gw = width_ * resolution_, gh = height_ * resolution_;
  constexpr double kInf = std::numeric_limits<double>::infinity();

  // Clip the ray to the grid rectangle (slab test) so an origin outside works.
  double t_start = 0.0, t_end = max_range;
  auto slab = [&](double p, double d, double hi) {
    if (d == 0.0) return p >= 0.0 && p <= hi;
    double t0 = (0.0 - p) / d, t1 = (hi - p) / d;
    if (t0 > t1) std::swap(t0, t1);
    t_start = std::max(t_start, t0);
    t_end = std::min(t_end, t1);
    return t_start <= t_end;
  };
  if (!slab(px, dx, gw) || !slab(py, dy, gh)) return;

  const double sx = px + t_start * dx, sy = py + t_start * dy;
  int i = static_cast<int>(std::floor(sx / resolution_));
  int j = static_cast<int>(std::floor(sy / resolution_));
  // On the far boundary the floor lands one past the last cell.
  if (i >= width_) i = width_ - 1;
  if (j >= height_) j = height_ - 1;
  if (i < 0) i = 0;
  if (j < 0) j = 0;
  const int step_i = dx > 0.0 ? 1 : -1;
  const int step_j = dy > 0.0 ? 1 : -1;
  // Range to the next vertical / horizontal boundary, each from its exact
  // coordinate.
  const double inv_dx = dx != 0.0 ? 1.0 / dx : 0.0;
  const double inv_dy = dy != 0.0 ? 1.0 / dy : 0.0;
  auto next_x = [&](int ci) {
    return dx == 0.0 ? kInf : ((dx > 0.0 ? ci + 1 : ci) * resolution_ - px) * inv_dx;
  };
  auto next_y = [&](int cj) {
    return dy == 0.0 ? kInf : ((dy > 0.0 ? cj + 1 : cj) * resolution_ - py) * inv_dy;
  };
  double t_max_x = next_x(i), t_max_y = next_y(j);
  double t_enter = t_start;
  // Entry face of the first cell: only when the ray came in from outside.
  double nx = 0.0, ny = 0.0;
  if (t_start > 0.0) {
    const double ex = std::fabs(sx - (dx > 0.0 ? 0.0 : gw));
    const double ey = std::fabs(sy - (dy > 0.0 ? 0.0 : gh));
    if (ex <= ey) nx = -step_i; else ny = -step_j;
  }
  while (t_enter <= t_end) {
    const double t_exit = std::min(t_max_x, t_max_y);
    const uint8_t l = labels_[static_cast<size_t>(j) * width_ + i];
    if (l != 0) {
      GridRayHit h;
      h.hit = true;
      h.range = t_enter;
      h.i = i;
      h.j = j;
      h.label = l;
      // Normal back into the map frame.
      h.normal_x = cos_ * nx - sin_ * ny;
      h.normal_y = sin_ * nx + cos_ * ny;
      if (!visit(h, std::min(t_exit, t_end))) return;
    }
    if (t_max_x < t_max_y) {
      i += step_i;
      t_enter = t_max_x;
      t_max_x = next_x(i);
      nx = -step_i;
      ny = 0.0;
      if (i < 0 || i >= width_) return;
    } else {
      j += step_j;
      t_enter = t_max_y;
      t_max_y = next_y(j);
      nx = 0.0;
      ny = -step_j;
      if (j < 0 || j >= height_) return;
    }
  }
}

}  // namespace tag_amcl
