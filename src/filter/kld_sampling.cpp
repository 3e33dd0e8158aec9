#include "tag_amcl/filter/kld_sampling.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

int KldSampleBound(int k, double err, double z, int min_samples, int max_samples) {
  if (k <= 1) return max_samples;
  const double a = 1.0;
  const double b = 2.0 / (9.0 * (k - 1));
  const double x = a - b + std::sqrt(b) * z;
  const double n = std::ceil((k - 1) / (2.0 * err) * x * x * x);
  if (!(n < max_samples)) return max_samples;  // also catches NaN
  return std::max(min_samples, static_cast<int>(n));
}

}  // namespace tag_amcl
