// Tests include/tag_amcl/filter/particle_set.h.
#include "tag_amcl/filter/particle_set.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tag_amcl {
namespace {

TEST(ParticleSet, CapacityAndSize) {
  ParticleSet set(10);
  EXPECT_EQ(set.capacity(), 10u);
  EXPECT_EQ(set.size(), 0u);
  EXPECT_TRUE(set.empty());
  const double* storage = set.x();
  set.resize(7);
  EXPECT_EQ(set.size(), 7u);
  EXPECT_EQ(set.x(), storage) << "resizing within the capacity must not reallocate";
  set.resize(20);
  EXPECT_EQ(set.size(), 20u);
  EXPECT_GE(set.capacity(), 20u);
  set.reserve(5);
  EXPECT_EQ(set.size(), 5u);
}

TEST(ParticleSet, PoseRoundTrip) {
  ParticleSet set(3);
  set.resize(3);
  set.setPose(1, Pose2(1.5, -2.5, 0.25));
  const Pose2 p = set.pose(1);
  EXPECT_EQ(p.x, 1.5);
  EXPECT_EQ(p.y, -2.5);
  EXPECT_EQ(p.yaw, 0.25);
  EXPECT_EQ(set.x()[1], 1.5);
  EXPECT_EQ(set.yaw()[1], 0.25);
}

TEST(ParticleSet, UniformWeights) {
  ParticleSet set(4);
  set.resize(4);
  set.setUniformWeights();
  for (size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(set.weight()[i], 0.25);
  ParticleSet empty;
  EXPECT_NO_THROW(empty.setUniformWeights());
}

TEST(ParticleSet, NormalizeWeights) {
  ParticleSet set(4);
  set.resize(4);
  const double w[] = {1, 3, 0, 4};
  for (int i = 0; i < 4; ++i) set.weight()[i] = w[i];
  EXPECT_DOUBLE_EQ(set.normalizeWeights(), 8.0);
  EXPECT_DOUBLE_EQ(set.weight()[0], 0.125);
  EXPECT_DOUBLE_EQ(set.weight()[1], 0.375);
  EXPECT_DOUBLE_EQ(set.weight()[2], 0.0);
  EXPECT_DOUBLE_EQ(set.weight()[3], 0.5);
}

TEST(ParticleSet, NormalizeZeroOrNonFiniteWeightsGivesUniform) {
  ParticleSet set(4);
  set.resize(4);
  for (int i = 0; i < 4; ++i) set.weight()[i] = 0.0;
  EXPECT_DOUBLE_EQ(set.normalizeWeights(), 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(set.weight()[i], 0.25);
  set.weight()[2] = NAN;
  EXPECT_TRUE(std::isnan(set.normalizeWeights()));
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(set.weight()[i], 0.25);
  set.weight()[2] = INFINITY;
  set.normalizeWeights();
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(set.weight()[i], 0.25);
}

TEST(ParticleSet, Swap) {
  ParticleSet a(2), b(3);
  a.resize(2);
  b.resize(3);
  a.setPose(0, Pose2(1, 1, 1));
  b.setPose(0, Pose2(2, 2, 2));
  a.swap(b);
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(b.size(), 2u);
  EXPECT_EQ(a.pose(0).x, 2.0);
  EXPECT_EQ(b.pose(0).x, 1.0);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
