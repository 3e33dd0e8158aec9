#include "tag_amcl/map/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace tag_amcl {

OccupancyMap::OccupancyMap(int width, int height, double resolution, const Pose2& origin,
                           std::vector<int8_t> cells)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_(origin),
      cos_origin_(std::cos(origin.yaw)),
      sin_origin_(std::sin(origin.yaw)),
      cells_(std::move(cells)) {
  if (width < 0 || height < 0 || static_cast<size_t>(width) * height != cells_.size()) {
    throw std::invalid_argument("OccupancyMap: " + std::to_string(width) + "x" +
                                std::to_string(height) + " does not match " +
                                std::to_string(cells_.size()) + " cells");
  }
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("OccupancyMap: resolution must be a positive number");
  }
}

void OccupancyMap::worldToCell(double wx, double wy, int* i, int* j) const {
  const double dx = wx - origin_.x, dy = wy - origin_.y;
  const double lx = cos_origin_ * dx + sin_origin_ * dy;
  const double ly = -sin_origin_ * dx + cos_origin_ * dy;
  *i = CellIndexOf(lx / resolution_);
  *j = CellIndexOf(ly / resolution_);
}

void OccupancyMap::cellCenter(int i, int j, double* wx, double* wy) const {
  const double lx = (i + 0.5) * resolution_, ly = (j + 0.5) * resolution_;
  *wx = origin_.x + cos_origin_ * lx - sin_origin_ * ly;
  *wy = origin_.y + sin_origin_ * lx + cos_origin_ * ly;
}

int OccupancyMap::countFree() const {
  return static_cast<int>(std::count_if(cells_.begin(), cells_.end(), [](int8_t v) {
    return v >= 0 && v <= kFreeAtMost;
  }));
}

}  // namespace tag_amcl
