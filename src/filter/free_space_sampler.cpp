#include "tag_amcl/filter/free_space_sampler.h"

#include <algorithm>

namespace tag_amcl {

FreeSpaceSampler::FreeSpaceSampler(const OccupancyMap& map)
    : origin_(map.origin()), resolution_(map.resolution()), width_(map.width()) {
  for (int j = 0; j < map.height(); ++j) {
    bool in_run = false;
    for (int i = 0; i < map.width(); ++i) {
      const bool free = map.isFree(i, j);
      if (free && !in_run) runs_.push_back({static_cast<uint32_t>(map.index(i, j)), free_count_});
      in_run = free;
      free_count_ += free ? 1 : 0;
    }
  }
  runs_.shrink_to_fit();
}

Pose2 FreeSpaceSampler::sample(Rng* rng) const {
  // The k-th free cell: the last run starting at or before k, then the offset.
  const uint32_t k = rng->uniformIndex(free_count_);
  const auto run = std::upper_bound(runs_.begin(), runs_.end(), k,
                                    [](uint32_t value, const Run& r) { return value < r.free_before; }) - 1;
  const uint32_t cell = run->first_cell + (k - run->free_before);
  const double gx = (cell % width_ + rng->uniform()) * resolution_;
  const double gy = (cell / width_ + rng->uniform()) * resolution_;
  double x, y;
  origin_.transformPoint(gx, gy, &x, &y);
  return {x, y, rng->uniform(-M_PI, M_PI)};
}

}  // namespace tag_amcl
