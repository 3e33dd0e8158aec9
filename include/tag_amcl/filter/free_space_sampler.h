#pragma once
// Uniform random poses over the free cells of a map (global localization,
// augmented-MCL recovery): a cell uniformly among the free ones, a point
// uniformly inside it, a yaw uniformly in [-pi, pi).

#include <cstdint>
#include <vector>

#include "tag_amcl/common/random.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

class FreeSpaceSampler {
 public:
  explicit FreeSpaceSampler(const OccupancyMap& map);
  size_t size() const { return free_cells_.size(); }
  // Requires size() > 0.
  Pose2 sample(Rng* rng) const;

 private:
  Pose2 origin_;
  double resolution_;
  int width_;
  std::vector<uint32_t> free_cells_;
};

}  // namespace tag_amcl
