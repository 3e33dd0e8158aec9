#pragma once
// What localizer_test.cpp and localizer_seed_test.cpp share: a fixture with
// a Localizer's parameters in the 6 m x 4 m room (testing/worlds.h) and
// exact full-circle scans of it (testing/scan_simulator.h).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/filter/localizer.h"
#include "testing/scan_simulator.h"
#include "testing/validation_cases.h"
#include "testing/worlds.h"

namespace tag_amcl {
namespace testing {

class RoomLocalizerTest : public ::testing::Test {
 protected:
  RoomLocalizerTest() : map_(std::make_shared<const OccupancyMap>(RoomMap())) {
    params_.filter.min_particles = 100;
    params_.filter.max_particles = 500;
    params_.motion.type = MotionModelType::kDiffCorrected;
    params_.motion.alpha1 = params_.motion.alpha2 = params_.motion.alpha3 = params_.motion.alpha4 = 0.01;
    params_.laser.beams.max_beams = 30;
    params_.update_min_d = 0.2;
    params_.update_min_a = 0.5;
    params_.resample_interval = 2;
    params_.random_seed = 1;
    geometry_.angle_min = -M_PI;
    geometry_.angle_increment = 2 * M_PI / 90;
    geometry_.beam_count = 90;
  }
  LaserScan scanAt(const Pose2& base_in_map) const { return SimulateScan(*map_, base_in_map, geometry_); }

  std::shared_ptr<const OccupancyMap> map_;
  LocalizerParams params_;
  ScanGeometry geometry_;
  // Robot in the map; odometry equals the map pose unless a test says otherwise.
  const Pose2 truth_{1.0, 2.5, 0.2};
};

}  // namespace testing
}  // namespace tag_amcl
