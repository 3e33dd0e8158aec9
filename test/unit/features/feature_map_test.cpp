// The feature map: what falls in each grid cell and what association
// compares with; built from an occupancy map by the scan's own extractor
// (walls on the faces a laser hits, corners where they meet, the two faces
// of a thin wall kept apart), plus given vertical edges.

#include "tag_amcl/features/feature_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tag_amcl/features/feature_map_builder.h"
#include "testing/validation_cases.h"
#include "testing/worlds.h"
#include "unit/sim/sim_test_worlds.h"

namespace tag_amcl {
namespace {

LineSegment Segment(double x0, double y0, double x1, double y1, const Eigen::Vector2d& free_side) {
  LineSegment l;
  l.start = Eigen::Vector2d(x0, y0);
  l.end = Eigen::Vector2d(x1, y1);
  const Eigen::Vector2d d = (l.end - l.start).normalized();
  Eigen::Vector2d n(d.y(), -d.x());
  if (n.dot(free_side - l.start) > 0.0) n = -n;  // from the free side into the wall
  l.alpha = std::atan2(n.y(), n.x());
  l.c = n.dot(l.start);
  return l;
}

bool Contains(FeatureIndexRange r, int id) { return std::find(r.begin(), r.end(), id) != r.end(); }

TEST(FeatureMapTest, CellsHoldWhatFallsInThemAndCandidatesTheNeighbourhood) {
  FeatureGrid grid;
  grid.cell_size = 1.0;
  grid.width = 10;
  grid.height = 5;
  grid.neighbourhood = 1;
  const std::vector<LineSegment> lines = {Segment(0.5, 2.5, 6.5, 2.5, {3, 1}), Segment(8.2, 0.2, 8.2, 4.8, {7, 2})};
  const std::vector<MapPoint> points = {{Eigen::Vector2d(3.5, 0.5), MapPointKind::kCorner},
                                        {Eigen::Vector2d(20.0, 0.5), MapPointKind::kLineEnd}};  // outside
  const FeatureMap map(grid, lines, points);
  int i, j;
  ASSERT_TRUE(map.cellOf(3.2, 2.5, &i, &j));
  EXPECT_EQ(i, 3);
  EXPECT_EQ(j, 2);
  EXPECT_FALSE(map.cellOf(-0.1, 2.0, &i, &j));
  EXPECT_FALSE(map.cellOf(10.0, 2.0, &i, &j));
  // Line 0 crosses cells (0..6, 2), line 1 cells (8, 0..4).
  for (int x = 0; x < 10; ++x) {
    EXPECT_EQ(Contains(map.linesInCell(x, 2), 0), x <= 6) << x;
    EXPECT_EQ(Contains(map.linesInCell(x, 2), 1), x == 8) << x;
  }
  EXPECT_TRUE(map.linesInCell(3, 1).empty());
  EXPECT_TRUE(Contains(map.pointsInCell(3, 0), 0));
  EXPECT_EQ(map.pointsInCell(3, 0).size(), 1u);
  // Candidates: the 3 x 3 neighbourhood, each feature once.
  EXPECT_TRUE(Contains(map.lineCandidates(map.cellIndex(3, 1)), 0));
  EXPECT_TRUE(Contains(map.lineCandidates(map.cellIndex(3, 3)), 0));
  EXPECT_FALSE(Contains(map.lineCandidates(map.cellIndex(3, 4)), 0));
  EXPECT_TRUE(Contains(map.lineCandidates(map.cellIndex(7, 1)), 0));  // diagonal neighbour of (6, 2)
  EXPECT_FALSE(Contains(map.lineCandidates(map.cellIndex(7, 0)), 0));
  EXPECT_EQ(map.lineCandidates(map.cellIndex(7, 2)).size(), 2u);
  EXPECT_TRUE(Contains(map.pointCandidates(map.cellIndex(4, 1)), 0));
  EXPECT_FALSE(Contains(map.pointCandidates(map.cellIndex(5, 1)), 0));
  EXPECT_DOUBLE_EQ(map.lineC()[0], lines[0].c);
}

TEST(FeatureMapTest, RotatedGridOrigin) {
  FeatureGrid grid;
  grid.origin = Pose2(1.0, 2.0, M_PI / 2);  // the grid's x axis along the map's y
  grid.cell_size = 0.5;
  grid.width = 4;
  grid.height = 4;
  const FeatureMap map(grid, {}, {});
  int i, j;
  ASSERT_TRUE(map.cellOf(0.8, 2.6, &i, &j));  // 0.6 along the grid's x, 0.2 along its y
  EXPECT_EQ(i, 1);
  EXPECT_EQ(j, 0);
  EXPECT_FALSE(map.cellOf(1.2, 2.6, &i, &j));
}

TEST(FeatureMapTest, BadGridIsNamed) {
  FeatureGrid grid;
  grid.cell_size = 0.0;
  grid.width = 3;
  grid.height = 0;
  const std::vector<std::string> errors = ValidateFeatureGrid(grid);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectErrorsAre(errors, {"grid.cell_size (0) must be > 0",
                                                              "grid.height (0) must be >= 1"}));
  EXPECT_THROW(FeatureMap(grid, {}, {}), std::invalid_argument);
}

// Is there a map line x cos(alpha) + y sin(alpha) = c spanning [from, to]?
bool HasLine(const FeatureMap& map, double alpha, double c, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  for (const LineSegment& l : map.lines()) {
    if (std::fabs(AngleDiff(l.alpha, alpha)) > 1e-6 || std::fabs(l.c - c) > 1e-6) continue;
    const bool forward = (l.start - from).norm() < 0.06 && (l.end - to).norm() < 0.06;
    const bool backward = (l.start - to).norm() < 0.06 && (l.end - from).norm() < 0.06;
    if (forward || backward) return true;
  }
  return false;
}

TEST(FeatureMapBuilderTest, RoomWithPillarGivesItsWallsAndCorners) {
  // Inside [0, 6] x [0, 4], walls 0.2 m, a pillar [4, 4.4] x [1, 1.4]; 0.05 m cells.
  const OccupancyMap occupancy = testing::WithSolid(testing::BoxRoomMap(0.0, 0.0, 6.0, 4.0), 4.0, 1.0, 4.4, 1.4);
  const FeatureMap map = BuildFeatureMap(occupancy, FeatureMapBuildParams{});
  // Normals point into the walls: the room's faces outwards, the pillar's inwards.
  EXPECT_TRUE(HasLine(map, -M_PI / 2, 0.0, {0, 0}, {6, 0}));
  EXPECT_TRUE(HasLine(map, M_PI / 2, 4.0, {0, 4}, {6, 4}));
  EXPECT_TRUE(HasLine(map, -M_PI, 0.0, {0, 0}, {0, 4}));
  EXPECT_TRUE(HasLine(map, 0.0, 6.0, {6, 0}, {6, 4}));
  EXPECT_TRUE(HasLine(map, M_PI / 2, 1.0, {4, 1}, {4.4, 1}));
  EXPECT_TRUE(HasLine(map, -M_PI / 2, -1.4, {4, 1.4}, {4.4, 1.4}));
  EXPECT_TRUE(HasLine(map, 0.0, 4.0, {4, 1}, {4, 1.4}));
  EXPECT_TRUE(HasLine(map, -M_PI, -4.4, {4.4, 1}, {4.4, 1.4}));
  EXPECT_EQ(map.lines().size(), 8u);
  // Corners exactly where the faces meet, no loose wall ends.
  const std::vector<Eigen::Vector2d> corners = {{0, 0}, {6, 0}, {6, 4}, {0, 4}, {4, 1}, {4.4, 1}, {4.4, 1.4}, {4, 1.4}};
  ASSERT_EQ(map.points().size(), corners.size());
  for (const Eigen::Vector2d& c : corners) {
    double best = 1e9;
    for (const MapPoint& p : map.points()) {
      if (p.kind == MapPointKind::kCorner) best = std::min(best, (p.position - c).norm());
    }
    EXPECT_LT(best, 1e-6) << "no corner at " << c.transpose();
  }
  // The grid: whole map cells, the map's origin.
  EXPECT_NEAR(map.grid().cell_size, 0.5, 1e-12);
  EXPECT_EQ(map.grid().origin.x, occupancy.origin().x);
}

TEST(FeatureMapBuilderTest, FaceOffsetZeroPutsWallsOnTheCellCentres) {
  // For maps rasterised from laser hits (SLAM): the wall through the boundary cells' centres.
  const OccupancyMap occupancy = testing::BoxRoomMap(0.0, 0.0, 6.0, 4.0);
  FeatureMapBuildParams params;
  params.face_offset = 0.0;
  const FeatureMap map = BuildFeatureMap(occupancy, params);
  EXPECT_TRUE(HasLine(map, -M_PI / 2, 0.025, {0, -0.025}, {6, -0.025}));
  EXPECT_TRUE(HasLine(map, 0.0, 6.025, {6.025, 0}, {6.025, 4}));
  params.face_offset = 0.7;
  EXPECT_EQ(ValidateFeatureMapBuildParams(params).at(0), "feature_map.face_offset (0.7) must be in [0, 0.5]");
}

TEST(FeatureMapBuilderTest, ThinWallHasTwoFacesAndGivenEdgesArePoints) {
  // A one-cell wall across the room of testing::RoomMap (x = 4.5 m, y 2.5..3.9): free on both sides.
  const OccupancyMap occupancy = testing::RoomMap();
  const std::vector<Eigen::Vector2d> edges = {{2.0, 3.9}, {0.1, 0.1}};  // the second is a corner already
  const FeatureMap map = BuildFeatureMap(occupancy, FeatureMapBuildParams{}, edges);
  EXPECT_TRUE(HasLine(map, 0.0, 4.5, {4.5, 2.5}, {4.5, 3.9}));
  EXPECT_TRUE(HasLine(map, -M_PI, -4.6, {4.6, 2.5}, {4.6, 3.9}));
  int given = 0;
  for (const MapPoint& p : map.points()) {
    if (p.kind != MapPointKind::kVerticalEdge) continue;
    ++given;
    EXPECT_LT((p.position - edges[0]).norm(), 1e-12);
  }
  EXPECT_EQ(given, 1);  // (0.1, 0.1) merged with the room's corner
  // The stub's free end (4.5..4.6, 2.5) gives line ends (or corners with its end face).
  double best = 1e9;
  for (const MapPoint& p : map.points()) best = std::min(best, (p.position - Eigen::Vector2d(4.55, 2.5)).norm());
  EXPECT_LT(best, 0.05 + 1e-9);
}

TEST(FeatureMapBuilderTest, EmptyMapAndBadParametersAreRefused) {
  EXPECT_THROW(BuildFeatureMap(OccupancyMap(), FeatureMapBuildParams{}), std::invalid_argument);
  FeatureMapBuildParams p;
  p.cell_size = -1.0;
  p.lines.min_points = 0;
  const std::vector<std::string> errors = ValidateFeatureMapBuildParams(p);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectErrorsAre(errors, {"feature_map.cell_size (-1) must be > 0",
                                                              "feature_map.lines.min_points (0) must be >= 2"}));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
