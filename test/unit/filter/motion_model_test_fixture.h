#pragma once
// What the differential and omnidirectional motion-model tests share: the
// model's noise parameters by their alphas, and a fixture moving particles
// with a noise-free model, its legacy or corrected variant by the test's
// parameter.

#include <gtest/gtest.h>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/motion_model.h"
#include "tag_amcl/filter/particle_set.h"
#include "testing/particle_stats.h"

namespace tag_amcl {
namespace testing {

inline MotionModelParams Alphas(double a1, double a2, double a3, double a4, double a5 = 0.0) {
  MotionModelParams p;
  p.alpha1 = a1;
  p.alpha2 = a2;
  p.alpha3 = a3;
  p.alpha4 = a4;
  p.alpha5 = a5;
  return p;
}

// Both variants (GetParam(): corrected) must move particles exactly by the
// odometry when noise is zero.
template <class Model>
class ZeroNoiseMotionTest : public ::testing::TestWithParam<bool> {
 protected:
  using UUT = Model;
  ZeroNoiseMotionTest() : model_(Alphas(0, 0, 0, 0, 0), GetParam()) {}
  // Moves one particle at `start` by odom_before -> odom_now.
  Pose2 move(const Pose2& start, const Pose2& odom_before, const Pose2& odom_now) {
    ParticleSet set = ParticlesAt(start, 1);
    model_.apply(odom_before, odom_now, &set, &rng_);
    return set.pose(0);
  }
  UUT model_;
  Rng rng_{1};
};

}  // namespace testing
}  // namespace tag_amcl
