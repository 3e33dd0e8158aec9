#include "tag_amcl/filter/free_space_sampler.h"

namespace tag_amcl {

FreeSpaceSampler::FreeSpaceSampler(const OccupancyMap& map)
    : origin_(map.origin()), resolution_(map.resolution()), width_(map.width()) {
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (map.isFree(i, j)) free_cells_.push_back(static_cast<uint32_t>(map.index(i, j)));
    }
  }
}

Pose2 FreeSpaceSampler::sample(Rng* rng) const {
  const uint32_t cell = free_cells_[rng->uniformIndex(static_cast<uint32_t>(free_cells_.size()))];
  const double gx = (cell % width_ + rng->uniform()) * resolution_;
  const double gy = (cell / width_ + rng->uniform()) * resolution_;
  double x, y;
  origin_.transformPoint(gx, gy, &x, &y);
  return {x, y, rng->uniform(-M_PI, M_PI)};
}

}  // namespace tag_amcl
