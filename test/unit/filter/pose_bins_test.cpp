// Tests include/tag_amcl/filter/pose_bins.h.
#include "tag_amcl/filter/pose_bins.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

namespace tag_amcl {
namespace {

class PoseBinsTest : public ::testing::Test {
 protected:
  using UUT = PoseBins;
  PoseBinsTest() { bins_.reset(100); }
  UUT bins_;  // 0.5 m, 10 deg
};

TEST_F(PoseBinsTest, StartsEmpty) {
  EXPECT_EQ(bins_.count(), 0);
  EXPECT_EQ(bins_.find(0, 0, 18), PoseBins::kNone);
  EXPECT_EQ(bins_.yawBinCount(), 36);
}

TEST_F(PoseBinsTest, InsertFindCount) {
  // (0.1, 0.1, 0.05): bin (0, 0, floor((0.05 + pi) / 10 deg) = 18).
  EXPECT_EQ(bins_.insert(0.1, 0.1, 0.05), 0);
  EXPECT_EQ(bins_.insert(0.4, 0.3, 0.1), 0);  // same bin
  EXPECT_EQ(bins_.count(), 1);
  EXPECT_EQ(bins_.insert(0.6, 0.1, 0.05), 1);  // next x bin
  EXPECT_EQ(bins_.insert(0.1, 0.1, 0.3), 2);   // next yaw bin (19)
  EXPECT_EQ(bins_.count(), 3);
  EXPECT_EQ(bins_.find(0, 0, 18), 0);
  EXPECT_EQ(bins_.find(1, 0, 18), 1);
  EXPECT_EQ(bins_.find(0, 0, 19), 2);
  EXPECT_EQ(bins_.find(0, 1, 18), PoseBins::kNone);
  EXPECT_EQ(bins_.find(0, 0, 17), PoseBins::kNone);
}

TEST_F(PoseBinsTest, NegativeCoordinatesUseFloor) {
  const int idx = bins_.insert(-0.1, -0.6, -3.1);
  int bx, by, byaw;
  bins_.coordinates(idx, &bx, &by, &byaw);
  EXPECT_EQ(bx, -1);
  EXPECT_EQ(by, -2);
  EXPECT_EQ(byaw, 0);
  EXPECT_EQ(bins_.find(-1, -2, 0), idx);
  EXPECT_EQ(bins_.find(0, 0, 0), PoseBins::kNone);
  // -0.1 and +0.1 are in different bins.
  EXPECT_NE(bins_.insert(0.1, -0.6, -3.1), idx);
}

TEST_F(PoseBinsTest, CoordinatesRoundTrip) {
  const int coords[][3] = {{0, 0, 0}, {-1, 5, 35}, {123, -456, 17}, {-8000, -8000, 1}, {4000000, -4000000, 20}};
  for (const auto& c : coords) {
    const double x = (c[0] + 0.5) * 0.5, y = (c[1] + 0.5) * 0.5, yaw = -M_PI + (c[2] + 0.5) * (10 * M_PI / 180);
    const int idx = bins_.insert(x, y, yaw);
    int bx, by, byaw;
    bins_.coordinates(idx, &bx, &by, &byaw);
    EXPECT_EQ(bx, c[0]);
    EXPECT_EQ(by, c[1]);
    EXPECT_EQ(byaw, c[2]);
    EXPECT_EQ(bins_.find(c[0], c[1], c[2]), idx);
  }
}

TEST_F(PoseBinsTest, YawAtTheSeam) {
  int bx, by, byaw;
  bins_.coordinates(bins_.insert(0, 0, M_PI - 1e-9), &bx, &by, &byaw);
  EXPECT_EQ(byaw, 35);
  bins_.coordinates(bins_.insert(0, 0, -M_PI), &bx, &by, &byaw);
  EXPECT_EQ(byaw, 0);
  bins_.coordinates(bins_.insert(0, 0, M_PI), &bx, &by, &byaw);  // == -pi
  EXPECT_EQ(byaw, 0);
  bins_.coordinates(bins_.insert(0, 0, 2 * M_PI + 0.05), &bx, &by, &byaw);  // wrapped first
  EXPECT_EQ(byaw, 18);
  // Never a 37th bin, whatever the rounding.
  bins_.coordinates(bins_.insert(0, 0, std::nextafter(-M_PI, -4.0)), &bx, &by, &byaw);
  EXPECT_GE(byaw, 0);
  EXPECT_LT(byaw, 36);
}

TEST_F(PoseBinsTest, ResetEmpties) {
  bins_.insert(0, 0, 0);
  bins_.insert(5, 5, 1);
  bins_.reset(100);
  EXPECT_EQ(bins_.count(), 0);
  EXPECT_EQ(bins_.find(10, 10, 20), PoseBins::kNone);
  int bx, by, byaw;
  const int idx = bins_.insert(5, 5, 1);
  EXPECT_EQ(idx, 0);
  bins_.coordinates(idx, &bx, &by, &byaw);
  EXPECT_EQ(bins_.find(bx, by, byaw), 0);
  EXPECT_EQ(bins_.count(), 1);
}

TEST_F(PoseBinsTest, ManyResetsWithCollidingKeysStayConsistent) {
  // Reset clears slot by slot: probe chains must not leave stale keys.
  for (int round = 0; round < 20; ++round) {
    bins_.reset(100);
    for (int k = 0; k < 90; ++k) bins_.insert(0.5 * ((k * 7 + round) % 23), 0.5 * (k % 5), 0.0);
    const int n = bins_.count();
    for (int idx = 0; idx < n; ++idx) {
      int bx, by, byaw;
      bins_.coordinates(idx, &bx, &by, &byaw);
      ASSERT_EQ(bins_.find(bx, by, byaw), idx) << "round " << round;
    }
  }
}

TEST(PoseBins, GrowsBeyondTheResetCapacity) {
  PoseBins bins;
  bins.reset(4);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(bins.insert(0.5 * k + 0.1, 0.1, 0.05), k);
  EXPECT_EQ(bins.count(), 1000);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(bins.find(k, 0, 18), k) << "bin " << k;
  // Existing bins keep their index after growth.
  EXPECT_EQ(bins.insert(0.1, 0.1, 0.05), 0);
  EXPECT_EQ(bins.count(), 1000);
}

TEST(PoseBins, CustomBinSize) {
  BinSize size;
  size.xy = 0.25;
  size.yaw = 0.5;
  PoseBins bins(size);
  bins.reset(10);
  EXPECT_EQ(bins.yawBinCount(), 13);  // ceil(2 pi / 0.5)
  int bx, by, byaw;
  bins.coordinates(bins.insert(0.3, -0.3, M_PI - 0.01), &bx, &by, &byaw);
  EXPECT_EQ(bx, 1);
  EXPECT_EQ(by, -2);
  EXPECT_EQ(byaw, 12);  // the last, narrower bin
  EXPECT_DOUBLE_EQ(bins.binSize().xy, 0.25);
}

TEST(PoseBins, FindBeforeResetIsNone) {
  const PoseBins bins;
  EXPECT_EQ(bins.find(0, 0, 0), PoseBins::kNone);
}

// A default-constructed PoseBins answers find() (it checks for the empty
// table) but insert() indexes table_keys_[0] of an empty vector.
TEST(PoseBinsDeathTest, InsertBeforeResetDoesNotCrash) {
  EXPECT_EXIT(
      {
        PoseBins bins;
        const int idx = bins.insert(0.1, 0.1, 0.0);
        std::exit(idx == 0 && bins.count() == 1 ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
