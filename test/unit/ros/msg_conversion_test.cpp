// Tests include/tag_amcl/ros/msg_conversion.h (pure functions, no master).
#include "tag_amcl/ros/msg_conversion.h"

#include <gtest/gtest.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

geometry_msgs::Quaternion Rpy(double roll, double pitch, double yaw) {
  tf2::Quaternion q;
  q.setRPY(roll, pitch, yaw);
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

TEST(ToPose2, PoseMsgRoundTrip) {
  for (const Pose2& p : {Pose2(0, 0, 0), Pose2(1.5, -2.5, 0.3), Pose2(-3, 4, M_PI / 2), Pose2(0, 0, M_PI - 1e-6),
                         Pose2(0, 0, -M_PI), Pose2(7, 7, -2.9)}) {
    EXPECT_TRUE(PoseNear(ToPose2(ToPoseMsg(p)), p, 1e-12)) << testing::ToString(p);
    EXPECT_TRUE(PoseNear(ToPose2(ToTransformMsg(p)), p, 1e-12)) << testing::ToString(p);
  }
}

TEST(ToPoseMsg, QuaternionAboutZ) {
  const geometry_msgs::Pose m = ToPoseMsg(Pose2(1, 2, M_PI / 2));
  EXPECT_DOUBLE_EQ(m.position.x, 1.0);
  EXPECT_DOUBLE_EQ(m.position.y, 2.0);
  EXPECT_DOUBLE_EQ(m.position.z, 0.0);
  EXPECT_NEAR(m.orientation.x, 0.0, 1e-15);
  EXPECT_NEAR(m.orientation.y, 0.0, 1e-15);
  EXPECT_NEAR(m.orientation.z, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(m.orientation.w, std::sqrt(0.5), 1e-15);
}

TEST(ToPose2, KeepsTheYawOfATiltedPose) {
  geometry_msgs::Pose m;
  m.position.x = 1;
  m.position.y = 2;
  m.position.z = 3;
  m.orientation = Rpy(0.1, -0.05, 1.2);
  EXPECT_TRUE(PoseNear(ToPose2(m), Pose2(1, 2, 1.2), 1e-9));
}

TEST(Covariance, IndexMapping) {
  Eigen::Matrix3d c;
  c << 1, 2, 3,  //
      4, 5, 6,   //
      7, 8, 9;
  const boost::array<double, 36> m = ToCovariance6(c);
  // Row-major 6x6 over (x, y, z, roll, pitch, yaw).
  EXPECT_EQ(m[0], 1);
  EXPECT_EQ(m[1], 2);
  EXPECT_EQ(m[5], 3);
  EXPECT_EQ(m[6], 4);
  EXPECT_EQ(m[7], 5);
  EXPECT_EQ(m[11], 6);
  EXPECT_EQ(m[30], 7);
  EXPECT_EQ(m[31], 8);
  EXPECT_EQ(m[35], 9);
  double rest = 0;
  for (int k = 0; k < 36; ++k) {
    if (k != 0 && k != 1 && k != 5 && k != 6 && k != 7 && k != 11 && k != 30 && k != 31 && k != 35) rest += std::fabs(m[k]);
  }
  EXPECT_EQ(rest, 0.0);
  EXPECT_EQ(ToCovariance3(m), c);
}

TEST(Covariance, FromAMessageIgnoresZAndRollPitch) {
  boost::array<double, 36> m{};
  for (int k = 0; k < 36; ++k) m[k] = 100 + k;
  const Eigen::Matrix3d c = ToCovariance3(m);
  EXPECT_EQ(c(0, 0), 100);
  EXPECT_EQ(c(1, 1), 107);
  EXPECT_EQ(c(2, 2), 135);
  EXPECT_EQ(c(0, 2), 105);
  EXPECT_EQ(c(2, 1), 131);
}

TEST(OccupancyGrid, RoundTrip) {
  const OccupancyMap map(3, 2, 0.05, Pose2(-1.5, 2.25, 0.3), {0, 100, -1, 50, 0, 100});
  const nav_msgs::OccupancyGrid grid = ToOccupancyGrid(map, "map");
  EXPECT_EQ(grid.header.frame_id, "map");
  EXPECT_EQ(grid.info.width, 3u);
  EXPECT_EQ(grid.info.height, 2u);
  EXPECT_FLOAT_EQ(grid.info.resolution, 0.05f);
  ASSERT_EQ(grid.data.size(), 6u);
  EXPECT_EQ(grid.data[1], 100);
  EXPECT_EQ(grid.data[2], -1);
  EXPECT_EQ(grid.data[3], 50);
  const OccupancyMap back = FromOccupancyGrid(grid);
  EXPECT_EQ(back.width(), 3);
  EXPECT_EQ(back.height(), 2);
  EXPECT_NEAR(back.resolution(), 0.05, 1e-8);  // float in the message
  EXPECT_TRUE(PoseNear(back.origin(), map.origin(), 1e-12));
  EXPECT_EQ(back.cells(), map.cells());
}

TEST(OccupancyGrid, MalformedGridThrows) {
  nav_msgs::OccupancyGrid grid;
  grid.info.width = 3;
  grid.info.height = 3;
  grid.info.resolution = 0.05f;
  grid.info.origin.orientation.w = 1;
  grid.data.assign(8, 0);
  EXPECT_THROW(FromOccupancyGrid(grid), std::invalid_argument);
  grid.data.assign(9, 0);
  grid.info.resolution = 0.0f;
  EXPECT_THROW(FromOccupancyGrid(grid), std::invalid_argument);
}

// --- ToCoreScan -------------------------------------------------------------------

class ToCoreScanTest : public ::testing::Test {
 protected:
  ToCoreScanTest() {
    msg_.angle_min = -1.0f;
    msg_.angle_max = 1.0f;
    msg_.angle_increment = 0.25f;
    msg_.range_min = 0.1f;
    msg_.range_max = 20.0f;
    for (int k = 0; k < 9; ++k) msg_.ranges.push_back(1.0f + 0.5f * k);
    mount_.translation.x = 0.3;
    mount_.translation.y = -0.1;
    mount_.translation.z = 0.4;
    mount_.rotation.w = 1.0;
  }
  // Each beam's endpoint in the base frame, from the full 3D mount.
  std::vector<std::pair<double, double>> endpoints3d() const {
    tf2::Quaternion q(mount_.rotation.x, mount_.rotation.y, mount_.rotation.z, mount_.rotation.w);
    const tf2::Matrix3x3 r(q);
    std::vector<std::pair<double, double>> out;
    for (size_t k = 0; k < msg_.ranges.size(); ++k) {
      const double a = msg_.angle_min + k * msg_.angle_increment;
      const tf2::Vector3 p = r * tf2::Vector3(msg_.ranges[k] * std::cos(a), msg_.ranges[k] * std::sin(a), 0.0);
      out.emplace_back(mount_.translation.x + p.x(), mount_.translation.y + p.y());
    }
    return out;
  }
  // Converts and checks every selected endpoint against the 3D geometry.
  void expectEndpointsMatch3d() {
    LaserScan scan;
    ASSERT_TRUE(ToCoreScan(msg_, mount_, 0.0, &scan));
    BeamSelectionParams all;
    all.max_beams = 100;
    SelectedBeams beams;
    ASSERT_EQ(SelectBeams(scan, all, &beams), 9);
    const auto expected = endpoints3d();
    for (size_t k = 0; k < 9; ++k) {
      EXPECT_NEAR(beams.end_x[k], expected[k].first, 1e-5) << "beam " << k;
      EXPECT_NEAR(beams.end_y[k], expected[k].second, 1e-5) << "beam " << k;
      const double bearing = std::atan2(expected[k].second - mount_.translation.y, expected[k].first - mount_.translation.x);
      EXPECT_NEAR(std::fabs(AngleDiff(beams.bearing[k], bearing)), 0.0, 1e-5) << "beam " << k;
    }
  }
  sensor_msgs::LaserScan msg_;
  geometry_msgs::Transform mount_;
};

TEST_F(ToCoreScanTest, IdentityMountCopiesTheScan) {
  LaserScan scan;
  ASSERT_TRUE(ToCoreScan(msg_, mount_, 0.0, &scan));
  EXPECT_EQ(scan.ranges, msg_.ranges);
  EXPECT_FLOAT_EQ(scan.angle_min, -1.0);
  EXPECT_FLOAT_EQ(scan.angle_increment, 0.25);
  EXPECT_FLOAT_EQ(scan.range_min, 0.1);
  EXPECT_FLOAT_EQ(scan.range_max, 20.0);
  EXPECT_TRUE(PoseNear(scan.laser_in_base, Pose2(0.3, -0.1, 0.0), 1e-12));
  expectEndpointsMatch3d();
}

TEST_F(ToCoreScanTest, YawedMount) {
  mount_.rotation = Rpy(0, 0, 0.6);
  LaserScan scan;
  ASSERT_TRUE(ToCoreScan(msg_, mount_, 0.0, &scan));
  EXPECT_NEAR(scan.laser_in_base.yaw, 0.6, 1e-9);
  EXPECT_FLOAT_EQ(scan.angle_min, -1.0);
  expectEndpointsMatch3d();
}

TEST_F(ToCoreScanTest, UpsideDownMountMirrorsTheAngles) {
  mount_.rotation = Rpy(M_PI, 0, 0);
  LaserScan scan;
  ASSERT_TRUE(ToCoreScan(msg_, mount_, 0.0, &scan));
  EXPECT_FLOAT_EQ(scan.angle_min, 1.0);
  EXPECT_FLOAT_EQ(scan.angle_increment, -0.25);
  EXPECT_NEAR(scan.laser_in_base.yaw, 0.0, 1e-9);
  expectEndpointsMatch3d();
}

TEST_F(ToCoreScanTest, UpsideDownAndYawed) {
  mount_.rotation = Rpy(M_PI, 0, 2.5);
  expectEndpointsMatch3d();
  // Upside down by pitch instead of roll: the laser's x points backwards.
  mount_.rotation = Rpy(0, M_PI, 0.4);
  expectEndpointsMatch3d();
}

TEST_F(ToCoreScanTest, SlightTiltIsAccepted) {
  mount_.rotation = Rpy(0.1, -0.1, 0.3);
  LaserScan scan;
  EXPECT_TRUE(ToCoreScan(msg_, mount_, 0.0, &scan));
  EXPECT_NEAR(scan.laser_in_base.yaw, 0.3, 0.02);
}

TEST_F(ToCoreScanTest, TiltedMountIsRefused) {
  LaserScan scan;
  mount_.rotation = Rpy(0, 0.6, 0);  // cos 0.6 = 0.83 < 0.9
  EXPECT_FALSE(ToCoreScan(msg_, mount_, 0.0, &scan));
  mount_.rotation = Rpy(M_PI / 2, 0, 0);  // laser on its side
  EXPECT_FALSE(ToCoreScan(msg_, mount_, 0.0, &scan));
  mount_.rotation = Rpy(M_PI - 0.6, 0, 0);  // upside down but tilted
  EXPECT_FALSE(ToCoreScan(msg_, mount_, 0.0, &scan));
}

// A default-constructed geometry_msgs::Transform has the all-zero
// quaternion, which is no rotation at all. It must be refused like a tilted
// mount, not turned into a NaN laser yaw.
TEST_F(ToCoreScanTest, ZeroQuaternionIsRefused) {
  mount_.rotation = geometry_msgs::Quaternion();
  LaserScan scan;
  const bool accepted = ToCoreScan(msg_, mount_, 0.0, &scan);
  EXPECT_FALSE(accepted && !scan.laser_in_base.isFinite())
      << "accepted with laser_in_base " << testing::ToString(scan.laser_in_base);
  EXPECT_FALSE(accepted);
}

TEST_F(ToCoreScanTest, AngleIncrementOverrideKeepsTheSweepDirection) {
  LaserScan scan;
  ASSERT_TRUE(ToCoreScan(msg_, mount_, 0.01, &scan));
  EXPECT_DOUBLE_EQ(scan.angle_increment, 0.01);
  msg_.angle_increment = -0.25f;
  ASSERT_TRUE(ToCoreScan(msg_, mount_, 0.01, &scan));
  EXPECT_DOUBLE_EQ(scan.angle_increment, -0.01);
  // Upside down: override, then mirror.
  msg_.angle_increment = 0.25f;
  mount_.rotation = Rpy(M_PI, 0, 0);
  ASSERT_TRUE(ToCoreScan(msg_, mount_, 0.01, &scan));
  EXPECT_DOUBLE_EQ(scan.angle_increment, -0.01);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
