// Simulated Robotino odometry: exact without noise, systematic errors where
// asked, and random-walk noise whose size does not depend on the rate.

#include "tag_amcl/sim/odometry_simulator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tag_amcl/sim/robot_path.h"
#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

// Drives `path` for `duration` at `rate` Hz; returns the odometry's end pose.
Pose2 Drive(OdometrySimulator* odo, const RobotPath& path, double duration, double rate, Rng* rng) {
  const int steps = static_cast<int>(std::lround(duration * rate));
  for (int k = 1; k <= steps; ++k) {
    const double t0 = (k - 1) / rate, t1 = k / rate;
    odo->update(Between(path.poseAt(t0), path.poseAt(t1)), t1 - t0, rng);
  }
  return odo->pose();
}

const RobotPath kSquareish = RobotPath::FromWaypoints(
    {{0, Pose2(0, 0, 0)}, {4, Pose2(2, 0, 0)}, {6, Pose2(2, 1, M_PI / 2)}, {8, Pose2(1, 1, M_PI)}});

TEST(OdometrySimulatorTest, WheelKinematicsRoundTrip) {
  const OdometrySimulator odo(OdometrySimParams{});
  for (const Pose2& m : {Pose2(0.01, 0, 0), Pose2(0, 0.01, 0), Pose2(0, 0, 0.02), Pose2(0.003, -0.007, 0.011)}) {
    EXPECT_TRUE(PoseNear(odo.bodyMotion(odo.wheelRotations(m)), m, 1e-12, 1e-12));
  }
  // Straight ahead: the front wheels turn opposite ways, the rear one not at all.
  const auto w = odo.wheelRotations(Pose2(0.04, 0, 0));
  EXPECT_NEAR(w[0], -w[2], 1e-12);
  EXPECT_NEAR(w[1], 0.0, 1e-12);
}

TEST(OdometrySimulatorTest, NoNoiseNoBiasGivesTheTruth) {
  for (const char* model : {"wheel", "alpha", "perfect"}) {
    OdometrySimParams p;
    p.model = model;
    p.wheel_slip_variance = 0.0;
    p.alpha1 = p.alpha2 = p.alpha3 = p.alpha4 = p.alpha5 = 0.0;
    OdometrySimulator odo(p);
    Rng rng(1);
    const Pose2 end = Drive(&odo, kSquareish, 8.0, 50.0, &rng);
    EXPECT_TRUE(PoseNear(end, Between(kSquareish.poseAt(0), kSquareish.poseAt(8)), 1e-9, 1e-9)) << model;
  }
}

TEST(OdometrySimulatorTest, SystematicScaleAndDrift) {
  OdometrySimParams p;
  p.model = "perfect";
  p.translation_scale = 1.05;
  OdometrySimulator odo(p);
  Rng rng(1);
  const RobotPath straight = RobotPath::FromWaypoints({{0, Pose2()}, {10, Pose2(4, 0, 0)}});
  EXPECT_TRUE(PoseNear(Drive(&odo, straight, 10.0, 50.0, &rng), Pose2(4.2, 0, 0), 1e-9, 1e-9));

  p.translation_scale = 1.0;
  p.yaw_drift_rate = 0.01;  // rad/s while moving
  OdometrySimulator drifting(p);
  EXPECT_NEAR(Drive(&drifting, straight, 12.0, 50.0, &rng).yaw, 0.1, 1e-9);  // 10 s moving, 2 s still

  // A wheel 2 % larger than nominal bends a straight line.
  OdometrySimParams w;
  w.wheel_slip_variance = 0.0;
  w.wheel_scale = {{1.02, 1.0, 1.0}};
  OdometrySimulator worn(w);
  const Pose2 bent = Drive(&worn, straight, 10.0, 50.0, &rng);
  EXPECT_GT(std::fabs(bent.yaw), 1e-3);
  EXPECT_GT(std::fabs(bent.y), 1e-3);
}

// Spread of the end pose over many runs of the same path.
double EndSpread(const OdometrySimParams& p, double rate, int runs) {
  const RobotPath straight = RobotPath::FromWaypoints({{0, Pose2()}, {4, Pose2(1, 0, 0)}});
  Rng rng(17);
  double sum2 = 0.0;
  for (int r = 0; r < runs; ++r) {
    OdometrySimulator odo(p);
    const Pose2 end = Drive(&odo, straight, 4.0, rate, &rng);
    sum2 += (end.x - 1.0) * (end.x - 1.0) + end.y * end.y;
  }
  return std::sqrt(sum2 / runs);
}

TEST(OdometrySimulatorTest, WheelNoiseIsARandomWalkIndependentOfRate) {
  OdometrySimParams p;  // defaults: wheel model, slip variance 0.001
  const double at_20 = EndSpread(p, 20.0, 400);
  const double at_100 = EndSpread(p, 100.0, 400);
  EXPECT_NEAR(at_20 / at_100, 1.0, 0.15);
  // About 1.5 % of a metre (the default's documented size).
  EXPECT_GT(at_20, 0.01);
  EXPECT_LT(at_20, 0.02);
  std::printf("[ odometry ] wheel model, 1 m straight: position sd %.4f m (20 Hz), %.4f m (100 Hz)\n", at_20,
              at_100);
}

TEST(OdometrySimulatorTest, AlphaNoiseMatchesAmclsMeaningAtOneMetre) {
  OdometrySimParams p;
  p.model = "alpha";
  p.alpha1 = p.alpha2 = p.alpha4 = 0.0;
  p.alpha3 = 0.01;  // translation variance after 1 m: (0.1 m)^2
  p.alpha5 = 0.0;
  const double sd = EndSpread(p, 50.0, 1000);
  EXPECT_NEAR(sd, 0.1, 0.01);
}

TEST(OdometrySimulatorTest, ValidationNamesTheField) {
  OdometrySimParams p;
  p.model = "tank";
  p.rate = -1;
  const auto errors = ValidateOdometrySimParams(p);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("sensors.odometry.model 'tank'"), std::string::npos);
  EXPECT_THROW(OdometrySimulator{p}, std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
