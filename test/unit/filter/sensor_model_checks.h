#pragma once
// Checks shared by the sensor-model tests (beam, likelihood field and its
// probabilistic variant): a one-beam scan from a laser mounted off the base,
// and that the true pose scores above displaced ones.

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/filter/particle_set.h"
#include "tag_amcl/filter/sensor_model.h"

namespace tag_amcl {
namespace testing {

// A scan of one reading `range` straight ahead of a laser at `laser_in_base`
// (range_min 0.1 m, range_max 10 m).
inline LaserScan OneBeamScan(float range, const Pose2& laser_in_base) {
  LaserScan scan;
  scan.ranges = {range};
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.laser_in_base = laser_in_base;
  return scan;
}

// Scores one particle at each of `poses` (poses[0] the truth, the others
// displaced from it): every displaced pose must score below the truth.
inline void ExpectTruePoseScoresHighest(SensorModel* model, const SelectedBeams& beams,
                                        const std::vector<Pose2>& poses) {
  ParticleSet set(poses.size());
  set.resize(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) set.setPose(i, poses[i]);
  std::vector<double> ll(poses.size());
  model->computeLogLikelihood(beams, set, ll.data());
  for (size_t i = 1; i < poses.size(); ++i) EXPECT_GT(ll[0], ll[i]) << "displaced pose " << i;
}

}  // namespace testing
}  // namespace tag_amcl
