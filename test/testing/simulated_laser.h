#pragma once
// The simulator's laser (tag_amcl/sim/laser_simulator.h) as the localizer
// and the feature extractors take its scans: ranges with the laser's layout
// and its mount in base_link.

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/sim/laser_simulator.h"

namespace tag_amcl {
namespace testing {

// One scan of `laser` with base_link at `base_in_map` (noise from rng;
// nullptr: exact), stamp 0.
inline LaserScan LaserScanFrom(const LaserSimulator& laser, const Pose2& base_in_map, Rng* rng) {
  LaserScan scan;
  laser.scan(base_in_map, rng, &scan.ranges);
  scan.angle_min = laser.params().angle_min;
  scan.angle_increment = laser.params().angle_increment;
  scan.range_min = laser.params().range_min;
  scan.range_max = laser.params().range_max;
  scan.laser_in_base = laser.laserInBase();
  return scan;
}

}  // namespace testing
}  // namespace tag_amcl
