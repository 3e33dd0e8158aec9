#include "tag_amcl/filter/particle_set.h"

#include <cmath>

namespace tag_amcl {

double ParticleSet::normalizeWeights() {
  double total = 0.0;
  for (size_t i = 0; i < size_; ++i) total += weight_[i];
  if (!(total > 0.0) || !std::isfinite(total)) {
    setUniformWeights();
    return total;
  }
  const double inv = 1.0 / total;
  for (size_t i = 0; i < size_; ++i) weight_[i] *= inv;
  return total;
}

}  // namespace tag_amcl
