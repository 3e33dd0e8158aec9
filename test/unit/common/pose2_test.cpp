// Tests include/tag_amcl/common/pose2.h.
#include "tag_amcl/common/pose2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

const std::vector<Pose2>& SamplePoses() {
  static const std::vector<Pose2> poses = {
      {0, 0, 0},          {1, 2, M_PI / 2},     {-3.5, 0.25, -2.0}, {10, -7, 3.1},
      {0.1, 0.2, -M_PI},  {-1, -1, M_PI - 1e-9}, {5, 5, 0.7}};
  return poses;
}

TEST(Pose2, DefaultIsIdentity) {
  const Pose2 p;
  EXPECT_EQ(p.x, 0.0);
  EXPECT_EQ(p.y, 0.0);
  EXPECT_EQ(p.yaw, 0.0);
}

TEST(Pose2, CompositionHandComputed) {
  // A quarter turn to the left at (1, 2); one metre ahead of it, then 3 m
  // ahead again, lands at (1, 2 + 3).
  const Pose2 a(1, 2, M_PI / 2);
  EXPECT_TRUE(PoseNear(a * Pose2(3, 0, 0), Pose2(1, 5, M_PI / 2), 1e-12));
  // A point to the left of `a` (+y in its frame) is at -x in the parent.
  EXPECT_TRUE(PoseNear(a * Pose2(0, 1, 0.5), Pose2(0, 2, M_PI / 2 + 0.5), 1e-12));
}

TEST(Pose2, CompositionWrapsYaw) {
  const Pose2 c = Pose2(0, 0, 3.0) * Pose2(0, 0, 3.0);
  EXPECT_NEAR(c.yaw, 6.0 - 2.0 * M_PI, 1e-12);
  EXPECT_GE(c.yaw, -M_PI);
  EXPECT_LT(c.yaw, M_PI);
}

TEST(Pose2, InverseHandComputed) {
  // (1, 2, pi/2)^-1 = (-2, 1, -pi/2): R^T (-t).
  EXPECT_TRUE(PoseNear(Pose2(1, 2, M_PI / 2).inverse(), Pose2(-2, 1, -M_PI / 2), 1e-12));
  EXPECT_TRUE(PoseNear(Pose2(3, -4, 0).inverse(), Pose2(-3, 4, 0), 1e-12));
}

TEST(Pose2, InverseRoundTrips) {
  for (const Pose2& p : SamplePoses()) {
    EXPECT_TRUE(PoseNear(p * p.inverse(), Pose2(), 1e-12)) << testing::ToString(p);
    EXPECT_TRUE(PoseNear(p.inverse() * p, Pose2(), 1e-12)) << testing::ToString(p);
    EXPECT_TRUE(PoseNear(p.inverse().inverse(), p, 1e-12)) << testing::ToString(p);
  }
}

TEST(Pose2, CompositionIsAssociative) {
  const auto& poses = SamplePoses();
  for (size_t i = 0; i + 2 < poses.size(); ++i) {
    const Pose2 &a = poses[i], &b = poses[i + 1], &c = poses[i + 2];
    EXPECT_TRUE(PoseNear((a * b) * c, a * (b * c), 1e-9));
  }
}

TEST(Pose2, BetweenRoundTrips) {
  for (const Pose2& from : SamplePoses()) {
    for (const Pose2& to : SamplePoses()) {
      const Pose2 d = Between(from, to);
      EXPECT_TRUE(PoseNear(from * d, to, 1e-9))
          << testing::ToString(from) << " -> " << testing::ToString(to);
    }
  }
}

TEST(Pose2, BetweenIsExpressedInTheFirstFrame) {
  // Robot at (1, 1) facing +y; the target 2 m further along +y is straight ahead.
  EXPECT_TRUE(PoseNear(Between(Pose2(1, 1, M_PI / 2), Pose2(1, 3, M_PI / 2)), Pose2(2, 0, 0), 1e-12));
  // Across the yaw seam: 179 deg -> -179 deg is a +2 deg turn.
  const Pose2 d = Between(Pose2(0, 0, M_PI - 0.0175), Pose2(0, 0, -M_PI + 0.0175));
  EXPECT_NEAR(d.yaw, 0.035, 1e-12);
}

TEST(Pose2, TransformPoint) {
  double x, y;
  Pose2(1, 2, M_PI / 2).transformPoint(1, 0, &x, &y);
  EXPECT_NEAR(x, 1.0, 1e-12);
  EXPECT_NEAR(y, 3.0, 1e-12);
  Pose2(1, 2, M_PI).transformPoint(1, 1, &x, &y);
  EXPECT_NEAR(x, 0.0, 1e-12);
  EXPECT_NEAR(y, 1.0, 1e-12);
}

TEST(Pose2, IsFinite) {
  EXPECT_TRUE(Pose2(1, 2, 3).isFinite());
  EXPECT_FALSE(Pose2(std::nan(""), 0, 0).isFinite());
  EXPECT_FALSE(Pose2(0, std::numeric_limits<double>::infinity(), 0).isFinite());
  EXPECT_FALSE(Pose2(0, 0, std::nan("")).isFinite());
}

TEST(PoseNearHelper, ComparesYawAcrossTheSeamAndRejectsFarPoses) {
  EXPECT_TRUE(PoseNear(Pose2(0, 0, M_PI), Pose2(0, 0, -M_PI), 1e-12));
  EXPECT_FALSE(PoseNear(Pose2(0, 0, 0), Pose2(0.2, 0, 0), 0.1));
  EXPECT_FALSE(PoseNear(Pose2(0, 0, 0), Pose2(0, 0, 0.2), 0.1));
  EXPECT_FALSE(PoseNear(Pose2(std::nan(""), 0, 0), Pose2(0, 0, 0), 1.0));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
