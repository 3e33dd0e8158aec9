#pragma once
// The one source of randomness of the core: a small, fast, seedable generator
// (xoshiro256+ seeded through splitmix64) with uniform and Gaussian draws.
// Every component takes an Rng& so that a `random_seed` makes runs repeatable.

#include <cmath>
#include <cstdint>

namespace tag_amcl {

namespace internal {
// Tables of the 128-layer ziggurat for the standard normal (Marsaglia &
// Tsang, "The Ziggurat Method for Generating Random Variables", J. Stat.
// Software 5(8), 2000), built once.
struct ZigguratTables {
  uint32_t k[128];  // acceptance thresholds on |hz| per layer
  double w[128];    // layer widths scaled to a 31-bit integer
  double f[128];    // density at the layer edges
};
const ZigguratTables& GetZigguratTables();
}  // namespace internal

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { reseed(seed); }

  void reseed(uint64_t seed) {
    uint64_t z = seed;
    for (uint64_t& word : state_) word = SplitMix64(&z);
  }

  uint64_t next() {
    const uint64_t result = state_[0] + state_[3];
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = (state_[3] << 45) | (state_[3] >> 19);
    return result;
  }

  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift; bias < 2^-32 for
  // the sizes used here).
  uint32_t uniformIndex(uint32_t n) {
    return static_cast<uint32_t>(((next() >> 32) * static_cast<uint64_t>(n)) >> 32);
  }

  // Standard normal draw by the ziggurat method: one 64-bit draw and a table
  // compare in 98.8 % of calls (faster than the polar method, which matters:
  // the motion model draws 3 per particle per update; benchmarks/README.md). The layer
  // index and the value come from different bits of the draw, avoiding the
  // correlation of the original 32-bit version.
  double gaussian() {
    static const internal::ZigguratTables& t = internal::GetZigguratTables();
    const uint64_t bits = next();
    const int layer = static_cast<int>(bits & 127);
    const int32_t hz = static_cast<int32_t>(bits >> 32);
    const uint32_t magnitude = hz < 0 ? 0u - static_cast<uint32_t>(hz) : static_cast<uint32_t>(hz);
    if (magnitude < t.k[layer]) return hz * t.w[layer];
    return gaussianSlowPath(hz, layer);
  }

  // Zero-mean normal draw with standard deviation `sigma` (sigma may be 0).
  double gaussian(double sigma) { return sigma * gaussian(); }

 private:
  // Rejection in the wedges and the tail (random.cpp).
  double gaussianSlowPath(int32_t hz, int layer);
  // Uniform in (0, 1): never 0, for logarithms.
  double uniformOpen() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }

  static uint64_t SplitMix64(uint64_t* x) {
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  uint64_t state_[4];
};

}  // namespace tag_amcl
