// The camera time offset estimator: recovers the offset from yaw residuals
// against the yaw rate, with a heading bias, noise and outliers; reports only
// after enough turning; follows the offset already applied.

#include "tag_amcl/filter/camera_time_offset_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tag_amcl {
namespace {

// Yaw rates as a robot that drives straight and turns both ways sees them.
double YawRate(std::mt19937* gen) {
  std::uniform_int_distribution<int> kind(0, 2);
  std::uniform_real_distribution<double> rate(0.3, 1.5);
  const int k = kind(*gen);
  return k == 0 ? 0.0 : k == 1 ? rate(*gen) : -rate(*gen);
}

TEST(CameraTimeOffsetEstimatorTest, RecoversOffsetAndBiasFromNoisyResiduals) {
  CameraTimeOffsetEstimator estimator;
  std::mt19937 gen(3);
  std::normal_distribution<double> noise(0.0, 0.01);  // rad
  const double theta = -0.1, bias = 0.004;
  for (int k = 0; k < 400; ++k) {
    const double w = YawRate(&gen);
    estimator.add(bias + w * (theta - 0.0) + noise(gen), w, 0.0);
  }
  ASSERT_TRUE(estimator.reporting());
  EXPECT_NEAR(estimator.offset(), theta, 0.003);
  EXPECT_NEAR(estimator.bias(), bias, 0.003);
  EXPECT_GT(estimator.offsetSigma(), 0.0);
  EXPECT_LT(estimator.offsetSigma(), 0.003);
  EXPECT_NEAR(estimator.residualSigma(), 0.01, 0.003);
}

TEST(CameraTimeOffsetEstimatorTest, FollowsTheOffsetAlreadyApplied) {
  // Once the shell looks odometry up with the estimate, the residuals shrink;
  // the estimate must stay at the true offset, not go to zero.
  CameraTimeOffsetEstimator estimator;
  std::mt19937 gen(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double theta = -0.12;
  double applied = 0.0;
  for (int k = 0; k < 600; ++k) {
    const double w = YawRate(&gen);
    estimator.add(w * (theta - applied) + noise(gen), w, applied);
    if (estimator.reporting()) applied = estimator.offset();
  }
  ASSERT_TRUE(estimator.reporting());
  EXPECT_NEAR(estimator.offset(), theta, 0.003);
  EXPECT_NEAR(applied, theta, 0.003);
}

TEST(CameraTimeOffsetEstimatorTest, SilentWithoutTurning) {
  CameraTimeOffsetEstimator estimator;
  for (int k = 0; k < 500; ++k) estimator.add(0.001 * ((k % 7) - 3), 0.0, 0.0);
  EXPECT_FALSE(estimator.reporting());
  EXPECT_EQ(estimator.samples(), 500);
  // A few turning seeds are not enough either (min_excitation 5 (rad/s)^2).
  for (int k = 0; k < 4; ++k) estimator.add(-0.1, 1.0, 0.0);
  EXPECT_FALSE(estimator.reporting());
}

TEST(CameraTimeOffsetEstimatorTest, RejectsOutliers) {
  CameraTimeOffsetEstimator estimator;
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::uniform_real_distribution<double> wild(-0.3, 0.3);
  const double theta = -0.08;
  int outliers = 0, rejected_outliers = 0;
  for (int k = 0; k < 1000; ++k) {
    const double w = YawRate(&gen);
    if (k > 100 && k % 10 == 0) {  // 10 % wrong tag solutions after the start
      ++outliers;
      const double r = wild(gen);
      if (std::fabs(r - w * theta) > 0.1 && !estimator.add(r, w, 0.0)) ++rejected_outliers;
      continue;
    }
    estimator.add(w * theta + noise(gen), w, 0.0);
  }
  // Residuals beyond max_yaw_residual are never taken.
  EXPECT_FALSE(estimator.add(0.5, 1.0, 0.0));
  ASSERT_TRUE(estimator.reporting());
  EXPECT_NEAR(estimator.offset(), theta, 0.004);
  EXPECT_GT(outliers, 50);
  EXPECT_GT(rejected_outliers, 0);
  EXPECT_GT(estimator.rejected(), rejected_outliers - 1);
}

TEST(CameraTimeOffsetEstimatorTest, InvalidParametersAreNamed) {
  CameraTimeOffsetEstimatorParams p;
  EXPECT_TRUE(ValidateCameraTimeOffsetEstimatorParams(p).empty());
  p.min_samples = 1;
  p.max_offset = 0.0;
  const std::vector<std::string> errors = ValidateCameraTimeOffsetEstimatorParams(p);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("min_samples"), std::string::npos);
  EXPECT_NE(errors[1].find("max_offset"), std::string::npos);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
