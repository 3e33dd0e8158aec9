// ScanDriver: the policy every caller of Localizer::processScan shares
// (stale scans, odometry at stamp + offset, the hook before the update).

#include "tag_amcl/filter/scan_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "testing/ascii_map.h"

namespace tag_amcl {
namespace {

LaserScan ScanAt(double stamp) {
  LaserScan scan;
  scan.stamp = stamp;
  scan.angle_min = -1.5;
  scan.angle_increment = 0.01;
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.ranges.assign(300, 3.0f);
  return scan;
}

class ScanDriverTest : public ::testing::Test {
 protected:
  ScanDriverTest()
      : map_(std::make_shared<const OccupancyMap>(testing::BoxMap(20, 20, 0.1))), localizer_(LocalizerParams(), map_) {
    localizer_.setPose(Pose2(1.0, 1.0, 0.0), Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  }
  // Odometry that answers everything, recording the offsets asked for.
  OdometryAtScan odometry() {
    return [this](double offset, Pose2* pose, std::string*) {
      offsets_.push_back(offset);
      *pose = Pose2();
      return true;
    };
  }
  std::shared_ptr<const OccupancyMap> map_;
  Localizer localizer_;
  std::vector<double> offsets_;
};

TEST_F(ScanDriverTest, AScanMuchOlderThanTheNewestIsStaleAndNotLookedUp) {
  ScanDriver driver(ScanDriverParams{1.0, 0.0});
  EXPECT_FALSE(driver.isStale(0.0));  // nothing processed yet
  EXPECT_TRUE(driver.process(&localizer_, ScanAt(10.0), odometry()).processed());
  EXPECT_TRUE(driver.process(&localizer_, ScanAt(9.5), odometry()).processed());  // slightly older: harmless
  EXPECT_DOUBLE_EQ(driver.newestStamp(), 10.0);
  EXPECT_TRUE(driver.isStale(8.9));
  const DrivenScan stale = driver.process(&localizer_, ScanAt(8.9), odometry());
  EXPECT_EQ(stale.outcome, ScanOutcome::kStale);
  EXPECT_EQ(offsets_.size(), 2u);
  EXPECT_EQ(driver.scansProcessed(), 2u);
  driver.resetStamps();  // time jumped back: an old stamp is new again
  EXPECT_TRUE(driver.process(&localizer_, ScanAt(1.0), odometry()).processed());
  EXPECT_EQ(driver.scansProcessed(), 3u);
}

TEST_F(ScanDriverTest, OdometryIsAskedAtTheOffsetAndItsAbsenceChangesNothing) {
  ScanDriver driver(ScanDriverParams{1.0, -0.02});
  EXPECT_TRUE(driver.process(&localizer_, ScanAt(5.0), odometry()).processed());
  ASSERT_EQ(offsets_.size(), 1u);
  EXPECT_DOUBLE_EQ(offsets_[0], -0.02);

  bool hook_ran = false;
  const DrivenScan missing = driver.process(
      &localizer_, ScanAt(6.0),
      [](double, Pose2*, std::string* error) {
        *error = "extrapolation into the future";
        return false;
      },
      [&](const Pose2&) { hook_ran = true; });
  EXPECT_EQ(missing.outcome, ScanOutcome::kNoOdometry);
  EXPECT_EQ(missing.error, "extrapolation into the future");
  EXPECT_FALSE(hook_ran);
  EXPECT_DOUBLE_EQ(driver.newestStamp(), 5.0);  // a refused scan does not move the stale limit
  EXPECT_EQ(driver.scansProcessed(), 1u);
}

TEST_F(ScanDriverTest, TheHookSeesTheOdometryBeforeTheFilterDoes) {
  ScanDriver driver(ScanDriverParams{});
  localizer_.reset();
  ASSERT_FALSE(localizer_.initialized());
  const Pose2 odom(0.3, 0.0, 0.1);
  Pose2 seen;
  const DrivenScan driven = driver.process(
      &localizer_, ScanAt(1.0),
      [&](double, Pose2* pose, std::string*) {
        *pose = odom;
        return true;
      },
      [&](const Pose2& at) {
        seen = at;
        // As the node's saved-pose resume: a pose set here is used by this scan.
        localizer_.setPose(Pose2(2.0, 2.0, 0.0), Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
      });
  ASSERT_TRUE(driven.processed());
  EXPECT_EQ(seen.x, odom.x);
  EXPECT_EQ(driven.odom_pose.yaw, odom.yaw);
  EXPECT_TRUE(driven.update.filter_updated);  // the first scan after a pose weighs
  EXPECT_GE(driven.filter_seconds, 0.0);
}

TEST(ScanDriverParamsTest, BadParametersAreRefused) {
  EXPECT_THROW(ScanDriver(ScanDriverParams{0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(ScanDriver(ScanDriverParams{1.0, std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
