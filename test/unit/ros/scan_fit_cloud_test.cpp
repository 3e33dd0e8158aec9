// Tests include/tag_amcl/ros/scan_fit_cloud.h on the room map: at the true
// pose the endpoints lie on the walls, at a wrong pose they do not.
#include "tag_amcl/ros/scan_fit_cloud.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "testing/scan_simulator.h"
#include "testing/worlds.h"

namespace tag_amcl {
namespace {

std::vector<float> Distances(const sensor_msgs::PointCloud2& cloud) {
  std::vector<float> d;
  for (sensor_msgs::PointCloud2ConstIterator<float> it(cloud, "distance"); it != it.end(); ++it) d.push_back(*it);
  return d;
}

class ScanFitCloudTest : public ::testing::Test {
 protected:
  ScanFitCloudTest() : map_(testing::RoomMap()), field_(map_, 2.0) {
    geometry_.angle_min = -M_PI;
    geometry_.angle_increment = 2 * M_PI / 180;
    geometry_.beam_count = 180;
    geometry_.laser_in_base = Pose2(0.1, 0.0, 0.0);
    scan_ = testing::SimulateScan(map_, truth_, geometry_);
  }
  OccupancyMap map_;
  LikelihoodField field_;
  testing::ScanGeometry geometry_;
  const Pose2 truth_{1.0, 1.0, 0.3};
  LaserScan scan_;
};

TEST_F(ScanFitCloudTest, AtTheTruePoseTheEndpointsAreOnTheWalls) {
  const sensor_msgs::PointCloud2 cloud = ScanFitCloud(scan_, truth_, field_, "map", ros::Time(12.5));
  EXPECT_EQ(cloud.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(cloud.header.stamp.toSec(), 12.5);
  ASSERT_EQ(cloud.fields.size(), 4u);
  EXPECT_EQ(cloud.fields[3].name, "distance");
  const std::vector<float> d = Distances(cloud);
  ASSERT_EQ(d.size(), 180u);
  for (const float v : d) EXPECT_LE(v, 1.5 * map_.resolution());
  sensor_msgs::PointCloud2ConstIterator<float> z(cloud, "z");
  EXPECT_FLOAT_EQ(*z, kScanFitCloudHeight);
}

TEST_F(ScanFitCloudTest, AtAWrongPoseManyAreFarFromTheWalls) {
  const std::vector<float> d = Distances(ScanFitCloud(scan_, truth_ * Pose2(0.4, 0.2, 0.2), field_, "map", ros::Time()));
  int far = 0;
  for (const float v : d) far += v > 0.25;
  EXPECT_GT(far, 60) << "of " << d.size();
}

TEST_F(ScanFitCloudTest, InvalidReadingsAreLeftOut) {
  scan_.ranges[0] = std::numeric_limits<float>::quiet_NaN();
  scan_.ranges[1] = std::numeric_limits<float>::infinity();
  scan_.ranges[2] = static_cast<float>(scan_.range_max);
  scan_.ranges[3] = 0.0f;  // below range_min
  EXPECT_EQ(Distances(ScanFitCloud(scan_, truth_, field_, "map", ros::Time())).size(), 176u);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
