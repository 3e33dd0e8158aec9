// Tests include/tag_amcl/ros/landmark_clouds.h: the drawn line points lie on
// the segment moved into the map frame, from end to end at the spacing; a
// point landmark lands where the pose puts it, with its worst-direction sigma.
#include "tag_amcl/ros/landmark_clouds.h"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace tag_amcl {
namespace {

std::vector<float> Field(const sensor_msgs::PointCloud2& cloud, const char* name) {
  std::vector<float> v;
  for (sensor_msgs::PointCloud2ConstIterator<float> it(cloud, name); it != it.end(); ++it) v.push_back(*it);
  return v;
}

LineSegment Segment(double x0, double y0, double x1, double y1) {
  LineSegment line;
  line.start = Eigen::Vector2d(x0, y0);
  line.end = Eigen::Vector2d(x1, y1);
  return line;
}

TEST(LineCloudTest, PointsRunAlongEachSegmentInTheMapFrame) {
  const Pose2 pose(3.0, -1.0, M_PI / 2);
  const std::vector<LineSegment> lines = {Segment(1.0, 0.0, 1.0, 2.0), Segment(0.0, -1.0, 0.5, -1.0)};
  const sensor_msgs::PointCloud2 cloud = LineCloud(lines, pose, "map", ros::Time(4.0));
  EXPECT_EQ(cloud.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(cloud.header.stamp.toSec(), 4.0);
  const std::vector<float> x = Field(cloud, "x"), y = Field(cloud, "y"), index = Field(cloud, "line"),
                           length = Field(cloud, "length"), z = Field(cloud, "z");
  // 2 m at 0.05 m: 41 points with both ends; 0.5 m: 11.
  ASSERT_EQ(x.size(), 52u);
  // base (1, t) -> map (3 - t, 0): the first segment along the map's x axis at y = 0.
  for (size_t i = 0; i < 41; ++i) {
    EXPECT_FLOAT_EQ(index[i], 0.0f);
    EXPECT_NEAR(y[i], 0.0, 1e-6);
    EXPECT_NEAR(x[i], 3.0 - 0.05 * i, 1e-5);
    EXPECT_FLOAT_EQ(length[i], 2.0f);
    EXPECT_FLOAT_EQ(z[i], kLandmarkCloudHeight);
  }
  // base (t, -1) -> map (4, t - 1).
  for (size_t i = 41; i < 52; ++i) {
    EXPECT_FLOAT_EQ(index[i], 1.0f);
    EXPECT_NEAR(x[i], 4.0, 1e-6);
    EXPECT_NEAR(y[i], -1.0 + 0.05 * (i - 41), 1e-5);
  }
}

TEST(LineCloudTest, NoLinesAndCorruptSegmentsGiveABoundedCloud) {
  EXPECT_EQ(LineCloud({}, Pose2(), "map", ros::Time()).width, 0u);
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<LineSegment> bad = {Segment(0, 0, inf, 0), Segment(0, 0, 1e9, 0)};
  const sensor_msgs::PointCloud2 cloud = LineCloud(bad, Pose2(), "map", ros::Time());
  EXPECT_LE(cloud.width, 1u + 4001u);  // the infinite one: none; the huge one capped
}

TEST(PointLandmarkCloudTest, PointsWhereThePosePutsThemWithTheirWorstSigma) {
  PointLandmark corner;
  corner.position = Eigen::Vector2d(2.0, 0.0);
  corner.covariance << 0.0004, 0.0, 0.0, 0.0009;  // sigmas 2 cm and 3 cm
  const sensor_msgs::PointCloud2 cloud = PointLandmarkCloud({corner}, Pose2(1.0, 1.0, M_PI), "odom", ros::Time());
  EXPECT_EQ(cloud.header.frame_id, "odom");
  const std::vector<float> x = Field(cloud, "x"), y = Field(cloud, "y"), sigma = Field(cloud, "sigma");
  ASSERT_EQ(x.size(), 1u);
  EXPECT_NEAR(x[0], -1.0, 1e-6);
  EXPECT_NEAR(y[0], 1.0, 1e-6);
  EXPECT_NEAR(sigma[0], 0.03, 1e-6);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
