#include "tag_amcl/sim/grid_ray_caster.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace tag_amcl {

GridRayCaster::GridRayCaster(int width, int height, double resolution, const Pose2& origin,
                             std::vector<uint8_t> labels)
    : width_(width),
      height_(height),
      resolution_(resolution),
      origin_(origin),
      cos_(std::cos(origin.yaw)),
      sin_(std::sin(origin.yaw)),
      labels_(std::move(labels)) {
  if (width < 0 || height < 0 || static_cast<size_t>(width) * height != labels_.size()) {
    throw std::invalid_argument("GridRayCaster: " + std::to_string(width) + "x" +
                                std::to_string(height) + " does not match " +
                                std::to_string(labels_.size()) + " labels");
  }
  if (!(resolution > 0.0)) throw std::invalid_argument("GridRayCaster: resolution must be > 0");
}

}  // namespace tag_amcl
