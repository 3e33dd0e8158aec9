// Tests include/tag_amcl/tags/station_pose.h: the pose of a station (two
// tags on one machine) relative to base_link from the tags' observed
// positions, worked by hand, its covariance, and the refusals.
#include "tag_amcl/tags/station_pose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "tag_amcl/common/random.h"
#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

TagObservation At(int id, double x, double y) {
  TagObservation o;
  o.id = id;
  o.position_in_base = Eigen::Vector2d(x, y);
  return o;
}

TEST(MeasureStationPose, TagsAheadAcrossTheViewGiveTheMidpointFacingTheRobot) {
  // Tags 2 m ahead, 0.3 m left and right. Midpoint (2, 0); baseline (0, -0.6)
  // has normals (1, 0) and (-1, 0); the one towards base_link is (-1, 0):
  // yaw pi.
  StationSighting s;
  std::string why;
  ASSERT_TRUE(MeasureStationPose(At(3, 2.0, 0.3), 0.01, At(4, 2.0, -0.3), 0.02, &s, &why)) << why;
  EXPECT_TRUE(PoseNear(s.station_in_base, Pose2(2.0, 0.0, M_PI), 1e-12));
  ASSERT_EQ(s.tag_ids.size(), 2u);
  EXPECT_EQ(s.tag_ids[0], 3);
  EXPECT_EQ(s.tag_ids[1], 4);
  // Midpoint: (0.01^2 + 0.02^2) / 4 = 1.25e-4 m^2 per axis; yaw of a 0.6 m
  // baseline: (0.01^2 + 0.02^2) / 0.6^2 = 1.3889e-3 rad^2.
  EXPECT_NEAR(s.covariance(0, 0), 1.25e-4, 1e-15);
  EXPECT_NEAR(s.covariance(1, 1), 1.25e-4, 1e-15);
  EXPECT_NEAR(s.covariance(2, 2), 5e-4 / 0.36, 1e-15);
  EXPECT_EQ(s.covariance(0, 1), 0.0);
  EXPECT_EQ(s.covariance(0, 2), 0.0);
  EXPECT_EQ(s.covariance(1, 2), 0.0);
  EXPECT_TRUE(s.covariance.isApprox(s.covariance.transpose()));
}

TEST(MeasureStationPose, ObliqueStationByHand) {
  // Tags at (1, 2) and (2, 1): midpoint (1.5, 1.5), baseline (1, -1) of
  // length sqrt 2, normal towards the robot (-1, -1) / sqrt 2: yaw -3 pi / 4.
  StationSighting s;
  std::string why;
  ASSERT_TRUE(MeasureStationPose(At(0, 1.0, 2.0), 0.01, At(1, 2.0, 1.0), 0.01, &s, &why)) << why;
  EXPECT_TRUE(PoseNear(s.station_in_base, Pose2(1.5, 1.5, -3.0 * M_PI / 4.0), 1e-12));
  EXPECT_NEAR(s.covariance(0, 0), 2e-4 / 4.0, 1e-15);
  EXPECT_NEAR(s.covariance(2, 2), 2e-4 / 2.0, 1e-15);
  // The robot (base_link origin) is in front of the station: at positive x
  // in the station frame.
  const Pose2 base_in_station = s.station_in_base.inverse();
  EXPECT_GT(base_in_station.x, 0.0);
  EXPECT_NEAR(base_in_station.x, 1.5 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(base_in_station.y, 0.0, 1e-12);
}

TEST(MeasureStationPose, TheOrderOfTheTagsChangesOnlyTheIdOrder) {
  StationSighting ab, ba;
  std::string why;
  ASSERT_TRUE(MeasureStationPose(At(5, 1.2, 0.9), 0.01, At(6, 2.1, -0.4), 0.03, &ab, &why));
  ASSERT_TRUE(MeasureStationPose(At(6, 2.1, -0.4), 0.03, At(5, 1.2, 0.9), 0.01, &ba, &why));
  EXPECT_TRUE(PoseNear(ab.station_in_base, ba.station_in_base, 1e-12));
  EXPECT_TRUE(ab.covariance.isApprox(ba.covariance, 1e-12));
  EXPECT_EQ(ab.tag_ids, (std::vector<int>{5, 6}));
  EXPECT_EQ(ba.tag_ids, (std::vector<int>{6, 5}));
}

TEST(MeasureStationPose, StationSeenFromAnywhereGivesTheSamePoseInTheMap) {
  // A machine at (4, 1) facing yaw 2.0 with tags 0.25 m either side of its
  // centre; the robot at several poses in front of it.
  const Pose2 station_in_map(4.0, 1.0, 2.0);
  const Pose2 tag_a = station_in_map * Pose2(0.0, 0.25, 0.0);
  const Pose2 tag_b = station_in_map * Pose2(0.0, -0.25, 0.0);
  for (const Pose2& front : {Pose2(2.0, 0.0, M_PI), Pose2(1.0, 1.5, M_PI + 0.4), Pose2(3.0, -2.0, 2.3)}) {
    const Pose2 base_in_map = station_in_map * front;
    const Pose2 a = base_in_map.inverse() * tag_a, b = base_in_map.inverse() * tag_b;
    StationSighting s;
    std::string why;
    ASSERT_TRUE(MeasureStationPose(At(1, a.x, a.y), 0.01, At(2, b.x, b.y), 0.01, &s, &why)) << why;
    EXPECT_TRUE(PoseNear(base_in_map * s.station_in_base, station_in_map, 1e-9));
  }
}

TEST(MeasureStationPose, CovarianceMatchesMonteCarlo) {
  // 20000 noisy sightings of the first case: sample variances within 5 %.
  Rng rng(3);
  const double sa = 0.01, sb = 0.02;
  double vx = 0, vy = 0, vyaw = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    StationSighting s;
    std::string why;
    ASSERT_TRUE(MeasureStationPose(At(0, 2.0 + sa * rng.gaussian(), 0.3 + sa * rng.gaussian()), sa,
                                   At(1, 2.0 + sb * rng.gaussian(), -0.3 + sb * rng.gaussian()), sb, &s, &why));
    vx += std::pow(s.station_in_base.x - 2.0, 2);
    vy += std::pow(s.station_in_base.y, 2);
    vyaw += std::pow(AngleDiff(s.station_in_base.yaw, M_PI), 2);
  }
  EXPECT_NEAR(vx / n, 1.25e-4, 0.05 * 1.25e-4);
  EXPECT_NEAR(vy / n, 1.25e-4, 0.05 * 1.25e-4);
  EXPECT_NEAR(vyaw / n, 5e-4 / 0.36, 0.05 * 5e-4 / 0.36);
}

TEST(MeasureStationPose, RefusesCoincidentTags) {
  StationSighting s;
  s.station_in_base = Pose2(7.0, 7.0, 7.0);
  std::string why;
  EXPECT_FALSE(MeasureStationPose(At(0, 2.0, 0.3), 0.01, At(1, 2.0, 0.3), 0.01, &s, &why));
  EXPECT_EQ(why, "the two tags coincide");
  why.clear();
  EXPECT_FALSE(MeasureStationPose(At(0, 2.0, 0.3), 0.01, At(1, 2.0054, 0.3072), 0.01, &s, &why));  // 9 mm apart
  EXPECT_EQ(why, "the two tags coincide");
  // The output is left alone on refusal.
  EXPECT_TRUE(PoseNear(s.station_in_base, Pose2(7.0, 7.0, 7.0), 0.0));
  EXPECT_TRUE(s.tag_ids.empty());
  // Just over 1 cm is accepted.
  EXPECT_TRUE(MeasureStationPose(At(0, 2.0, 0.3), 0.01, At(1, 2.0, 0.3105), 0.01, &s, &why));
}

TEST(MeasureStationPose, RefusesNonFinitePositions) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : {std::pair<TagObservation, TagObservation>{At(0, nan, 0.3), At(1, 2.0, -0.3)},
                             {At(0, 2.0, 0.3), At(1, 2.0, nan)},
                             {At(0, inf, 0.3), At(1, 2.0, -0.3)}}) {
    StationSighting s;
    std::string why;
    EXPECT_FALSE(MeasureStationPose(a, 0.01, b, 0.01, &s, &why));
    EXPECT_EQ(why, "a tag position is not finite");
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
