#include "tag_amcl/tags/rigid_alignment_2d.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tag_amcl/common/random.h"
#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

// By hand: p1 = (1, 0), p2 = (-1, 0) with weights 1 and 3; the map points are
// R(90 deg) p + (2, 3): m1 = (2, 4), m2 = (2, 2). Weighted centroids
// p_c = (-0.5, 0), m_c = (2, 2.5); centred p'1 = (1.5, 0), p'2 = (-0.5, 0),
// m'1 = (0, 1.5), m'2 = (0, -0.5). cross = 1 * 2.25 + 3 * 0.25 = 3, dot = 0,
// theta = 90 deg; t = m_c - R(90 deg) p_c = (2, 2.5) - (0, -0.5) = (2, 3).
TEST(RigidAlignment2DTest, WeightedTwoPointsByHand) {
  Pose2 pose;
  ASSERT_TRUE(AlignPoints2D({{1, 0}, {-1, 0}}, {{2, 4}, {2, 2}}, {1.0, 3.0}, &pose));
  EXPECT_POSE_NEAR(pose, Pose2(2, 3, M_PI / 2), 1e-12, 1e-12);
  EXPECT_NEAR(AlignmentResidual(pose, {1, 0}, {2, 4}), 0.0, 1e-12);
  EXPECT_NEAR(AlignmentResidual(pose, {1, 0}, {2, 5}), 1.0, 1e-12);
}

TEST(RigidAlignment2DTest, ExactOnNoiseFreePoints) {
  for (uint64_t seed = 0; seed < 100; ++seed) {
    Rng rng(seed);
    const Pose2 truth(rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-M_PI, M_PI));
    std::vector<Eigen::Vector2d> base, map;
    std::vector<double> weights;
    for (int k = 0; k < 3 + static_cast<int>(seed % 5); ++k) {
      const Eigen::Vector2d p(rng.uniform(-5, 5), rng.uniform(-5, 5));
      double x, y;
      truth.transformPoint(p.x(), p.y(), &x, &y);
      base.push_back(p);
      map.emplace_back(x, y);
      weights.push_back(rng.uniform(0.1, 10));
    }
    Pose2 pose;
    ASSERT_TRUE(AlignPoints2D(base, map, weights, &pose));
    EXPECT_POSE_NEAR(pose, truth, 1e-9, 1e-9) << "seed " << seed;
  }
}

// A heavier weight pulls the fit towards that point's correspondence.
TEST(RigidAlignment2DTest, WeightsPullTheFit) {
  const std::vector<Eigen::Vector2d> base = {{0, 0}, {1, 0}, {0, 1}};
  const std::vector<Eigen::Vector2d> map = {{0, 0}, {1, 0}, {0.1, 1}};  // third point 0.1 off
  Pose2 light, heavy;
  ASSERT_TRUE(AlignPoints2D(base, map, {1, 1, 1}, &light));
  ASSERT_TRUE(AlignPoints2D(base, map, {1, 1, 100}, &heavy));
  EXPECT_LT(AlignmentResidual(heavy, base[2], map[2]), AlignmentResidual(light, base[2], map[2]));
}

TEST(RigidAlignment2DTest, RefusesUndeterminedRotation) {
  Pose2 pose;
  EXPECT_FALSE(AlignPoints2D({{1, 0}}, {{1, 0}}, {1.0}, &pose));                   // one point
  EXPECT_FALSE(AlignPoints2D({{1, 0}, {1, 0}}, {{2, 0}, {2, 0}}, {1, 1}, &pose));  // coincident
  EXPECT_FALSE(AlignPoints2D({{1, 0}, {2, 0}}, {{2, 0}, {3, 0}}, {1, 0}, &pose));  // zero weight
  EXPECT_FALSE(AlignPoints2D({{1, 0}, {2, 0}}, {{2, 0}}, {1, 1}, &pose));          // size mismatch
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
