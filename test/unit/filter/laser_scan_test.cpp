// Tests include/tag_amcl/filter/laser_scan.h (SelectBeams).
#include "tag_amcl/filter/laser_scan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace tag_amcl {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

class SelectBeamsTest : public ::testing::Test {
 protected:
  SelectBeamsTest() {
    scan_.angle_min = -0.3;
    scan_.angle_increment = 0.1;
    scan_.range_min = 0.1;
    scan_.range_max = 10.0;
  }
  int select() { return SelectBeams(scan_, params_, &beams_); }
  // Index in scan_.ranges of selected beam m, recovered from its bearing.
  int sourceIndex(size_t m) const {
    return static_cast<int>(std::lround((beams_.bearing[m] - scan_.angle_min - scan_.laser_in_base.yaw) /
                                        scan_.angle_increment));
  }
  // The selected beams are exactly `ranges`, in order.
  void expectRanges(const std::vector<float>& ranges) const {
    ASSERT_EQ(beams_.size(), ranges.size());
    for (size_t m = 0; m < ranges.size(); ++m) EXPECT_FLOAT_EQ(beams_.range[m], ranges[m]) << "beam " << m;
  }
  LaserScan scan_;
  BeamSelectionParams params_;
  SelectedBeams beams_;
};

TEST_F(SelectBeamsTest, AllNaNGivesNoBeams) {
  scan_.ranges.assign(50, kNaN);
  EXPECT_EQ(select(), 0);
  EXPECT_EQ(beams_.size(), 0u);
}

TEST_F(SelectBeamsTest, EmptyScan) {
  EXPECT_EQ(select(), 0);
  EXPECT_EQ(beams_.size(), 0u);
}

TEST_F(SelectBeamsTest, OneValidBeam) {
  scan_.ranges = {kNaN, kNaN, 2.0f, kNaN, kInf};
  EXPECT_EQ(select(), 1);
  ASSERT_EQ(beams_.size(), 1u);
  EXPECT_FLOAT_EQ(beams_.range[0], 2.0f);
  EXPECT_NEAR(beams_.bearing[0], -0.1, 1e-6);
  EXPECT_NEAR(beams_.end_x[0], 2.0 * std::cos(-0.1), 1e-6);
  EXPECT_NEAR(beams_.end_y[0], 2.0 * std::sin(-0.1), 1e-6);
  EXPECT_EQ(beams_.is_max_range[0], 0);
}

TEST_F(SelectBeamsTest, InvalidReadingsAreDroppedBeforeDecimation) {
  // Valid readings at indices 1, 3, 4, 7, 9 only.
  scan_.ranges = {kNaN, 1.0f, -1.0f, 2.0f, 3.0f, 0.05f, 11.0f, 4.0f, -kInf, 5.0f};
  params_.max_beams = 3;
  EXPECT_EQ(select(), 5);
  // Evenly over the 5 valid ones, both ends included: valid positions 0, 2, 4.
  ASSERT_NO_FATAL_FAILURE(expectRanges({1.0f, 3.0f, 5.0f}));
  EXPECT_EQ(sourceIndex(0), 1);
  EXPECT_EQ(sourceIndex(1), 4);
  EXPECT_EQ(sourceIndex(2), 9);
}

TEST_F(SelectBeamsTest, ManyInvalidStillYieldMaxBeams) {
  // 360 readings, only every 10th valid: 36 valid; 30 beams asked.
  scan_.ranges.assign(360, kNaN);
  for (int k = 0; k < 360; k += 10) scan_.ranges[k] = 3.0f;
  scan_.angle_increment = 2 * M_PI / 360;
  params_.max_beams = 30;
  EXPECT_EQ(select(), 36);
  EXPECT_EQ(beams_.size(), 30u);
  for (size_t m = 0; m < beams_.size(); ++m) EXPECT_FLOAT_EQ(beams_.range[m], 3.0f);
}

TEST_F(SelectBeamsTest, DropsNegativeTooShortTooLongAndNonFinite) {
  scan_.ranges = {-0.5f, 0.0f, 0.09f, 0.1f, 9.99f, 10.01f, kInf, -kInf, kNaN};
  params_.max_beams = 100;
  EXPECT_EQ(select(), 2);
  ASSERT_NO_FATAL_FAILURE(expectRanges({0.1f, 9.99f}));  // range_min itself is valid
}

TEST_F(SelectBeamsTest, MaxBeamsAboveValidCountKeepsAllInOrder) {
  scan_.ranges = {1.0f, 2.0f, kNaN, 4.0f};
  params_.max_beams = 30;
  EXPECT_EQ(select(), 3);
  ASSERT_NO_FATAL_FAILURE(expectRanges({1.0f, 2.0f, 4.0f}));
  EXPECT_EQ(sourceIndex(2), 3);
}

TEST_F(SelectBeamsTest, OneBeamTakesTheMiddleValidReading) {
  scan_.ranges = {1.0f, 2.0f, 3.0f, 4.0f, 5.0f};
  params_.max_beams = 1;
  EXPECT_EQ(select(), 5);
  ASSERT_NO_FATAL_FAILURE(expectRanges({3.0f}));
}

TEST_F(SelectBeamsTest, ReadingsAtRangeMaxOnlyWithKeepMaxRange) {
  scan_.ranges = {1.0f, 10.0f, 2.0f};
  EXPECT_EQ(select(), 2);
  ASSERT_EQ(beams_.size(), 2u);
  EXPECT_FLOAT_EQ(beams_.range[1], 2.0f);

  params_.keep_max_range = true;
  EXPECT_EQ(select(), 3);
  ASSERT_EQ(beams_.size(), 3u);
  EXPECT_FLOAT_EQ(beams_.range[1], 10.0f);
  EXPECT_EQ(beams_.is_max_range[0], 0);
  EXPECT_EQ(beams_.is_max_range[1], 1);
  EXPECT_EQ(beams_.is_max_range[2], 0);
}

TEST_F(SelectBeamsTest, ParameterLimitsOnlyNarrowTheSensorLimits) {
  scan_.ranges = {0.2f, 0.6f, 4.0f, 5.0f, 6.0f};
  params_.min_range = 0.5;
  params_.max_range = 5.0;
  params_.keep_max_range = true;
  EXPECT_EQ(select(), 3);
  ASSERT_EQ(beams_.size(), 3u);
  EXPECT_DOUBLE_EQ(beams_.range_max, 5.0);
  EXPECT_FLOAT_EQ(beams_.range[0], 0.6f);
  EXPECT_FLOAT_EQ(beams_.range[2], 5.0f);
  EXPECT_EQ(beams_.is_max_range[2], 1);  // at the narrowed maximum: no return

  // Wider limits than the sensor's are ignored.
  params_.min_range = 0.01;
  params_.max_range = 50.0;
  scan_.ranges = {0.05f, 20.0f, 3.0f};
  EXPECT_EQ(select(), 1);
  EXPECT_DOUBLE_EQ(beams_.range_max, 10.0);
}

TEST_F(SelectBeamsTest, NonPositiveLimitsOrBeamCountGiveNothing) {
  scan_.ranges = {1.0f, 2.0f};
  params_.max_beams = 0;
  EXPECT_EQ(select(), 0);
  EXPECT_EQ(beams_.size(), 0u);
  params_.max_beams = 30;
  scan_.range_max = 0.0;
  EXPECT_EQ(select(), 0);
  EXPECT_EQ(beams_.size(), 0u);
}

TEST_F(SelectBeamsTest, LaserMountYawAndOffsetAreApplied) {
  // Laser 0.2 m ahead, 0.1 m right of the base, looking left (+90 deg).
  scan_.laser_in_base = Pose2(0.2, -0.1, M_PI / 2);
  scan_.angle_min = 0.0;
  scan_.angle_increment = M_PI / 2;
  scan_.ranges = {1.0f, 2.0f};
  ASSERT_EQ(select(), 2);
  // Beam 0 along the laser's x = base +y.
  EXPECT_NEAR(beams_.end_x[0], 0.2, 1e-6);
  EXPECT_NEAR(beams_.end_y[0], 0.9, 1e-6);
  EXPECT_NEAR(beams_.bearing[0], M_PI / 2, 1e-6);
  // Beam 1 along the laser's y = base -x.
  EXPECT_NEAR(beams_.end_x[1], -1.8, 1e-6);
  EXPECT_NEAR(beams_.end_y[1], -0.1, 1e-6);
  EXPECT_NEAR(std::fabs(beams_.bearing[1]), M_PI, 1e-6);
  EXPECT_DOUBLE_EQ(beams_.laser_in_base.x, 0.2);
  EXPECT_DOUBLE_EQ(beams_.laser_in_base.yaw, M_PI / 2);
}

TEST_F(SelectBeamsTest, BearingsAreWrappedIntoMinusPiPi) {
  scan_.laser_in_base = Pose2(0, 0, 3.0);
  scan_.angle_min = 0.5;
  scan_.ranges = {1.0f};
  ASSERT_EQ(select(), 1);
  EXPECT_NEAR(beams_.bearing[0], 3.5 - 2 * M_PI, 1e-6);
}

TEST_F(SelectBeamsTest, NegativeAngleIncrement) {
  // A scan that sweeps clockwise (as the ROS shell produces for an
  // upside-down laser).
  scan_.angle_min = 1.0;
  scan_.angle_increment = -0.5;
  scan_.ranges = {1.0f, 1.0f, 1.0f};
  ASSERT_EQ(select(), 3);
  EXPECT_NEAR(beams_.bearing[0], 1.0, 1e-6);
  EXPECT_NEAR(beams_.bearing[1], 0.5, 1e-6);
  EXPECT_NEAR(beams_.bearing[2], 0.0, 1e-6);
  EXPECT_NEAR(beams_.end_x[1], std::cos(0.5), 1e-6);
  EXPECT_NEAR(beams_.end_y[1], std::sin(0.5), 1e-6);
}

TEST_F(SelectBeamsTest, RepeatedCallsReplaceThePreviousSelection) {
  scan_.ranges.assign(20, 2.0f);
  ASSERT_EQ(select(), 20);
  EXPECT_EQ(beams_.size(), 20u);
  scan_.ranges = {kNaN, 3.0f};
  ASSERT_EQ(select(), 1);
  ASSERT_EQ(beams_.size(), 1u);
  EXPECT_EQ(beams_.end_x.size(), 1u);
  EXPECT_EQ(beams_.is_max_range.size(), 1u);
  EXPECT_FLOAT_EQ(beams_.range[0], 3.0f);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
