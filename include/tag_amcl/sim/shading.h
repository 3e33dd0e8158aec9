#pragma once
// The world's lighting as the renderers use it: one directional light plus
// ambient, and an attenuation with distance (LightingParams in float, built
// once per renderer).

#include <cmath>

#include "tag_amcl/sim/world.h"

namespace tag_amcl {

struct Shading {
  Shading() = default;
  explicit Shading(const LightingParams& l)
      : dir{static_cast<float>(std::cos(l.elevation) * std::cos(l.azimuth)),
            static_cast<float>(std::cos(l.elevation) * std::sin(l.azimuth)),
            static_cast<float>(std::sin(l.elevation))},
        ambient(static_cast<float>(l.ambient)),
        diffuse(static_cast<float>(l.diffuse)),
        inv_atten2(l.attenuation_distance > 0.0
                       ? static_cast<float>(1.0 / (l.attenuation_distance * l.attenuation_distance))
                       : 0.0f) {}

  float dir[3] = {0.0f, 0.0f, 1.0f};  // unit vector towards the light, map frame
  float ambient = 0.0f;
  float diffuse = 0.0f;
  float inv_atten2 = 0.0f;  // 1 / attenuation_distance², 0: no attenuation
};

}  // namespace tag_amcl
