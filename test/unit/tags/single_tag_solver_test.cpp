#include "tag_amcl/tags/single_tag_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tag_amcl/common/random.h"
#include "testing/pose_matchers.h"
#include "unit/tags/tag_test_helpers.h"

namespace tag_amcl {
namespace {

using testing::MapTag;
using testing::Observe;

// Paper geometry worked by hand (eqs. 13-15): tag T2 at (0.7, 4) in the map,
// its normal pointing along -y (yaw -90 deg). The robot at (1, 1) facing +y
// (yaw 90 deg) sees T2 at (x 3, y 0.3) in base_link, its normal pointing
// back at the robot (yaw 180 deg). T_base^tag = (3, 0.3, pi), whose inverse
// is (3, 0.3, -pi) [-c x - s y = 3, s x - c y = 0.3 with c = -1, s = 0];
// T_map^tag * that = (0.7 + 0*3 - (-1)*0.3, 4 + (-1)*3 + 0*0.3, -pi/2 - pi)
// = (1, 1, pi/2).
TEST(SingleTagSolverTest, PaperGeometryByHand) {
  const TagMapEntry t2 = MapTag(2, 0.7, 4.0, -M_PI / 2);
  TagObservation o;
  o.id = 2;
  o.position_in_base = {3.0, 0.3};
  o.normal_yaw_in_base = M_PI;
  const TagPoseSolution s = SolveSingleTag(o, t2);
  ASSERT_TRUE(s.ok) << s.why_not;
  EXPECT_POSE_NEAR(s.base_in_map, Pose2(1.0, 1.0, M_PI / 2), 1e-12, 1e-12);
}

TEST(SingleTagSolverTest, ExactOnNoiseFreeInput) {
  for (uint64_t seed = 0; seed < 200; ++seed) {
    Rng rng(seed);
    const TagMapEntry tag = MapTag(1, rng.uniform(-10, 10), rng.uniform(-10, 10),
                                   rng.uniform(-M_PI, M_PI));
    const Pose2 truth = tag.poseInMap() * Pose2(rng.uniform(0.5, 5), rng.uniform(-1, 1),
                                                rng.uniform(-M_PI, M_PI));
    const TagPoseSolution s = SolveSingleTag(Observe(tag, truth), tag);
    ASSERT_TRUE(s.ok) << s.why_not;
    EXPECT_POSE_NEAR(s.base_in_map, truth, 1e-9, 1e-9) << "seed " << seed;
  }
}

TEST(SingleTagSolverTest, RefusesNonFiniteInputAndFarTags) {
  const TagMapEntry tag = MapTag(1, 0, 0);
  TagObservation o = Observe(tag, Pose2(-2, 0, 0));
  o.normal_yaw_in_base = std::numeric_limits<double>::quiet_NaN();
  TagPoseSolution s = SolveSingleTag(o, tag);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not, "tag 1: measured position or normal yaw is not finite");
  s = SolveSingleTag(Observe(tag, Pose2(-9, 0, 0)), tag);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not, "tag 1 at range 9 m is beyond max_range (8 m)");
}

// Eq. 17: the normal-yaw error moves the position by range * eps, so the
// position covariance grows with range faster than the position noise alone.
TEST(SingleTagSolverTest, CovarianceGrowsWithRange) {
  const TagMapEntry tag = MapTag(1, 0, 0, M_PI);
  TagSolverParams params;
  double previous = 0.0;
  for (double range : {1.0, 2.0, 3.0, 5.0}) {
    const TagPoseSolution s = SolveSingleTag(Observe(tag, Pose2(range, 0, M_PI)), tag, params);
    ASSERT_TRUE(s.ok);
    const double lateral = s.covariance(1, 1);
    // Hand-computed: lateral variance = sigma^2 + (range * yaw_sigma)^2.
    const double sigma = params.positionSigma(range);
    EXPECT_NEAR(lateral, sigma * sigma + std::pow(range * params.normal_yaw_sigma, 2), 1e-8);
    EXPECT_NEAR(s.covariance(2, 2), std::pow(params.normal_yaw_sigma, 2), 1e-9);
    EXPECT_GT(lateral, previous);
    previous = lateral;
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
