#include "endpoint_term_sum.h"

namespace tag_amcl {
namespace internal {

void SumEndpointTermsScalar(const GridView& grid, const SelectedBeams& beams,
                            const ParticleSet& particles, size_t begin, size_t end,
                            const float* table, float* sums) {
  for (size_t i = begin; i < end; ++i) {
    float sum = 0.0f;
    ForEachEndpointCode(grid, beams, particles.pose(i),
                        [&sum, table](int, uint16_t code) { sum += table[code]; });
    sums[i] = sum;
  }
}

void SumEndpointTerms(const GridView& grid, const SelectedBeams& beams,
                      const ParticleSet& particles, const float* table, float* sums) {
  if (SumEndpointTermsAvx2(grid, beams, particles, table, sums)) return;
  SumEndpointTermsScalar(grid, beams, particles, 0, particles.size(), table, sums);
}

#ifndef TAG_AMCL_WITH_AVX2
bool SumEndpointTermsAvx2(const GridView&, const SelectedBeams&, const ParticleSet&, const float*,
                          float*) {
  return false;
}
#endif

}  // namespace internal
}  // namespace tag_amcl
