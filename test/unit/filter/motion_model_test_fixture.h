#pragma once
// What the differential and omnidirectional motion-model tests share: the
// model's noise parameters by their alphas, a fixture moving particles with
// a noise-free model (its legacy or corrected variant by the test's
// parameter), the statistics of many particles moved once, and the check
// that their spread grows with the alphas.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>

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

// Statistics of `n` particles from `start` moved once by a Model(p, corrected)
// for odom_before -> odom_now, with Rng(seed).
template <class Model>
SampleStats MoveSamples(const MotionModelParams& p, bool corrected, const Pose2& start, const Pose2& odom_before,
                        const Pose2& odom_now, uint64_t seed, size_t n) {
  Model model(p, corrected);
  Rng rng(seed);
  ParticleSet set = ParticlesAt(start, n);
  model.apply(odom_before, odom_now, &set, &rng);
  return ComputeSampleStats(set);
}

// The spreads (xy and yaw) of move_with_alphas(a) (all alphas a) grow by more
// than half with each larger a of 0.005, 0.02, 0.08, 0.3.
inline void ExpectSpreadGrowsWithAlpha(const std::function<SampleStats(double)>& move_with_alphas) {
  double last_xy = 0.0, last_yaw = 0.0;
  for (double a : {0.005, 0.02, 0.08, 0.3}) {
    const SampleStats s = move_with_alphas(a);
    const double xy = std::hypot(s.sd_x, s.sd_y);
    EXPECT_GT(xy, last_xy * 1.5) << "alpha " << a;
    EXPECT_GT(s.sd_yaw, last_yaw * 1.5) << "alpha " << a;
    last_xy = xy;
    last_yaw = s.sd_yaw;
  }
}

}  // namespace testing
}  // namespace tag_amcl
