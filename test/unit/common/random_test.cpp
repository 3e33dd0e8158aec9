// Tests include/tag_amcl/common/random.h.
#include "tag_amcl/common/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace tag_amcl {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next(), b.next()) << "draw " << i;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.gaussian(), b.gaussian()) << "gaussian " << i;
}

TEST(Rng, DifferentSeedsDiffer) {
  Rng a(1), b(2);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += a.next() == b.next();
  EXPECT_EQ(equal, 0);
}

TEST(Rng, SeedZeroIsUsable) {
  // splitmix64 seeding: seed 0 must not give the all-zero (stuck) state.
  Rng rng(0);
  const uint64_t first = rng.next();
  bool varied = false;
  for (int i = 0; i < 10; ++i) varied |= rng.next() != first;
  EXPECT_TRUE(varied);
}

TEST(Rng, ReseedRestartsTheSequence) {
  Rng a(7);
  a.gaussian();
  a.reseed(7);
  Rng b(7);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.gaussian(), b.gaussian());
}

TEST(Rng, UniformInUnitInterval) {
  Rng rng(3);
  const int n = 200000;
  double sum = 0.0, lo = 1.0, hi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_LT(lo, 0.001);
  EXPECT_GT(hi, 0.999);
}

TEST(Rng, UniformRange) {
  Rng rng(4);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
}

TEST(Rng, UniformIndexStaysInRangeAndHitsEveryValue) {
  Rng rng(5);
  const uint32_t n = 7;
  std::vector<int> counts(n, 0);
  const int draws = 70000;
  for (int i = 0; i < draws; ++i) {
    const uint32_t k = rng.uniformIndex(n);
    ASSERT_LT(k, n);
    ++counts[k];
  }
  for (uint32_t k = 0; k < n; ++k) {
    // Expected 10000 each; 5 sigma of a binomial is ~ 460.
    EXPECT_NEAR(counts[k], draws / static_cast<int>(n), 500) << "value " << k;
  }
}

TEST(Rng, UniformIndexEdgeSizes) {
  Rng rng(6);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(rng.uniformIndex(1), 0u);
  const uint32_t big = 0xFFFFFFFFu;
  bool upper_half = false;
  for (int i = 0; i < 1000; ++i) {
    const uint32_t k = rng.uniformIndex(big);
    ASSERT_LT(k, big);
    upper_half |= k > big / 2;
  }
  EXPECT_TRUE(upper_half);
}

TEST(Rng, GaussianMeanAndStandardDeviation) {
  Rng rng(8);
  const int n = 200000;
  double sum = 0.0, sum_sq = 0.0;
  int beyond_3_sigma = 0;
  for (int i = 0; i < n; ++i) {
    const double g = rng.gaussian();
    sum += g;
    sum_sq += g * g;
    beyond_3_sigma += std::fabs(g) > 3.0;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(sd, 1.0, 0.01);
  // P(|g| > 3) = 0.0027: about 540 of 200000.
  EXPECT_NEAR(beyond_3_sigma, 540, 120);
}

// The ziggurat's layers, wedges and tail together must give the normal
// density everywhere: binned frequencies against the normal CDF.
TEST(Rng, GaussianHistogramMatchesTheNormalDistribution) {
  Rng rng(21);
  const int n = 1000000;
  const double bin = 0.25, lo = -4.5;
  std::vector<int> counts(36, 0);
  int tail_positive = 0, tail_negative = 0;
  for (int i = 0; i < n; ++i) {
    const double g = rng.gaussian();
    const int k = static_cast<int>(std::floor((g - lo) / bin));
    if (k >= 0 && k < 36) ++counts[k];
    tail_positive += g > 3.4426;  // drawn by the tail algorithm
    tail_negative += g < -3.4426;
  }
  auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (int k = 0; k < 36; ++k) {
    const double expected = n * (cdf(lo + (k + 1) * bin) - cdf(lo + k * bin));
    // 5 standard deviations of a binomial count, at least 5 counts.
    EXPECT_NEAR(counts[k], expected, std::max(5.0, 5.0 * std::sqrt(expected))) << "bin " << k;
  }
  // P(g > 3.4426) = 2.88e-4: about 288 each side.
  EXPECT_NEAR(tail_positive, 288, 85);
  EXPECT_NEAR(tail_negative, 288, 85);
}

TEST(Rng, GaussianWithSigma) {
  Rng rng(9);
  const int n = 100000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double g = rng.gaussian(0.25);
    sum += g;
    sum_sq += g * g;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.25, 0.004);
  EXPECT_NEAR(sum / n, 0.0, 0.004);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(rng.gaussian(0.0), 0.0);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
