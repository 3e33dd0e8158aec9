#pragma once
// The hot loop the likelihood-field models share: for one particle, the
// distance code of every beam endpoint. Internal header (src/ only).

#include <cmath>
#include <cstdint>

#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/map/likelihood_field.h"

namespace tag_amcl {
namespace internal {

// Precomputed grid geometry: particles are moved into the grid frame once, so
// a map origin with yaw costs nothing per beam.
struct GridView {
  explicit GridView(const LikelihoodField& field)
      : grid_from_map(field.origin().inverse()),
        inv_resolution(static_cast<float>(1.0 / field.resolution())),
        width(field.width()),
        height(field.height()),
        codes(field.data()),
        outside_code(field.maxCode()) {}
  Pose2 grid_from_map;
  float inv_resolution;
  int width, height;
  const uint16_t* codes;
  uint16_t outside_code;
};

// Calls visit(beam_index, code) for every beam of `beams` seen from the base
// pose `base_in_map`.
template <typename Visit>
inline void ForEachEndpointCode(const GridView& grid, const SelectedBeams& beams,
                                const Pose2& base_in_map, Visit&& visit) {
  const Pose2 base_in_grid = grid.grid_from_map * base_in_map;
  // Everything in cells: the loop is a 2x2 affine map and a table load.
  const float k = grid.inv_resolution;
  const float px = static_cast<float>(base_in_grid.x) * k;
  const float py = static_cast<float>(base_in_grid.y) * k;
  const float c = static_cast<float>(std::cos(base_in_grid.yaw)) * k;
  const float s = static_cast<float>(std::sin(base_in_grid.yaw)) * k;
  const float* ex = beams.end_x.data();
  const float* ey = beams.end_y.data();
  const int n = static_cast<int>(beams.size());
  const float w = static_cast<float>(grid.width), h = static_cast<float>(grid.height);
  for (int b = 0; b < n; ++b) {
    const float gx = px + c * ex[b] - s * ey[b];
    const float gy = py + s * ex[b] + c * ey[b];
    // Comparisons on floats keep negative coordinates (which truncate to 0)
    // outside the grid without a floor() call.
    // Cast only inside: a float beyond int range (an endpoint 10^16 m away)
    // cast to int is undefined.
    const bool inside = gx >= 0.0f && gy >= 0.0f && gx < w && gy < h;
    const uint16_t code =
        inside ? grid.codes[static_cast<int>(gy) * grid.width + static_cast<int>(gx)] : grid.outside_code;
    visit(b, code);
  }
}

}  // namespace internal
}  // namespace tag_amcl
