// Tests include/tag_amcl/filter/kld_sampling.h.
#include "tag_amcl/filter/kld_sampling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tag_amcl {
namespace {

TEST(KldSampleBound, OneBinOrFewerGivesMax) {
  EXPECT_EQ(KldSampleBound(1, 0.01, 0.99, 100, 5000), 5000);
  EXPECT_EQ(KldSampleBound(0, 0.01, 0.99, 100, 5000), 5000);
  EXPECT_EQ(KldSampleBound(-3, 0.01, 0.99, 100, 5000), 5000);
}

TEST(KldSampleBound, HandComputedValues) {
  // k = 10: b = 2/81, x = 1 - b + sqrt(b) * 0.99 = 1.1308721,
  // n = ceil(9 / 0.02 * x^3) = ceil(650.808) = 651.
  EXPECT_EQ(KldSampleBound(10, 0.01, 0.99, 1, 100000), 651);
  // k = 2: x = 1.2444738, n = ceil(50 * 1.927309) = ceil(96.365) = 97.
  EXPECT_EQ(KldSampleBound(2, 0.01, 0.99, 1, 100000), 97);
  // k = 36: n = ceil(2159.104) = 2160.
  EXPECT_EQ(KldSampleBound(36, 0.01, 0.99, 1, 100000), 2160);
  // Looser error halves the count (up to the ceiling): k = 10, err = 0.02.
  EXPECT_EQ(KldSampleBound(10, 0.02, 0.99, 1, 100000), 326);
}

TEST(KldSampleBound, ClampedToMinAndMax) {
  EXPECT_EQ(KldSampleBound(2, 0.01, 0.99, 100, 5000), 100);   // 97 -> min
  EXPECT_EQ(KldSampleBound(10, 0.01, 0.99, 100, 500), 500);   // 651 -> max
  EXPECT_EQ(KldSampleBound(100000, 0.01, 0.99, 100, 5000), 5000);
  EXPECT_EQ(KldSampleBound(10, 0.01, 0.99, 651, 651), 651);
}

TEST(KldSampleBound, MonotoneInK) {
  int last = 0;
  for (int k = 2; k < 3000; ++k) {
    const int n = KldSampleBound(k, 0.01, 0.99, 1, 10000000);
    ASSERT_GE(n, last) << "k " << k;
    last = n;
  }
  EXPECT_GT(last, 100000);
}

TEST(KldSampleBound, TighterErrorOrHigherQuantileNeedsMore) {
  EXPECT_GT(KldSampleBound(50, 0.005, 0.99, 1, 10000000), KldSampleBound(50, 0.01, 0.99, 1, 10000000));
  EXPECT_GT(KldSampleBound(50, 0.01, 2.33, 1, 10000000), KldSampleBound(50, 0.01, 0.99, 1, 10000000));
}

TEST(KldSampleBound, HugeOrUndefinedBoundsGiveMax) {
  // (k-1)/(2 err) overflows int: the max, not a wrapped negative count.
  EXPECT_EQ(KldSampleBound(5000, 1e-12, 0.99, 10, 5000), 5000);
  EXPECT_EQ(KldSampleBound(10, std::nan(""), 0.99, 10, 5000), 5000);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
