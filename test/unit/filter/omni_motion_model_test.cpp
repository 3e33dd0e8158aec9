// Tests include/tag_amcl/filter/omni_motion_model.h.
#include "tag_amcl/filter/omni_motion_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/particle_stats.h"
#include "testing/pose_matchers.h"
#include "unit/filter/motion_model_test_fixture.h"

namespace tag_amcl {
namespace {

using testing::ComputeSampleStats;
using testing::ParticlesAt;
using testing::PoseNear;

using testing::Alphas;

class OmniZeroNoise : public testing::ZeroNoiseMotionTest<OmniMotionModel> {};

TEST_P(OmniZeroNoise, Forward) {
  EXPECT_TRUE(PoseNear(move(Pose2(2, 3, M_PI / 2), Pose2(), Pose2(1, 0, 0)), Pose2(2, 4, M_PI / 2), 1e-12));
}

TEST_P(OmniZeroNoise, StrafeLeft) {
  // 1 m to the robot's left without turning; a particle facing +y goes to -x.
  EXPECT_TRUE(PoseNear(move(Pose2(0, 0, M_PI / 2), Pose2(), Pose2(0, 1, 0)), Pose2(-1, 0, M_PI / 2), 1e-12));
  // Odometry frame turned: the strafe is read relative to the odometry heading.
  EXPECT_TRUE(PoseNear(move(Pose2(0, 0, 0), Pose2(0, 0, M_PI / 2), Pose2(-1, 0, M_PI / 2)),
                       Pose2(0, 1, 0), 1e-12));
}

TEST_P(OmniZeroNoise, StrafeWhileTurning) {
  const Pose2 delta(0.3, -0.7, 0.5);
  for (const Pose2& start : {Pose2(), Pose2(1, -2, 2.0), Pose2(-3, 0.5, -2.8)}) {
    EXPECT_TRUE(PoseNear(move(start, Pose2(4, 4, -1.0), Pose2(4, 4, -1.0) * delta), start * delta, 1e-9))
        << testing::ToString(start);
  }
}

TEST_P(OmniZeroNoise, PureRotation) {
  EXPECT_TRUE(PoseNear(move(Pose2(1, 2, 3), Pose2(5, 5, 0), Pose2(5, 5, 1)), Pose2(1, 2, 4 - 2 * M_PI), 1e-12));
}

TEST_P(OmniZeroNoise, DrivingBackwards) {
  EXPECT_TRUE(PoseNear(move(Pose2(0, 0, M_PI / 2), Pose2(), Pose2(-1, 0, 0)), Pose2(0, -1, M_PI / 2), 1e-12));
}

TEST_P(OmniZeroNoise, RotationAcrossThePiSeam) {
  EXPECT_NEAR(move(Pose2(), Pose2(0, 0, 3.0), Pose2(0, 0, -3.0)).yaw, 2 * M_PI - 6.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(LegacyAndCorrected, OmniZeroNoise, ::testing::Values(false, true));

// --- Noise -------------------------------------------------------------------

constexpr size_t kSamples = 20000;

testing::SampleStats MoveMany(const MotionModelParams& p, bool corrected, const Pose2& odom_now,
                              const Pose2& start = Pose2()) {
  return testing::MoveSamples<OmniMotionModel>(p, corrected, start, Pose2(), odom_now, 5, kSamples);
}

TEST(OmniMotionModel, TranslationNoiseCorrectedVersusLegacy) {
  // 1 m forward, alpha3 = 0.04: corrected sd 0.2 along the motion; legacy 0.04.
  const auto corrected = MoveMany(Alphas(0, 0, 0.04, 0, 0), true, Pose2(1, 0, 0));
  EXPECT_NEAR(corrected.sd_x, 0.2, 0.2 * 0.03);
  EXPECT_LT(corrected.sd_y, 1e-9);
  EXPECT_LT(corrected.sd_yaw, 1e-9);
  const auto legacy = MoveMany(Alphas(0, 0, 0.04, 0, 0), false, Pose2(1, 0, 0));
  EXPECT_NEAR(legacy.sd_x, 0.04, 0.04 * 0.03);
}

TEST(OmniMotionModel, StrafeNoiseFromTranslation) {
  // 1 m forward, alpha5 = 0.09: sideways sd sqrt(0.09) = 0.3 (corrected).
  const auto s = MoveMany(Alphas(0, 0, 0, 0, 0.09), true, Pose2(1, 0, 0));
  EXPECT_NEAR(s.sd_y, 0.3, 0.3 * 0.03);
  EXPECT_LT(s.sd_x, 1e-9);
  EXPECT_NEAR(s.mean.y, 0.0, 0.01);
  // The strafe is across the motion: moving along +y it spreads x.
  const auto along_y = MoveMany(Alphas(0, 0, 0, 0, 0.09), true, Pose2(0, 1, 0));
  EXPECT_NEAR(along_y.sd_x, 0.3, 0.3 * 0.03);
  EXPECT_LT(along_y.sd_y, 1e-12);
}

TEST(OmniMotionModel, RotationNoiseFromTranslation) {
  // alpha2 = 0.01, 1 m: yaw sd 0.1 (corrected).
  EXPECT_NEAR(MoveMany(Alphas(0, 0.01, 0, 0, 0), true, Pose2(1, 0, 0)).sd_yaw, 0.1, 0.003);
}

TEST(OmniMotionModel, SpreadGrowsWithAlpha) {
  testing::ExpectSpreadGrowsWithAlpha(
      [](double a) { return MoveMany(Alphas(a, a, a, a, a), true, Pose2(0.6, -0.4, 0.7), Pose2(1, 1, 1)); });
}

TEST(OmniMotionModel, NoisyMeanFollowsTheOdometry) {
  const Pose2 delta(0.4, 0.8, -0.3);
  const auto s = MoveMany(Alphas(0.01, 0.01, 0.01, 0.01, 0.01), true, delta, Pose2(2, -1, 0.5));
  EXPECT_TRUE(PoseNear(s.mean, Pose2(2, -1, 0.5) * delta, 0.01, 0.01));
}

// amcl's "omni-corrected" (navigation noetic, amcl_odom.cpp) fixed the alpha
// roles of the legacy omni model so that they mean what the parameters say
// (motion_model.h: alpha1 = rotation noise from rotation, alpha4 =
// translation noise from rotation):
//   trans sd  = sqrt(alpha3 trans^2 + alpha4 rot^2)
//   rot sd    = sqrt(alpha1 rot^2   + alpha2 trans^2)
//   strafe sd = sqrt(alpha4 rot^2   + alpha5 trans^2)
// A pure turn with alpha1 = 0 must then not spread the heading, and alpha4
// must spread the position.
TEST(OmniMotionModel, CorrectedAlpha1IsRotationFromRotation) {
  const auto s = MoveMany(Alphas(0.0, 0, 0, 0.25, 0), true, Pose2(0, 0, 1.0));
  EXPECT_LT(s.sd_yaw, 1e-9) << "alpha4 (translation from rotation) spread the heading";
  EXPECT_NEAR(s.sd_x, 0.5, 0.5 * 0.05) << "alpha4 must spread the position on a pure turn";
}

TEST(OmniMotionModel, CorrectedAlpha4IsTranslationFromRotation) {
  const auto s = MoveMany(Alphas(0.25, 0, 0, 0.0, 0), true, Pose2(0, 0, 1.0));
  EXPECT_NEAR(s.sd_yaw, 0.5, 0.5 * 0.05) << "alpha1 (rotation from rotation) must spread the heading";
  EXPECT_LT(std::hypot(s.sd_x, s.sd_y), 1e-9) << "alpha1 spread the position";
}

// The legacy "omni" keeps amcl's original (swapped) roles, for compatibility:
// trans sd = alpha3 t^2 + alpha1 r^2, rot sd = alpha4 r^2 + alpha2 t^2.
TEST(OmniMotionModel, LegacyKeepsAmclsOriginalAlphaRoles) {
  const auto s = MoveMany(Alphas(0.0, 0, 0, 0.25, 0), false, Pose2(0, 0, 1.0));
  EXPECT_NEAR(s.sd_yaw, 0.25, 0.25 * 0.05);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
