// Tests include/tag_amcl/filter/systematic_resampler.h.
#include "tag_amcl/filter/systematic_resampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace tag_amcl {
namespace {

// Particle i sits at x = i so that copies can be counted.
ParticleSet Weighted(const std::vector<double>& weights) {
  ParticleSet set(weights.size());
  set.resize(weights.size());
  for (size_t i = 0; i < weights.size(); ++i) {
    set.setPose(i, Pose2(static_cast<double>(i), -static_cast<double>(i), 0.1 * i));
    set.weight()[i] = weights[i];
  }
  return set;
}

std::vector<int> Counts(const ParticleSet& out, size_t m) {
  std::vector<int> counts(m, 0);
  for (size_t k = 0; k < out.size(); ++k) ++counts[static_cast<size_t>(std::lround(out.x()[k]))];
  return counts;
}

TEST(SystematicResample, DeterministicCountsForKnownWeights) {
  // Weights 0.1 0.2 0.3 0.4, 10 teeth at 0.05, 0.15, ..., 0.95:
  // cumulative 0.1 | 0.3 | 0.6 | 1.0 -> 1, 2, 3, 4 copies.
  const ParticleSet in = Weighted({0.1, 0.2, 0.3, 0.4});
  ParticleSet out;
  SystematicResample(in, 10, 0.5, &out);
  ASSERT_EQ(out.size(), 10u);
  EXPECT_EQ(Counts(out, 4), (std::vector<int>{1, 2, 3, 4}));
  for (size_t k = 0; k < out.size(); ++k) EXPECT_DOUBLE_EQ(out.weight()[k], 0.1);
}

TEST(SystematicResample, UnnormalisedWeights) {
  ParticleSet out;
  SystematicResample(Weighted({1, 2, 3, 4}), 10, 0.5, &out);
  EXPECT_EQ(Counts(out, 4), (std::vector<int>{1, 2, 3, 4}));
}

TEST(SystematicResample, OutputInSourceOrderWithFullPoses) {
  ParticleSet out;
  SystematicResample(Weighted({0.5, 0.0, 0.5}), 4, 0.5, &out);
  ASSERT_EQ(out.size(), 4u);
  const double expected_x[] = {0, 0, 2, 2};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(out.x()[k], expected_x[k]);
    EXPECT_EQ(out.y()[k], -expected_x[k]);
    EXPECT_DOUBLE_EQ(out.yaw()[k], 0.1 * expected_x[k]);
  }
}

TEST(SystematicResample, OutputSizeIsTheRequestedSize) {
  const ParticleSet in = Weighted({1, 2, 3, 4});
  ParticleSet out;
  // 3 teeth of step 10/3 at 1.667, 5, 8.333: cumulative 1 | 3 | 6 | 10.
  SystematicResample(in, 3, 0.5, &out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(Counts(out, 4), (std::vector<int>{0, 1, 1, 1}));
  SystematicResample(in, 1000, 0.5, &out);
  ASSERT_EQ(out.size(), 1000u);
  EXPECT_EQ(Counts(out, 4), (std::vector<int>{100, 200, 300, 400}));
  SystematicResample(in, 0, 0.5, &out);
  EXPECT_EQ(out.size(), 0u);
}

TEST(SystematicResample, CountsWithinOneOfTheExpectationForAnyOffset) {
  // The low-variance property: copies of i are floor or ceil of n w_i.
  const std::vector<double> w = {0.013, 0.2, 0.077, 0.31, 0.0, 0.4};
  const ParticleSet in = Weighted(w);
  ParticleSet out;
  for (double offset : {0.0, 0.1, 0.37, 0.5, 0.93, 0.999999}) {
    SystematicResample(in, 100, offset, &out);
    const auto counts = Counts(out, w.size());
    for (size_t i = 0; i < w.size(); ++i) {
      EXPECT_LE(std::fabs(counts[i] - 100 * w[i]), 1.0 + 1e-9) << "particle " << i << " offset " << offset;
    }
  }
}

// A zero-weight particle has no support: it must never be copied, whatever
// the offset in [0, 1). With offset 0 the first tooth sits at 0, and
// `tooth > cumulative` is false for a leading zero weight (0 > 0).
TEST(SystematicResample, NeverCopiesAZeroWeightParticle) {
  const ParticleSet in = Weighted({0.0, 1.0, 0.0, 1.0, 0.0});
  ParticleSet out;
  for (double offset : {0.0, 1e-12, 0.25, 0.5, 0.75, std::nextafter(1.0, 0.0)}) {
    SystematicResample(in, 10, offset, &out);
    const auto counts = Counts(out, 5);
    EXPECT_EQ(counts[0], 0) << "offset " << offset;
    EXPECT_EQ(counts[2], 0) << "offset " << offset;
    EXPECT_EQ(counts[4], 0) << "offset " << offset;
    EXPECT_EQ(counts[1] + counts[3], 10) << "offset " << offset;
  }
}

// Same property at the far end: the last tooth, accumulated by repeated
// addition, may pass the total through rounding and reach a trailing
// zero-weight particle.
TEST(SystematicResample, NeverCopiesATrailingZeroWeightParticle) {
  std::vector<double> w(1000, 0.0);
  for (size_t i = 0; i < 900; ++i) w[i] = 0.1 + 0.001 * (i % 7);
  const ParticleSet in = Weighted(w);
  ParticleSet out;
  for (double offset : {0.5, 0.9, std::nextafter(1.0, 0.0)}) {
    SystematicResample(in, 100000, offset, &out);
    const auto counts = Counts(out, w.size());
    int trailing = 0;
    for (size_t i = 900; i < w.size(); ++i) trailing += counts[i];
    EXPECT_EQ(trailing, 0) << "offset " << offset;
  }
}

// The header asks for a positive sum; with all-zero weights the only sane
// reading is "no information", i.e. uniform (as ParticleSet::normalizeWeights
// does), not n copies of particle 0.
TEST(SystematicResample, AllZeroWeightsAreTreatedAsUniform) {
  const ParticleSet in = Weighted({0, 0, 0, 0});
  ParticleSet out;
  SystematicResample(in, 4, 0.5, &out);
  ASSERT_EQ(out.size(), 4u);
  for (size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(out.weight()[k], 0.25);
  EXPECT_EQ(Counts(out, 4), (std::vector<int>{1, 1, 1, 1}));
}

TEST(SystematicResample, EmptyInput) {
  ParticleSet in, out;
  SystematicResample(in, 0, 0.5, &out);
  EXPECT_EQ(out.size(), 0u);
}

TEST(SystematicResample, LinearTime) {
  // O(N): ten times the particles costs about ten times the time (not 100x).
  auto time_for = [](size_t n) {
    std::vector<double> w(n);
    for (size_t i = 0; i < n; ++i) w[i] = 1.0 + (i % 13);
    const ParticleSet in = Weighted(w);
    ParticleSet out(n);
    double best = 1e9;  // the fastest of several runs: robust to a busy machine
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      SystematicResample(in, n, 0.3, &out);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
  };
  time_for(20000);  // warm up
  const double small = time_for(20000), large = time_for(200000);
  EXPECT_LT(large, 40.0 * small + 1e-3) << "20k: " << small << " s, 200k: " << large << " s";
}

TEST(EffectiveSampleSize, KnownValues) {
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Weighted({0.25, 0.25, 0.25, 0.25})), 4.0);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Weighted({1, 0, 0, 0})), 1.0);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Weighted({0.5, 0.5, 0, 0})), 2.0);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Weighted({2, 2})), 2.0);  // unnormalised
  // (0.1 + 0.9)^2 / (0.01 + 0.81) = 1.2195
  EXPECT_NEAR(EffectiveSampleSize(Weighted({0.1, 0.9})), 1.0 / 0.82, 1e-12);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(Weighted({0, 0})), 0.0);
  EXPECT_DOUBLE_EQ(EffectiveSampleSize(ParticleSet()), 0.0);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
