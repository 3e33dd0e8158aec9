#pragma once
// Systematic (low-variance) resampling, O(N): one uniform offset and a comb of
// N equally spaced teeth over the cumulative weights (Probabilistic Robotics,
// table 4.4). Lower variance than multinomial resampling and linear time where
// amcl searches the cumulative weights per sample.

#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/particle_set.h"

namespace tag_amcl {

// Draws `n` particles from `in` (weights need not be normalised; their sum
// must be > 0) into `out`, with uniform weights 1/n. `offset` in [0, 1) is the
// comb's phase (pass rng.uniform()).
void SystematicResample(const ParticleSet& in, size_t n, double offset, ParticleSet* out);

// Effective sample size 1 / Σ w² of normalised weights.
double EffectiveSampleSize(const ParticleSet& particles);

}  // namespace tag_amcl
