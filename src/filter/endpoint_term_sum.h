#pragma once
// The sensor update's hot loop, shared by the likelihood-field models: for
// every particle i, sums[i] = Σ_b table[code of beam b's endpoint seen from
// particle i]. Runs eight particles per AVX2 register when the CPU has AVX2
// (chosen once at run time), otherwise the scalar loop; both give bit-identical
// sums (same float operations in the same order, no FMA contraction).
// Internal header (src/ only).

#include "beam_endpoint_codes.h"
#include "tag_amcl/filter/particle_set.h"

namespace tag_amcl {
namespace internal {

void SumEndpointTerms(const GridView& grid, const SelectedBeams& beams,
                      const ParticleSet& particles, const float* table, float* sums);

// The two implementations, exposed for tests and benchmarks.
void SumEndpointTermsScalar(const GridView& grid, const SelectedBeams& beams,
                            const ParticleSet& particles, size_t begin, size_t end,
                            const float* table, float* sums);
// Returns false (and does nothing) when the build or the CPU lacks AVX2.
bool SumEndpointTermsAvx2(const GridView& grid, const SelectedBeams& beams,
                          const ParticleSet& particles, const float* table, float* sums);

}  // namespace internal
}  // namespace tag_amcl
