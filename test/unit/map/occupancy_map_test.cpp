// Tests include/tag_amcl/map/occupancy_map.h.
#include "tag_amcl/map/occupancy_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "testing/ascii_map.h"

namespace tag_amcl {
namespace {

using testing::MapFromAscii;
using testing::UniformMap;

TEST(OccupancyMap, DefaultIsEmpty) {
  const OccupancyMap map;
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.width(), 0);
  EXPECT_EQ(map.countFree(), 0);
}

TEST(OccupancyMap, RejectsSizeMismatchAndBadResolution) {
  EXPECT_THROW(OccupancyMap(3, 2, 0.1, Pose2(), std::vector<int8_t>(5, 0)), std::invalid_argument);
  EXPECT_THROW(OccupancyMap(-1, 2, 0.1, Pose2(), {}), std::invalid_argument);
  EXPECT_THROW(OccupancyMap(1, 1, 0.0, Pose2(), {0}), std::invalid_argument);
  EXPECT_THROW(OccupancyMap(1, 1, -0.05, Pose2(), {0}), std::invalid_argument);
  EXPECT_THROW(OccupancyMap(1, 1, std::nan(""), Pose2(), {0}), std::invalid_argument);
  EXPECT_THROW(OccupancyMap(1, 1, INFINITY, Pose2(), {0}), std::invalid_argument);
  EXPECT_NO_THROW(OccupancyMap(0, 0, 0.1, Pose2(), {}));
}

TEST(OccupancyMap, RowMajorFromTheBottomLeft) {
  // Ascii row 0 is the top: '#' at the top-left is cell (0, 1).
  const OccupancyMap map = MapFromAscii({"#..",
                                         "..?"},
                                        0.1);
  EXPECT_EQ(map.width(), 3);
  EXPECT_EQ(map.height(), 2);
  EXPECT_EQ(+map.value(0, 1), 100);
  EXPECT_EQ(+map.value(2, 0), -1);
  EXPECT_EQ(map.index(2, 1), 5);
  EXPECT_EQ(map.cells()[5], 0);
}

TEST(OccupancyMap, CellClasses) {
  // 0 free; 1..65 neither; 66..100 occupied; -1 unknown.
  const OccupancyMap map(6, 1, 0.1, Pose2(), {0, 1, 65, 66, 100, -1});
  EXPECT_TRUE(map.isFree(0, 0));
  EXPECT_FALSE(map.isOccupied(0, 0));
  EXPECT_FALSE(map.isFree(1, 0));
  EXPECT_FALSE(map.isOccupied(1, 0));
  EXPECT_FALSE(map.isOccupied(2, 0));
  EXPECT_TRUE(map.isOccupied(3, 0));
  EXPECT_TRUE(map.isOccupied(4, 0));
  EXPECT_FALSE(map.isFree(5, 0));
  EXPECT_FALSE(map.isOccupied(5, 0));
  EXPECT_EQ(map.countFree(), 1);
}

TEST(OccupancyMap, InBounds) {
  const OccupancyMap map = UniformMap(4, 3, 0.5, 0);
  EXPECT_TRUE(map.inBounds(0, 0));
  EXPECT_TRUE(map.inBounds(3, 2));
  EXPECT_FALSE(map.inBounds(4, 0));
  EXPECT_FALSE(map.inBounds(0, 3));
  EXPECT_FALSE(map.inBounds(-1, 0));
  EXPECT_FALSE(map.inBounds(0, -1));
}

TEST(OccupancyMap, CellCenterWithoutYaw) {
  const OccupancyMap map = UniformMap(4, 3, 0.5, 0, Pose2(-1.0, 2.0, 0.0));
  double x, y;
  map.cellCenter(0, 0, &x, &y);
  EXPECT_NEAR(x, -0.75, 1e-12);
  EXPECT_NEAR(y, 2.25, 1e-12);
  map.cellCenter(3, 2, &x, &y);
  EXPECT_NEAR(x, 0.75, 1e-12);
  EXPECT_NEAR(y, 3.25, 1e-12);
}

TEST(OccupancyMap, CellCenterWithOriginYaw) {
  // Origin at (1, 2) turned a quarter left: the grid's +i runs along map +y,
  // its +j along map -x.
  const OccupancyMap map = UniformMap(4, 3, 0.5, 0, Pose2(1.0, 2.0, M_PI / 2));
  double x, y;
  map.cellCenter(0, 0, &x, &y);
  EXPECT_NEAR(x, 0.75, 1e-12);
  EXPECT_NEAR(y, 2.25, 1e-12);
  map.cellCenter(3, 2, &x, &y);
  EXPECT_NEAR(x, -0.25, 1e-12);
  EXPECT_NEAR(y, 3.75, 1e-12);
}

TEST(OccupancyMap, WorldToCellWithOriginYaw) {
  const OccupancyMap map = UniformMap(4, 3, 0.5, 0, Pose2(1.0, 2.0, M_PI / 2));
  int i, j;
  map.worldToCell(-0.25, 3.75, &i, &j);
  EXPECT_EQ(i, 3);
  EXPECT_EQ(j, 2);
  map.worldToCell(0.99, 2.01, &i, &j);  // just inside the lower-left corner
  EXPECT_EQ(i, 0);
  EXPECT_EQ(j, 0);
  // Just outside along -i: floor, not truncation towards zero.
  map.worldToCell(0.9, 1.9, &i, &j);
  EXPECT_EQ(i, -1);
  EXPECT_EQ(j, 0);
  // Beyond the last row along +j (map -x).
  map.worldToCell(-0.6, 2.1, &i, &j);
  EXPECT_EQ(i, 0);
  EXPECT_EQ(j, 3);
}

TEST(OccupancyMap, CellCenterWorldToCellRoundTrip) {
  const OccupancyMap map = UniformMap(7, 5, 0.05, 0, Pose2(-3.2, 1.7, 2.3));
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      double x, y;
      map.cellCenter(i, j, &x, &y);
      int ri, rj;
      map.worldToCell(x, y, &ri, &rj);
      EXPECT_EQ(ri, i);
      EXPECT_EQ(rj, j);
    }
  }
}

TEST(OccupancyMap, AdjacentCellCentersAreOneResolutionApart) {
  const double res = 0.05;
  const OccupancyMap map = UniformMap(3, 3, res, 0, Pose2(0.4, -0.3, -0.9));
  double x0, y0, x1, y1, x2, y2;
  map.cellCenter(1, 1, &x0, &y0);
  map.cellCenter(2, 1, &x1, &y1);
  map.cellCenter(1, 2, &x2, &y2);
  EXPECT_NEAR(std::hypot(x1 - x0, y1 - y0), res, 1e-12);
  EXPECT_NEAR(std::atan2(y1 - y0, x1 - x0), -0.9, 1e-12);               // +i along the origin's yaw
  EXPECT_NEAR(std::atan2(y2 - y0, x2 - x0), -0.9 + M_PI / 2, 1e-12);    // +j to its left
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
