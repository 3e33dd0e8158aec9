// Tests include/tag_amcl/filter/free_space_sampler.h.
#include "tag_amcl/filter/free_space_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "testing/ascii_map.h"

namespace tag_amcl {
namespace {

using testing::MapFromAscii;

TEST(FreeSpaceSampler, AllSamplesOnFreeCells) {
  // Two free cells among occupied, unknown and graded ones; origin with yaw.
  const OccupancyMap map = MapFromAscii({"#?5#",
                                         "#.#?",
                                         "##.5"},
                                        0.25, Pose2(3.0, -1.0, 2.0));
  const FreeSpaceSampler sampler(map);
  ASSERT_EQ(sampler.size(), 2u);
  EXPECT_EQ(static_cast<int>(sampler.size()), map.countFree());
  Rng rng(1);
  std::map<std::pair<int, int>, int> hits;
  for (int k = 0; k < 4000; ++k) {
    const Pose2 p = sampler.sample(&rng);
    int i, j;
    map.worldToCell(p.x, p.y, &i, &j);
    ASSERT_TRUE(map.inBounds(i, j));
    ASSERT_TRUE(map.isFree(i, j)) << "sample in cell " << i << "," << j;
    ASSERT_GE(p.yaw, -M_PI);
    ASSERT_LT(p.yaw, M_PI);
    ++hits[{i, j}];
  }
  // Free cells are (1, 1) and (2, 0), each about half of the samples.
  EXPECT_NEAR(hits[std::make_pair(1, 1)], 2000, 200);
  EXPECT_NEAR(hits[std::make_pair(2, 0)], 2000, 200);
}

TEST(FreeSpaceSampler, UniformInsideTheCellAndInYaw) {
  const OccupancyMap map = testing::UniformMap(1, 1, 1.0, 0, Pose2(10.0, 20.0, 0.0));
  const FreeSpaceSampler sampler(map);
  Rng rng(2);
  double sx = 0, sy = 0, syaw = 0, min_x = 1e9, max_x = -1e9;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const Pose2 p = sampler.sample(&rng);
    sx += p.x;
    sy += p.y;
    syaw += p.yaw;
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
  }
  EXPECT_NEAR(sx / n, 10.5, 0.01);
  EXPECT_NEAR(sy / n, 20.5, 0.01);
  EXPECT_NEAR(syaw / n, 0.0, 0.05);
  EXPECT_LT(min_x, 10.01);
  EXPECT_GT(max_x, 10.99);
}

TEST(FreeSpaceSampler, MapWithoutFreeCells) {
  const OccupancyMap map = MapFromAscii({"#?#",
                                         "5#?"},
                                        0.1);
  EXPECT_EQ(FreeSpaceSampler(map).size(), 0u);
  EXPECT_EQ(FreeSpaceSampler(OccupancyMap()).size(), 0u);
}

TEST(FreeSpaceSampler, SameSeedSameSamples) {
  const OccupancyMap map = testing::UniformMap(30, 30, 0.1, 0);
  const FreeSpaceSampler sampler(map);
  Rng a(9), b(9);
  for (int k = 0; k < 100; ++k) {
    const Pose2 pa = sampler.sample(&a), pb = sampler.sample(&b);
    ASSERT_EQ(pa.x, pb.x);
    ASSERT_EQ(pa.yaw, pb.yaw);
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
