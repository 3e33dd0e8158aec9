#include "tag_amcl/map/likelihood_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tag_amcl/map/distance_transform.h"

namespace tag_amcl {

LikelihoodField::LikelihoodField(const OccupancyMap& map, double max_distance)
    : origin_(map.origin()), resolution_(map.resolution()), width_(map.width()), height_(map.height()), max_distance_(max_distance) {
  if (!(max_distance > 0.0) || max_distance > 65.0) {
    throw std::invalid_argument("LikelihoodField: max distance " + std::to_string(max_distance) +
                                " m must be in (0, 65]");
  }
  max_code_ = static_cast<uint16_t>(std::lround(max_distance / kQuantumMetres));
  // One element of padding: the SIMD sensor loop reads codes 32 bits at a time.
  codes_.assign(static_cast<size_t>(width_) * height_ + 1, max_code_);
  if (width_ == 0 || height_ == 0) return;

  std::vector<uint8_t> occupied(static_cast<size_t>(width_) * height_);
  bool any_occupied = false;
  for (int j = 0; j < height_; ++j) {
    for (int i = 0; i < width_; ++i) {
      const bool occ = map.isOccupied(i, j);
      any_occupied |= occ;
      occupied[static_cast<size_t>(j) * width_ + i] = occ;
    }
  }
  if (!any_occupied) return;  // every cell stays at max distance
  const double quanta_per_cell = map.resolution() / kQuantumMetres;
  EuclideanDistanceTransform(occupied, width_, height_, [&](int j, const float* row) {
    uint16_t* out = &codes_[static_cast<size_t>(j) * width_];
    for (int i = 0; i < width_; ++i) {
      const double q = std::min<double>(row[i] * quanta_per_cell, max_code_);
      out[i] = static_cast<uint16_t>(q + 0.5);  // q >= 0: rounds like lround, 5x faster
    }
  });
}

double LikelihoodField::distanceAt(double wx, double wy) const {
  const Pose2 grid_from_map = origin_.inverse();
  double gx, gy;
  grid_from_map.transformPoint(wx, wy, &gx, &gy);
  const int i = CellIndexOf(gx / resolution_);
  const int j = CellIndexOf(gy / resolution_);
  if (i < 0 || j < 0 || i >= width_ || j >= height_) return max_distance_;
  return distance(i, j);
}

}  // namespace tag_amcl
