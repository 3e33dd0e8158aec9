// Tests include/tag_amcl/map/likelihood_field.h.
#include "tag_amcl/map/likelihood_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tag_amcl/common/random.h"
#include "testing/ascii_map.h"

namespace tag_amcl {
namespace {

using testing::UniformMap;

OccupancyMap MapWithOccupied(int width, int height, double res,
                             const std::vector<std::pair<int, int>>& occupied,
                             const Pose2& origin = Pose2()) {
  std::vector<int8_t> cells(static_cast<size_t>(width) * height, 0);
  for (const auto& [i, j] : occupied) cells[static_cast<size_t>(j) * width + i] = 100;
  return OccupancyMap(width, height, res, origin, std::move(cells));
}

// Found by fuzz_laser_scan (test/fuzz/corpus/fuzz_laser_scan/crash-a54c0fcd):
// a one-beam scan with range_max 1.8e25 m and a range of 5e21 m is consistent, so its
// endpoint reached the kidnap monitor's distanceAt, which cast 5e21 cells to
// int (UB). Points far off the map, inf and NaN now read as max_distance.
TEST(LikelihoodField, PointsFarOffTheMapReadAsMaxDistance) {
  const OccupancyMap map = UniformMap(10, 10, 0.1, 0);
  const LikelihoodField field(map, 2.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (double far : {5.15e21, -5.15e21, 1e300, inf, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_DOUBLE_EQ(field.distanceAt(far, 0.5), 2.0) << far;
    EXPECT_DOUBLE_EQ(field.distanceAt(0.5, far), 2.0) << far;
    int i = 0, j = 0;
    map.worldToCell(far, far, &i, &j);
    EXPECT_FALSE(map.inBounds(i, j)) << far;
  }
  int i = 0, j = 0;
  map.worldToCell(0.55, 0.25, &i, &j);
  EXPECT_EQ(i, 5);
  EXPECT_EQ(j, 2);
}

TEST(LikelihoodField, RejectsBadMaxDistance) {
  const OccupancyMap map = UniformMap(2, 2, 0.1, 0);
  EXPECT_THROW(LikelihoodField(map, 0.0), std::invalid_argument);
  EXPECT_THROW(LikelihoodField(map, -1.0), std::invalid_argument);
  EXPECT_THROW(LikelihoodField(map, 65.5), std::invalid_argument);
  EXPECT_THROW(LikelihoodField(map, std::nan("")), std::invalid_argument);
  EXPECT_NO_THROW(LikelihoodField(map, 65.0));
}

TEST(LikelihoodField, ExactEuclideanDistanceThreeFourFive) {
  const double res = 0.1;
  const OccupancyMap map = MapWithOccupied(12, 12, res, {{2, 2}});
  const LikelihoodField field(map, 2.0);
  EXPECT_EQ(field.width(), 12);
  EXPECT_EQ(field.height(), 12);
  EXPECT_DOUBLE_EQ(field.distance(2, 2), 0.0);
  // (2,2) -> (5,6): 3 and 4 cells, exactly 5 cells = 0.5 m (not a chamfer value).
  EXPECT_EQ(field.code(5, 6), 500);
  EXPECT_NEAR(field.distance(5, 6), 5 * res, 1e-9);
  EXPECT_NEAR(field.distance(6, 5), 5 * res, 1e-9);
  // (2,2) -> (3,3): sqrt(2) cells.
  EXPECT_NEAR(field.distance(3, 3), std::sqrt(2.0) * res, 0.0005 + 1e-9);
  EXPECT_NEAR(field.distance(2, 7), 5 * res, 1e-9);
}

TEST(LikelihoodField, MatchesBruteForceOnRandomObstacles) {
  const double res = 0.05;
  const int w = 40, h = 30;
  Rng rng(11);
  std::vector<std::pair<int, int>> occupied;
  for (int k = 0; k < 25; ++k) occupied.emplace_back(rng.uniformIndex(w), rng.uniformIndex(h));
  const OccupancyMap map = MapWithOccupied(w, h, res, occupied);
  const double max_d = 0.6;
  const LikelihoodField field(map, max_d);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      double best = 1e9;
      for (const auto& [oi, oj] : occupied) best = std::min(best, std::hypot(i - oi, j - oj) * res);
      const double expected = std::min(best, max_d);
      // Stored in millimetres: at most half a quantum off.
      ASSERT_NEAR(field.distance(i, j), expected, 0.0005 + 1e-6) << "cell " << i << "," << j;
    }
  }
}

TEST(LikelihoodField, ClipsAtMaxDistance) {
  const OccupancyMap map = MapWithOccupied(30, 3, 0.1, {{0, 1}});
  const LikelihoodField field(map, 0.35);
  EXPECT_EQ(field.maxCode(), 350);
  EXPECT_NEAR(field.distance(3, 1), 0.3, 1e-9);
  EXPECT_NEAR(field.distance(4, 1), 0.35, 1e-9);
  EXPECT_NEAR(field.distance(29, 1), 0.35, 1e-9);
  EXPECT_DOUBLE_EQ(field.maxDistance(), 0.35);
}

TEST(LikelihoodField, OutsideTheMapReadsMaxDistance) {
  const OccupancyMap map = MapWithOccupied(10, 10, 0.1, {{0, 0}}, Pose2(1.0, 1.0, 0.0));
  const LikelihoodField field(map, 2.0);
  EXPECT_NEAR(field.distanceAt(1.05, 1.05), 0.0, 1e-9);  // the occupied cell
  EXPECT_DOUBLE_EQ(field.distanceAt(0.99, 1.05), 2.0);    // just left of the map
  EXPECT_DOUBLE_EQ(field.distanceAt(1.05, 0.95), 2.0);    // just below it
  EXPECT_DOUBLE_EQ(field.distanceAt(2.01, 1.5), 2.0);     // right of it
  EXPECT_DOUBLE_EQ(field.distanceAt(-100.0, 100.0), 2.0);
}

TEST(LikelihoodField, DistanceAtFollowsTheOriginYaw) {
  // Origin at (2, 0) turned +90 deg: cell (i, j) centre is at (2 - (j+.5)r, (i+.5)r).
  const double res = 0.1;
  const OccupancyMap map = MapWithOccupied(10, 10, res, {{0, 0}}, Pose2(2.0, 0.0, M_PI / 2));
  const LikelihoodField field(map, 2.0);
  EXPECT_NEAR(field.distanceAt(2.0 - 0.05, 0.05), 0.0, 1e-9);
  // Cell (3, 4): 5 cells from (0, 0).
  EXPECT_NEAR(field.distanceAt(2.0 - 0.45, 0.35), 0.5, 1e-9);
  // (2.05, 0.05) is at grid y = -0.05: outside, although it is near cell (0, 0).
  EXPECT_DOUBLE_EQ(field.distanceAt(2.05, 0.05), 2.0);
}

TEST(LikelihoodField, MapWithoutOccupiedCellIsMaxEverywhere) {
  std::vector<int8_t> cells(20 * 10, 0);
  cells[5] = -1;
  cells[17] = 50;  // graded, not occupied
  cells[33] = 65;  // the occupied class starts above 65
  const OccupancyMap map(20, 10, 0.05, Pose2(), std::move(cells));
  const LikelihoodField field(map, 1.5);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) ASSERT_EQ(field.code(i, j), field.maxCode()) << i << "," << j;
}

TEST(LikelihoodField, UnknownCellsAreNotObstacles) {
  std::vector<int8_t> cells(10, 0);
  cells[0] = 100;
  cells[5] = -1;
  const OccupancyMap map(10, 1, 0.1, Pose2(), std::move(cells));
  const LikelihoodField field(map, 2.0);
  EXPECT_NEAR(field.distance(5, 0), 0.5, 1e-9);
  EXPECT_NEAR(field.distance(6, 0), 0.6, 1e-9);
}

TEST(LikelihoodField, GradedValuesAbove65AreObstacles) {
  std::vector<int8_t> cells(10, 0);
  cells[0] = 66;
  const OccupancyMap map(10, 1, 0.1, Pose2(), std::move(cells));
  EXPECT_NEAR(LikelihoodField(map, 2.0).distance(4, 0), 0.4, 1e-9);
}

TEST(LikelihoodField, EmptyMap) {
  const LikelihoodField field(OccupancyMap(), 2.0);
  EXPECT_EQ(field.width(), 0);
  EXPECT_DOUBLE_EQ(field.distanceAt(0.0, 0.0), 2.0);
}

TEST(LikelihoodField, CompactStorage) {
  const LikelihoodField field(UniformMap(4, 4, 0.1, 0), 2.0);
  EXPECT_LE(field.bytesPerCell(), 4u);
  EXPECT_GE(LikelihoodField::kQuantumMetres * 65535, 65.0);  // 65 m fits the code type
}

TEST(LikelihoodField, KeepsMapGeometry) {
  const OccupancyMap map = UniformMap(3, 4, 0.025, 0, Pose2(-1, 2, 0.3));
  const LikelihoodField field(map, 1.0);
  EXPECT_DOUBLE_EQ(field.resolution(), 0.025);
  EXPECT_DOUBLE_EQ(field.origin().yaw, 0.3);
  EXPECT_EQ(field.height(), 4);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
