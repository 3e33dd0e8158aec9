// Exact ray casting: distances to walls on cell boundaries are the analytic
// ones to rounding error, whatever the origin pose of the grid.

#include "tag_amcl/sim/grid_ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim_test_worlds.h"
#include "tag_amcl/common/random.h"

namespace tag_amcl {
namespace {

using testing::AnalyticRange;

GridRayCaster CasterOf(const OccupancyMap& map) {
  std::vector<uint8_t> labels(map.cells().size());
  for (size_t k = 0; k < labels.size(); ++k) labels[k] = map.cells()[k] > 65 ? 1 : 0;
  return GridRayCaster(map.width(), map.height(), map.resolution(), map.origin(), labels);
}

TEST(GridRayCasterTest, BoxRoomRangesAreAnalyticToAMicrometre) {
  const OccupancyMap map = testing::BoxRoomMap(0.0, 0.0, 6.0, 4.0);
  const GridRayCaster caster = CasterOf(map);
  Rng rng(3);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const double x = rng.uniform(0.05, 5.95), y = rng.uniform(0.05, 3.95);
    for (int k = 0; k < 360; ++k) {
      const double a = -M_PI + k * M_PI / 180.0 + rng.uniform(0.0, 0.01);
      const GridRayHit hit = caster.cast(x, y, a, 30.0);
      ASSERT_TRUE(hit.hit);
      const double expected = AnalyticRange(x, y, a, 0.0, 0.0, 6.0, 4.0);
      worst = std::max(worst, std::fabs(hit.range - expected));
    }
  }
  // The issue asks for 1 mm; exact traversal gives rounding error only.
  EXPECT_LT(worst, 1e-6) << "worst error " << worst << " m";
}

TEST(GridRayCasterTest, RotatedAndShiftedGridStaysExact) {
  // The same room in a grid whose origin is turned by 0.3 rad and shifted:
  // walls are still on cell boundaries, now at an angle in the map frame.
  const Pose2 offset(1.7, -0.4, 0.3);
  const OccupancyMap map = testing::BoxRoomMap(0.0, 0.0, 6.0, 4.0, 0.05, 0.2, offset);
  const GridRayCaster caster = CasterOf(map);
  Rng rng(5);
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const double lx = rng.uniform(0.05, 5.95), ly = rng.uniform(0.05, 3.95);  // room frame
    double x, y;
    offset.transformPoint(lx, ly, &x, &y);
    for (int k = 0; k < 90; ++k) {
      const double a_room = -M_PI + k * 4.0 * M_PI / 180.0 + 0.001;
      const GridRayHit hit = caster.cast(x, y, a_room + offset.yaw, 30.0);
      ASSERT_TRUE(hit.hit);
      worst = std::max(worst, std::fabs(hit.range - AnalyticRange(lx, ly, a_room, 0.0, 0.0, 6.0, 4.0)));
    }
  }
  EXPECT_LT(worst, 1e-6) << "worst error " << worst << " m";
}

TEST(GridRayCasterTest, FaceNormalsPointBackAtTheRay) {
  const GridRayCaster caster = CasterOf(testing::BoxRoomMap(0.0, 0.0, 6.0, 4.0));
  GridRayHit east = caster.cast(3.0, 2.0, 0.0, 30.0);
  EXPECT_NEAR(east.range, 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(east.normal_x, -1.0);
  EXPECT_DOUBLE_EQ(east.normal_y, 0.0);
  GridRayHit north = caster.cast(3.0, 2.0, M_PI / 2, 30.0);
  EXPECT_NEAR(north.range, 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(north.normal_y, -1.0);
  GridRayHit south = caster.cast(3.0, 1.0, -M_PI / 2, 30.0);
  EXPECT_NEAR(south.range, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(south.normal_y, 1.0);
}

TEST(GridRayCasterTest, LimitsInsideOutsideAndBeyondRange) {
  const GridRayCaster caster = CasterOf(testing::BoxRoomMap(0.0, 0.0, 6.0, 4.0));
  // Beyond max range: no hit.
  EXPECT_FALSE(caster.cast(3.0, 2.0, 0.0, 2.5).hit);
  EXPECT_TRUE(caster.cast(3.0, 2.0, 0.0, 3.0).hit);
  // Starting inside a wall: range 0, no face.
  const GridRayHit inside = caster.cast(-0.1, 2.0, 0.0, 30.0);
  EXPECT_TRUE(inside.hit);
  EXPECT_DOUBLE_EQ(inside.range, 0.0);
  EXPECT_DOUBLE_EQ(inside.normal_x, 0.0);
  // From outside the grid, the ray enters it and meets the outer face of
  // the west wall (x = -0.2) 0.3 m past the grid edge.
  const GridRayHit from_outside = caster.cast(-1.5, 2.0, 0.0, 30.0);
  ASSERT_TRUE(from_outside.hit);
  EXPECT_NEAR(from_outside.range, 1.3, 1e-9);
  EXPECT_DOUBLE_EQ(from_outside.normal_x, -1.0);
  // Missing the grid entirely.
  EXPECT_FALSE(caster.cast(-1.5, 10.0, 0.0, 30.0).hit);
  EXPECT_THROW(GridRayCaster(3, 3, 0.1, Pose2(), std::vector<uint8_t>(8)), std::invalid_argument);
}

TEST(GridRayCasterTest, TraverseVisitsSolidRunsInOrder) {
  // Two one-cell posts on the ray: both are visited, nearest first.
  std::vector<uint8_t> labels(20 * 1, 0);
  labels[5] = 1;
  labels[12] = 2;
  const GridRayCaster caster(20, 1, 0.1, Pose2(), labels);
  std::vector<std::pair<double, int>> seen;
  caster.traverse(0.05, 0.05, 1.0, 0.0, 30.0, [&](const GridRayHit& h, double exit) {
    seen.push_back({h.range, h.label});
    EXPECT_NEAR(exit - h.range, 0.1, 1e-12);
    return true;
  });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_NEAR(seen[0].first, 0.45, 1e-12);
  EXPECT_EQ(seen[0].second, 1);
  EXPECT_NEAR(seen[1].first, 1.15, 1e-12);
  EXPECT_EQ(seen[1].second, 2);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
