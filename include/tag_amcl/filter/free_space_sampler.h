#pragma once
// Uniform random poses over the free cells of a map (global localization,
// augmented-MCL recovery): a cell uniformly among the free ones, a point
// uniformly inside it, a yaw uniformly in [-pi, pi). Free cells are indexed
// as runs along the rows (8 bytes per run instead of 4 per free cell).
// sample() draws only from `rng`: the same seed gives the same poses.

#include <cstdint>
#include <vector>

#include "tag_amcl/common/random.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

class FreeSpaceSampler {
 public:
  explicit FreeSpaceSampler(const OccupancyMap& map);
  // Number of free cells.
  size_t size() const { return free_count_; }
  // Requires size() > 0.
  Pose2 sample(Rng* rng) const;

 private:
  struct Run {
    uint32_t first_cell;   // row-major index of the run's first cell
    uint32_t free_before;  // free cells in all earlier runs
  };
  Pose2 origin_;
  double resolution_;
  int width_;
  uint32_t free_count_ = 0;
  std::vector<Run> runs_;
};

}  // namespace tag_amcl
