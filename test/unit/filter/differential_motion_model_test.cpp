// Tests include/tag_amcl/filter/differential_motion_model.h.
#include "tag_amcl/filter/differential_motion_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "testing/particle_stats.h"
#include "testing/pose_matchers.h"
#include "unit/filter/motion_model_test_fixture.h"

namespace tag_amcl {
namespace {

using testing::ComputeSampleStats;
using testing::ParticlesAt;
using testing::PoseNear;

using testing::Alphas;  // alpha5 0: the differential model does not read it

class DiffZeroNoise : public testing::ZeroNoiseMotionTest<DifferentialMotionModel> {};

TEST_P(DiffZeroNoise, ForwardInTheParticlesFrame) {
  // Odometry drives 1 m along its +x; a particle facing map +y goes 1 m along +y.
  EXPECT_TRUE(PoseNear(move(Pose2(2, 3, M_PI / 2), Pose2(0, 0, 0), Pose2(1, 0, 0)),
                       Pose2(2, 4, M_PI / 2), 1e-12));
}

TEST_P(DiffZeroNoise, ArbitraryMotionIsTheRelativeOdometry) {
  const Pose2 odom_before(1.0, 1.0, 0.3);
  const Pose2 delta(0.5, 0.2, 0.4);  // in the robot's frame at odom_before
  const Pose2 odom_now = odom_before * delta;
  for (const Pose2& start : {Pose2(0, 0, 0), Pose2(-4, 2, 2.5), Pose2(3, -1, -3.0)}) {
    EXPECT_TRUE(PoseNear(move(start, odom_before, odom_now), start * delta, 1e-9))
        << testing::ToString(start);
  }
}

TEST_P(DiffZeroNoise, PureRotation) {
  EXPECT_TRUE(PoseNear(move(Pose2(1, 2, 3), Pose2(5, 5, 0), Pose2(5, 5, 1)), Pose2(1, 2, 4 - 2 * M_PI),
                       1e-12));
}

TEST_P(DiffZeroNoise, RotationAcrossThePiSeam) {
  // Odometry yaw 3.0 -> -3.0 is a +0.283 rad turn, not -6 rad.
  const Pose2 p = move(Pose2(0, 0, 0), Pose2(0, 0, 3.0), Pose2(0, 0, -3.0));
  EXPECT_NEAR(p.yaw, 2 * M_PI - 6.0, 1e-12);
}

TEST_P(DiffZeroNoise, DrivingBackwards) {
  EXPECT_TRUE(PoseNear(move(Pose2(0, 0, M_PI / 2), Pose2(0, 0, 0), Pose2(-1, 0, 0)),
                       Pose2(0, -1, M_PI / 2), 1e-12));
  // Backwards on an arc.
  const Pose2 delta(-0.8, 0.1, -0.2);
  EXPECT_TRUE(PoseNear(move(Pose2(1, 1, 1), Pose2(), delta), Pose2(1, 1, 1) * delta, 1e-9));
}

TEST_P(DiffZeroNoise, NoMotionNoChange) {
  EXPECT_TRUE(PoseNear(move(Pose2(1, 2, 0.5), Pose2(3, 3, 3), Pose2(3, 3, 3)), Pose2(1, 2, 0.5), 0.0));
}

TEST_P(DiffZeroNoise, MovesEveryParticle) {
  ParticleSet set = ParticlesAt(Pose2(), 5);
  set.setPose(3, Pose2(1, 1, M_PI));
  model_.apply(Pose2(), Pose2(0.5, 0, 0), &set, &rng_);
  EXPECT_TRUE(PoseNear(set.pose(0), Pose2(0.5, 0, 0), 1e-12));
  EXPECT_TRUE(PoseNear(set.pose(4), Pose2(0.5, 0, 0), 1e-12));
  EXPECT_TRUE(PoseNear(set.pose(3), Pose2(0.5, 1, M_PI), 1e-12));
}

INSTANTIATE_TEST_SUITE_P(LegacyAndCorrected, DiffZeroNoise, ::testing::Values(false, true));

// A tiny sideways translation (< 1 cm) is taken as a pure turn, as amcl does:
// the particle moves along its heading, not sideways.
TEST(DifferentialMotionModel, BelowOneCentimetreTheMotionHeadingIsIgnored) {
  DifferentialMotionModel model(Alphas(0, 0, 0, 0), true);
  Rng rng(1);
  ParticleSet set = ParticlesAt(Pose2(), 1);
  model.apply(Pose2(), Pose2(0.0, 0.005, 0.0), &set, &rng);
  EXPECT_NEAR(set.pose(0).x, 0.005, 1e-12);
  EXPECT_NEAR(set.pose(0).y, 0.0, 1e-12);
}

// --- Noise -------------------------------------------------------------------

constexpr size_t kSamples = 20000;

testing::SampleStats MoveMany(const MotionModelParams& p, bool corrected, const Pose2& start,
                              const Pose2& odom_before, const Pose2& odom_now, uint64_t seed = 3) {
  return testing::MoveSamples<DifferentialMotionModel>(p, corrected, start, odom_before, odom_now, seed, kSamples);
}

TEST(DifferentialMotionModel, CorrectedUsesTheSquareRootOfTheVariance) {
  // 1 m forward, only alpha3 (translation from translation) = 0.04:
  // corrected sd = sqrt(0.04 * 1^2) = 0.2; legacy uses 0.04 itself as the sd.
  const auto corrected = MoveMany(Alphas(0, 0, 0.04, 0), true, Pose2(), Pose2(), Pose2(1, 0, 0));
  const auto legacy = MoveMany(Alphas(0, 0, 0.04, 0), false, Pose2(), Pose2(), Pose2(1, 0, 0));
  EXPECT_NEAR(corrected.sd_x, 0.2, 0.2 * 0.03);
  EXPECT_NEAR(legacy.sd_x, 0.04, 0.04 * 0.03);
  // No rotation noise terms are non-zero: no lateral or heading spread.
  EXPECT_LT(corrected.sd_y, 1e-9);
  EXPECT_LT(corrected.sd_yaw, 1e-9);
  EXPECT_NEAR(corrected.mean.x, 1.0, 0.005);

  // 2 m: variance 0.04 * 4 -> sd 0.4 (corrected); legacy sd 0.16.
  EXPECT_NEAR(MoveMany(Alphas(0, 0, 0.04, 0), true, Pose2(), Pose2(), Pose2(2, 0, 0)).sd_x, 0.4, 0.012);
  EXPECT_NEAR(MoveMany(Alphas(0, 0, 0.04, 0), false, Pose2(), Pose2(), Pose2(2, 0, 0)).sd_x, 0.16,
              0.005);
}

TEST(DifferentialMotionModel, RotationNoiseFromRotation) {
  // Pure 1 rad turn, alpha1 = 0.09: the whole turn is rot2, sd sqrt(0.09) = 0.3.
  const auto s = MoveMany(Alphas(0.09, 0, 0, 0), true, Pose2(), Pose2(), Pose2(0, 0, 1));
  EXPECT_NEAR(s.sd_yaw, 0.3, 0.3 * 0.03);
  EXPECT_NEAR(s.mean.yaw, 1.0, 0.01);
  EXPECT_LT(s.sd_x, 1e-9);
  const auto legacy = MoveMany(Alphas(0.09, 0, 0, 0), false, Pose2(), Pose2(), Pose2(0, 0, 1));
  EXPECT_NEAR(legacy.sd_yaw, 0.09, 0.09 * 0.03);
}

TEST(DifferentialMotionModel, TranslationNoiseFromRotation) {
  // Pure 1 rad turn, alpha4 = 0.16: trans sd = sqrt(0.16 * (0^2 + 1^2)) = 0.4
  // along the heading (amcl's model moves a turning robot with noise).
  const auto s = MoveMany(Alphas(0, 0, 0, 0.16), true, Pose2(), Pose2(), Pose2(0, 0, 1));
  EXPECT_NEAR(s.sd_x, 0.4, 0.4 * 0.03);
  EXPECT_LT(s.sd_y, 1e-9);
  EXPECT_LT(s.sd_yaw, 1e-9);
}

TEST(DifferentialMotionModel, RotationNoiseFromTranslation) {
  // 1 m forward, alpha2 = 0.01: rot1 and rot2 each get sd 0.1; yaw = rot1 + rot2
  // -> sd 0.1 * sqrt(2).
  const auto s = MoveMany(Alphas(0, 0.01, 0, 0), true, Pose2(), Pose2(), Pose2(1, 0, 0));
  EXPECT_NEAR(s.sd_yaw, 0.1 * std::sqrt(2.0), 0.1 * std::sqrt(2.0) * 0.03);
}

TEST(DifferentialMotionModel, BackwardsIsNotAHalfTurnForTheNoise) {
  // Driving 1 m backwards is rot1 = pi, trans 1, rot2 = -pi; measured modulo
  // pi the rotations are 0, so alpha1 adds no heading noise.
  const auto s = MoveMany(Alphas(0.5, 0, 0, 0), true, Pose2(), Pose2(), Pose2(-1, 0, 0));
  EXPECT_LT(s.sd_yaw, 1e-9);
  EXPECT_TRUE(PoseNear(s.mean, Pose2(-1, 0, 0), 1e-9));
}

TEST(DifferentialMotionModel, SpreadGrowsWithAlpha) {
  const Pose2 odom_now = Pose2(0.5, 0.5, 0.2) * Pose2(1.0, 0.3, 0.6);
  testing::ExpectSpreadGrowsWithAlpha(
      [&](double a) { return MoveMany(Alphas(a, a, a, a), true, Pose2(1, 1, 0), Pose2(0.5, 0.5, 0.2), odom_now); });
}

TEST(DifferentialMotionModel, NoisyMeanFollowsTheOdometry) {
  const Pose2 delta(1.0, 0.3, 0.4);
  const auto s = MoveMany(Alphas(0.01, 0.01, 0.01, 0.01), true, Pose2(2, -1, 0.5), Pose2(), delta);
  EXPECT_TRUE(PoseNear(s.mean, Pose2(2, -1, 0.5) * delta, 0.01, 0.01));
}

TEST(DifferentialMotionModel, SameSeedSameResult) {
  const auto a = MoveMany(Alphas(0.1, 0.1, 0.1, 0.1), true, Pose2(), Pose2(), Pose2(1, 0, 1), 77);
  const auto b = MoveMany(Alphas(0.1, 0.1, 0.1, 0.1), true, Pose2(), Pose2(), Pose2(1, 0, 1), 77);
  EXPECT_EQ(a.mean.x, b.mean.x);
  EXPECT_EQ(a.sd_yaw, b.sd_yaw);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
