#pragma once
// A cheap, approximately normal draw for per-pixel image noise: about a
// million draws per frame, where a polar-method Gaussian per pixel would
// cost more than the rendering. Not for the filter (tails end at 3.46 sigma).

#include <cstdint>

#include "tag_amcl/common/random.h"

namespace tag_amcl {

// An approximately standard normal draw from one 64-bit word: the sum of
// four 16-bit uniforms (Irwin-Hall, n = 4), centred and scaled to unit
// variance. Its tails end at 3.46 sigma, which is fine for sensor noise.
inline float FastGaussian(Rng* rng) {
  const uint64_t w = rng->next();
  const float sum = static_cast<float>((w & 0xffff) + ((w >> 16) & 0xffff) + ((w >> 32) & 0xffff) +
                                       ((w >> 48) & 0xffff));
  return (sum * (1.0f / 65536.0f) - 2.0f) * 1.7320508f;
}

}  // namespace tag_amcl
