// Frames decoded: all of them unless the filter tracks and wants no seed.
#include <gtest/gtest.h>

#include "tag_amcl/tags/detection_schedule.h"

namespace tag_amcl {
namespace {

int Decoded(DetectionSchedule* schedule, double from, double seconds, double fps = 30.0) {
  int n = 0;
  for (int k = 0; k < static_cast<int>(seconds * fps); ++k) n += schedule->decode(from + k / fps);
  return n;
}

TEST(DetectionSchedule, EveryFrameUntilTheFilterIsKnownToTrack) {
  DetectionSchedule schedule(2.0);
  EXPECT_EQ(Decoded(&schedule, 0.0, 1.0), 30);  // no status yet
  schedule.setFilterState(true, true);         // UNINITIALIZED, KIDNAPPED, a reseed asked for ...
  EXPECT_EQ(Decoded(&schedule, 1.0, 1.0), 30);
}

TEST(DetectionSchedule, TheTrackingRateWhileTracking) {
  DetectionSchedule schedule(2.0);
  schedule.setFilterState(true, false);
  EXPECT_EQ(Decoded(&schedule, 10.0, 5.0), 10);
  // Back to every frame the moment the filter wants a seed, or falls silent.
  schedule.setFilterState(true, true);
  EXPECT_EQ(Decoded(&schedule, 15.0, 1.0), 30);
  // Tracking again: the next frame half a second after the last one decoded.
  schedule.setFilterState(true, false);
  const int tracking = Decoded(&schedule, 16.0, 2.0);
  EXPECT_GE(tracking, 3);
  EXPECT_LE(tracking, 4);
  schedule.setFilterState(false, false);
  EXPECT_EQ(Decoded(&schedule, 18.0, 1.0), 30);
}

TEST(DetectionSchedule, TimeGoingBackStartsAfresh) {
  DetectionSchedule schedule(2.0);
  schedule.setFilterState(true, false);
  EXPECT_TRUE(schedule.decode(100.0));
  EXPECT_FALSE(schedule.decode(100.1));
  EXPECT_TRUE(schedule.decode(5.0));  // a bag played again
  EXPECT_FALSE(schedule.decode(5.2));
  EXPECT_TRUE(schedule.decode(5.5));
}

TEST(DetectionSchedule, ANonPositiveRateDecodesEveryFrame) {
  DetectionSchedule schedule(0.0);
  schedule.setFilterState(true, false);
  EXPECT_EQ(Decoded(&schedule, 0.0, 1.0), 30);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
