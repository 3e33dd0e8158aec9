// map -> odom stamps: the scan's own and post-dated, never one sent before.
#include <gtest/gtest.h>

#include "tag_amcl/ros/map_to_odom_stamps.h"

namespace tag_amcl {
namespace {

ros::Time At(double s) { return ros::Time(s); }

TEST(MapToOdomStamps, TheScansStampAndPostDatedJustShortOfTheTolerance) {
  MapToOdomStamps stamps(0.1);
  const std::vector<ros::Time> sent = stamps.next(At(10.0));
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0], At(10.0));
  EXPECT_NEAR((sent[1] - At(10.0)).toSec(), 0.1, 2e-6);
  EXPECT_LT(sent[1], At(10.1));
}

TEST(MapToOdomStamps, ALaserWhosePeriodIsTheToleranceKeepsItsOwnStamps) {
  MapToOdomStamps stamps(0.1);
  for (int k = 0; k < 50; ++k) {
    const ros::Time scan = At(100.0) + ros::Duration(0.1 * k);
    const std::vector<ros::Time> sent = stamps.next(scan);
    ASSERT_EQ(sent.size(), 2u) << k;
    EXPECT_EQ(sent[0], scan) << k;
  }
}

TEST(MapToOdomStamps, AStampSentBeforeIsNotSentAgain) {
  MapToOdomStamps stamps(0.1);
  stamps.next(At(5.0));
  // A second laser's scan at the same stamp: nothing left to send.
  EXPECT_TRUE(stamps.next(At(5.0)).empty());
  // After a time jump back the same stamps are new.
  stamps.clear();
  EXPECT_EQ(stamps.next(At(5.0)).size(), 2u);
}

TEST(MapToOdomStamps, NoToleranceSendsTheScansStampOnly) {
  MapToOdomStamps stamps(0.0);
  const std::vector<ros::Time> sent = stamps.next(At(7.0));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0], At(7.0));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
