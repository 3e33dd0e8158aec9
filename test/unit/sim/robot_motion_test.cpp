// The robot's true path: waypoints with strafing and turning on the spot, a
// velocity script integrated exactly, and kidnaps that move the truth but
// leave no trace in the motion odometry integrates.

#include "tag_amcl/sim/robot_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

TEST(RobotPathTest, WaypointsInterpolateAndHoldAtTheEnds) {
  const RobotPath path = RobotPath::FromWaypoints(
      {{1.0, Pose2(0, 0, 0)}, {3.0, Pose2(2, 0, 0)}, {4.0, Pose2(2, 0, M_PI / 2)}});
  EXPECT_TRUE(PoseNear(path.poseAt(0.0), Pose2(0, 0, 0), 1e-12, 1e-12));  // before: stands
  EXPECT_TRUE(PoseNear(path.poseAt(2.0), Pose2(1, 0, 0), 1e-12, 1e-12));
  EXPECT_TRUE(PoseNear(path.poseAt(3.5), Pose2(2, 0, M_PI / 4), 1e-12, 1e-12));  // turning on the spot
  EXPECT_TRUE(PoseNear(path.poseAt(9.0), Pose2(2, 0, M_PI / 2), 1e-12, 1e-12));  // after: stands
  const BodyTwist turning = path.twistAt(3.5);
  EXPECT_NEAR(turning.vx, 0.0, 1e-12);
  EXPECT_NEAR(turning.vy, 0.0, 1e-12);
  EXPECT_NEAR(turning.wz, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(path.endTime(), 4.0);
  EXPECT_THROW(RobotPath::FromWaypoints({{1.0, Pose2()}, {1.0, Pose2()}}), std::invalid_argument);
  EXPECT_THROW(RobotPath::FromWaypoints({}), std::invalid_argument);
}

TEST(RobotPathTest, StrafingIsSidewaysInTheBodyFrame) {
  // Facing +y, moving along +x: the robot strafes to its right (vy < 0).
  const RobotPath path = RobotPath::FromWaypoints({{0.0, Pose2(0, 0, M_PI / 2)}, {4.0, Pose2(2, 0, M_PI / 2)}});
  const BodyTwist v = path.twistAt(1.0);
  EXPECT_NEAR(v.vx, 0.0, 1e-12);
  EXPECT_NEAR(v.vy, -0.5, 1e-12);
  EXPECT_NEAR(v.wz, 0.0, 1e-12);
}

TEST(RobotPathTest, YawTurnsTheShortWay) {
  const RobotPath path = RobotPath::FromWaypoints({{0.0, Pose2(0, 0, 3.0)}, {1.0, Pose2(0, 0, -3.0)}});
  EXPECT_NEAR(path.twistAt(0.5).wz, 2 * M_PI - 6.0, 1e-12);
  EXPECT_NEAR(std::fabs(path.poseAt(0.5).yaw), M_PI, 1e-12);
}

TEST(RobotPathTest, VelocityScriptIsIntegratedExactly) {
  // A full circle of radius 1 driven forward-left at once (vx, vy, wz), then a strafe.
  const double w = 0.5;
  const RobotPath path = RobotPath::FromVelocityCommands(
      Pose2(1, 2, 0.3), {{2 * M_PI / w, 0.3, 0.4, w}, {2.0, 0.0, 0.25, 0.0}});
  EXPECT_TRUE(PoseNear(path.poseAt(2 * M_PI / w), Pose2(1, 2, 0.3), 1e-9, 1e-9));
  const Pose2 end = path.poseAt(2 * M_PI / w + 2.0);
  EXPECT_TRUE(PoseNear(end, Pose2(1 - 0.5 * std::sin(0.3), 2 + 0.5 * std::cos(0.3), 0.3), 1e-9, 1e-9));
  // Matches fine Euler integration of the same twist.
  Pose2 euler(1, 2, 0.3);
  const int steps = 200000;
  const double dt = (2 * M_PI / w) / 4 / steps;
  for (int k = 0; k < steps; ++k) euler = euler * Pose2(0.3 * dt, 0.4 * dt, w * dt);
  EXPECT_TRUE(PoseNear(path.poseAt(2 * M_PI / w / 4), euler, 1e-5, 1e-6));
  const BodyTwist v = path.twistAt(1.0);
  EXPECT_DOUBLE_EQ(v.vx, 0.3);
  EXPECT_DOUBLE_EQ(v.vy, 0.4);
  EXPECT_DOUBLE_EQ(v.wz, w);
}

TEST(RobotMotionTest, KidnapToPoseMovesTheTruthNotTheMotion) {
  const RobotPath path = RobotPath::FromWaypoints({{0.0, Pose2(0, 0, 0)}, {10.0, Pose2(5, 0, 0)}});
  const Pose2 landing(8.0, 3.0, M_PI / 2);
  KidnapEvent kidnap;
  kidnap.t = 4.0;
  kidnap.pose = landing;
  const RobotMotion motion(path, {kidnap});
  EXPECT_TRUE(PoseNear(motion.truthAt(3.999), Pose2(1.9995, 0, 0), 1e-9, 1e-9));
  EXPECT_TRUE(PoseNear(motion.truthAt(4.0), landing, 1e-9, 1e-9));
  // It carries on with the rest of the path, turned with it: 0.5 m/s along +y now.
  EXPECT_TRUE(PoseNear(motion.truthAt(6.0), Pose2(8.0, 4.0, M_PI / 2), 1e-9, 1e-9));
  // The body moved 0.5 m/s forward throughout: the teleport is not in the motion.
  EXPECT_TRUE(PoseNear(motion.motionBetween(3.0, 5.0), Pose2(1.0, 0, 0), 1e-9, 1e-9));
  EXPECT_TRUE(PoseNear(motion.motionBetween(0.0, 10.0), Pose2(5.0, 0, 0), 1e-9, 1e-9));
  // ... while the truth jumped by far more.
  const Pose2 jump = Between(motion.truthAt(3.0), motion.truthAt(5.0));
  EXPECT_GT(std::hypot(jump.x, jump.y), 5.0);
  EXPECT_NEAR(motion.twistAt(5.0).vx, 0.5, 1e-12);
}

TEST(RobotMotionTest, KidnapAlongThePathJumpsInPathTime) {
  const RobotPath path = RobotPath::FromWaypoints({{0.0, Pose2(0, 0, 0)}, {10.0, Pose2(10, 0, 0)}});
  KidnapEvent kidnap;
  kidnap.t = 2.0;
  kidnap.to_pose = false;
  kidnap.path_time = 7.0;
  const RobotMotion motion(path, {kidnap});
  EXPECT_TRUE(PoseNear(motion.truthAt(1.0), Pose2(1, 0, 0), 1e-12, 1e-12));
  EXPECT_TRUE(PoseNear(motion.truthAt(2.0), Pose2(7, 0, 0), 1e-12, 1e-12));
  EXPECT_TRUE(PoseNear(motion.truthAt(4.0), Pose2(9, 0, 0), 1e-12, 1e-12));
  EXPECT_TRUE(PoseNear(motion.truthAt(20.0), Pose2(10, 0, 0), 1e-12, 1e-12));  // the path's end
  EXPECT_TRUE(PoseNear(motion.motionBetween(1.0, 3.0), Pose2(2, 0, 0), 1e-12, 1e-12));
  EXPECT_THROW(RobotMotion(path, {kidnap, kidnap}), std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
