// Tests include/tag_amcl/filter/scan_consistency.h on the test corridor with
// exact scans: the right pose fits, clutter in front of the walls only ends
// beams short (conflict stays 0), a wrong pose sends beams through mapped
// walls, readings at range_max are not scored, unknown cells let beams
// through, and a pose inside a wall contradicts every beam.
#include "tag_amcl/filter/scan_consistency.h"

#include <gtest/gtest.h>

#include "testing/scan_simulator.h"
#include "testing/worlds.h"

namespace tag_amcl {
namespace {

class ScanConsistencyTest : public ::testing::Test {
 protected:
  ScanConsistencyTest() : map_(testing::CorridorMap()), field_(map_, 2.0) {
    geometry_.angle_min = -3 * M_PI / 4;
    geometry_.angle_increment = (3 * M_PI / 2) / 180;
    geometry_.beam_count = 181;
    geometry_.range_max = 8.0;
  }
  SelectedBeams Beams(const LaserScan& scan) const {
    BeamSelectionParams p;
    p.max_beams = 181;
    p.keep_max_range = true;
    SelectedBeams beams;
    SelectBeams(scan, p, &beams);
    return beams;
  }
  OccupancyMap map_;
  LikelihoodField field_;
  testing::ScanGeometry geometry_;
  const Pose2 pose_{3.0, 2.0, 0.3};
};

TEST_F(ScanConsistencyTest, TheRightPoseFits) {
  const SelectedBeams beams = Beams(testing::SimulateScan(map_, pose_, geometry_));
  const ScanConsistency c = MeasureScanConsistency(map_, field_, beams, pose_, 0.25);
  EXPECT_GT(c.scored(), 150);
  EXPECT_EQ(c.through, 0);
  EXPECT_GE(c.fitFraction(), 0.98);
  EXPECT_DOUBLE_EQ(c.conflict(), 0.0);
  EXPECT_GE(c.score(), 0.98);
}

TEST_F(ScanConsistencyTest, ClutterEndsBeamsShortAndNeverConflicts) {
  LaserScan scan = testing::SimulateScan(map_, pose_, geometry_);
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    if (k % 3 != 0 && scan.ranges[k] > 1.0f) scan.ranges[k] *= 0.5f;  // two beams in three hit something new
  }
  const ScanConsistency c = MeasureScanConsistency(map_, field_, Beams(scan), pose_, 0.25);
  EXPECT_LT(c.fitFraction(), 0.5);  // the old fit test would call this a kidnap
  EXPECT_GT(c.short_of_map, c.fit);
  EXPECT_EQ(c.through, 0);
  EXPECT_DOUBLE_EQ(c.conflict(), 0.0);
  EXPECT_LT(c.support(), 0.5);
}

TEST_F(ScanConsistencyTest, AWrongPoseSendsBeamsThroughMappedWalls) {
  const SelectedBeams beams = Beams(testing::SimulateScan(map_, pose_, geometry_));
  // (Not Pose2(9, 2, 0.3 + pi): the corridor's mirror twin fits 92 % of the
  // beams with none through a wall, as any laser-only test must accept.)
  for (const Pose2& wrong : {Pose2(3.0, 2.0, 0.3 + 0.6), Pose2(4.5, 1.2, 0.3), Pose2(3.0, 2.0, 0.3 + M_PI / 2)}) {
    const ScanConsistency c = MeasureScanConsistency(map_, field_, beams, wrong, 0.25);
    EXPECT_GT(c.through, 0) << wrong.x << " " << wrong.y << " " << wrong.yaw;
    EXPECT_GT(c.conflict(), 0.25) << wrong.x << " " << wrong.y << " " << wrong.yaw;
    EXPECT_LT(c.score(), 0.6);
  }
}

TEST_F(ScanConsistencyTest, MaxRangeReadingsAreNotScored) {
  LaserScan scan = testing::SimulateScan(map_, pose_, geometry_);
  for (size_t k = 0; k < 60; ++k) scan.ranges[k] = static_cast<float>(geometry_.range_max);
  const SelectedBeams beams = Beams(scan);
  int max_range = 0;
  for (size_t k = 0; k < beams.size(); ++k) max_range += beams.is_max_range[k] ? 1 : 0;
  EXPECT_GE(max_range, 60);
  const ScanConsistency c = MeasureScanConsistency(map_, field_, beams, pose_, 0.25);
  EXPECT_EQ(c.scored(), static_cast<int>(beams.size()) - max_range);
}

TEST_F(ScanConsistencyTest, UnknownCellsLetBeamsThroughAndAPoseInAWallContradictsAll) {
  std::vector<int8_t> cells(static_cast<size_t>(60) * 40, -1);  // all unknown ...
  for (int j = 10; j < 30; ++j)
    for (int i = 10; i < 50; ++i) cells[static_cast<size_t>(j) * 60 + i] = 0;  // ... a free room without walls
  const OccupancyMap open(60, 40, 0.05, Pose2(), cells);
  const LikelihoodField open_field(open, 2.0);
  SelectedBeams beams;
  beams.laser_in_base = Pose2();
  for (int k = 0; k < 8; ++k) {
    beams.range.push_back(5.0f);
    beams.bearing.push_back(0.0f);
    beams.end_x.push_back(5.0f);
    beams.end_y.push_back(0.0f);
    beams.is_max_range.push_back(0);
  }
  const ScanConsistency c = MeasureScanConsistency(open, open_field, beams, Pose2(1.0, 1.0, 0.0), 0.25);
  EXPECT_EQ(c.through, 0);
  EXPECT_EQ(c.short_of_map, 8);
  // Inside the corridor's south wall, facing north: every beam starts in it.
  const SelectedBeams corridor = Beams(testing::SimulateScan(map_, pose_, geometry_));
  const ScanConsistency in_wall = MeasureScanConsistency(map_, field_, corridor, Pose2(3.0, 0.02, 0.3), 0.25);
  EXPECT_GT(in_wall.conflict(), 0.5);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
