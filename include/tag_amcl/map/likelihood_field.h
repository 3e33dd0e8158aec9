#pragma once
// Distance from every cell of an occupancy map to its nearest occupied cell,
// exact Euclidean (OpenCV's precise distance transform), clipped at
// `max_distance` and stored as 16-bit millimetres: 2 bytes per cell where ROS
// amcl keeps a 16-byte map_cell_t. Cells outside the map read as max_distance.

#include <cstdint>
#include <vector>

#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

class LikelihoodField {
 public:
  // Millimetres per quantisation step of the stored distance.
  static constexpr double kQuantumMetres = 0.001;

  LikelihoodField() = default;
  // max_distance in metres (amcl: laser_likelihood_max_dist), > 0, <= 65 m.
  LikelihoodField(const OccupancyMap& map, double max_distance);

  int width() const { return width_; }
  int height() const { return height_; }
  double maxDistance() const { return max_distance_; }
  // Largest stored code (= max distance in quanta); codes index sensor LUTs.
  uint16_t maxCode() const { return max_code_; }

  // Distance code of cell (i, j) (i, j in bounds).
  uint16_t code(int i, int j) const { return codes_[static_cast<size_t>(j) * width_ + i]; }
  const uint16_t* data() const { return codes_.data(); }

  // Distance in metres at a map-frame point; max_distance outside the map.
  double distanceAt(double wx, double wy) const;
  double distance(int i, int j) const { return code(i, j) * kQuantumMetres; }

  size_t bytesPerCell() const { return sizeof(uint16_t); }

  double resolution() const { return resolution_; }
  // Pose of the grid's lower-left corner in the map frame (the map's origin).
  const Pose2& origin() const { return origin_; }

 private:
  Pose2 origin_;
  double resolution_ = 0.0;
  int width_ = 0;
  int height_ = 0;
  double max_distance_ = 0.0;
  uint16_t max_code_ = 0;
  std::vector<uint16_t> codes_;
};

}  // namespace tag_amcl
