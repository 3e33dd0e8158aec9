#include "tag_amcl/filter/systematic_resampler.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

void SystematicResample(const ParticleSet& in, size_t n, double offset, ParticleSet* out) {
  out->resize(n);
  const size_t m = in.size();
  if (n == 0 || m == 0) return;
  const double* w = in.weight();
  double total = 0.0;
  for (size_t i = 0; i < m; ++i) total += w[i];
  // Nothing to trust in the weights: resample as if they were uniform.
  const bool uniform = !(total > 0.0) || !std::isfinite(total);
  auto weight = [&](size_t i) { return uniform ? 1.0 : w[i]; };
  if (uniform) total = static_cast<double>(m);
  const double step = total / static_cast<double>(n);
  double cumulative = weight(0);
  size_t source = 0;
  const double uniform_weight = 1.0 / static_cast<double>(n);
  for (size_t k = 0; k < n; ++k) {
    // Tooth k sits at (offset + k)·step; ">=" skips particles of zero
    // weight even for offset 0.
    // Clamped below the total so rounding cannot walk past the last particle
    // of non-zero weight.
    const double tooth =
        std::min((offset + static_cast<double>(k)) * step, std::nextafter(total, 0.0));
    while (tooth >= cumulative && source + 1 < m) {
      ++source;
      cumulative += weight(source);
    }
    out->x()[k] = in.x()[source];
    out->y()[k] = in.y()[source];
    out->yaw()[k] = in.yaw()[source];
    out->weight()[k] = uniform_weight;
  }
}

double EffectiveSampleSize(const ParticleSet& particles) {
  double sum = 0.0, sum_sq = 0.0;
  for (size_t i = 0; i < particles.size(); ++i) {
    const double w = particles.weight()[i];
    sum += w;
    sum_sq += w * w;
  }
  return sum_sq > 0.0 ? sum * sum / sum_sq : 0.0;
}

}  // namespace tag_amcl
