#include "tag_amcl/tags/dual_tag_solver.h"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tag_amcl/common/random.h"
#include "testing/pose_matchers.h"
#include "unit/tags/tag_test_helpers.h"

namespace tag_amcl {
namespace {

using testing::MapTag;
using testing::Observe;

TagObservation At(int id, double x, double y) {
  TagObservation o;
  o.id = id;
  o.position_in_base = {x, y};
  return o;
}

// Paper geometry (Fig. 4) worked by hand. T2 = (0.7, 4), T3 = (1.3, 4) on the
// front of a station facing -y; the robot R = (1, 1) facing +y (yaw 90 deg).
// In base_link (x forward = map +y, y left = map -x):
//   T2: map offset (0.7 - 1, 4 - 1) = (-0.3, 3) -> base (3, 0.3)
//   T3: map offset (0.3, 3)                     -> base (3, -0.3)
// Observed baseline T2,m -> T3,m = (0, -0.6), map baseline T2 -> T3 = (0.6, 0):
//   cross = 0 * 0 - (-0.6) * 0.6 = 0.36, dot = 0, alpha = atan2(0.36, 0) = +90 deg.
// Translation (eq. 12, anchored at the midpoint): mid_map (1, 4) minus
// R(90 deg) mid_base (3, 0) = (0, 3), so R = (1, 1), yaw 90 deg.
TEST(DualTagSolverTest, PaperGeometryByHand) {
  const TagMapEntry t2 = MapTag(2, 0.7, 4.0, -M_PI / 2), t3 = MapTag(3, 1.3, 4.0, -M_PI / 2);
  const TagPoseSolution s = SolveDualTag(At(2, 3.0, 0.3), t2, At(3, 3.0, -0.3), t3);
  ASSERT_TRUE(s.ok) << s.why_not;
  EXPECT_POSE_NEAR(s.base_in_map, Pose2(1.0, 1.0, M_PI / 2), 1e-12, 1e-12);
  // Covariance by hand: both tags at range r = sqrt(3^2 + 0.3^2) = 3.01496 m
  // seen head-on, so the default noise model gives sigma = 0.00005 + 0.0019 r^2
  // = 0.017321 m. Only the components perpendicular to the 0.6 m baseline
  // turn it: var(yaw) = 2 sigma^2 / 0.6^2.
  const double sigma = 0.00005 + 0.0019 * (3.0 * 3.0 + 0.3 * 0.3);
  EXPECT_NEAR(s.covariance(2, 2), 2 * sigma * sigma / 0.36, 1e-9);
}

// The same tags seen by the robot turned the other way, R = (1, 1) yaw -90 deg:
// T2 at base (-3, -0.3), T3 at (-3, 0.3); observed baseline (0, 0.6), cross =
// -0.36, dot = 0. Eq. 10's acos(dot / |..||..|) = acos(0) = 90 deg for both
// robots; atan2 gives -90 deg here.
TEST(DualTagSolverTest, SignOfTheAngle) {
  const TagMapEntry t2 = MapTag(2, 0.7, 4.0), t3 = MapTag(3, 1.3, 4.0);
  const TagPoseSolution s = SolveDualTag(At(2, -3.0, -0.3), t2, At(3, -3.0, 0.3), t3);
  ASSERT_TRUE(s.ok) << s.why_not;
  EXPECT_POSE_NEAR(s.base_in_map, Pose2(1.0, 1.0, -M_PI / 2), 1e-12, 1e-12);
}

TEST(DualTagSolverTest, ExactOnNoiseFreeInput) {
  for (uint64_t seed = 0; seed < 500; ++seed) {
    Rng rng(seed);
    const Pose2 truth(rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-M_PI, M_PI));
    // Two tags somewhere within 6 m of the robot, at least 0.3 m apart.
    const TagMapEntry a = MapTag(0, truth.x + rng.uniform(-4, 4), truth.y + rng.uniform(-4, 4));
    TagMapEntry b;
    do {
      b = MapTag(1, truth.x + rng.uniform(-4, 4), truth.y + rng.uniform(-4, 4));
    } while (std::hypot(b.x - a.x, b.y - a.y) < 0.3);
    const TagPoseSolution s = SolveDualTag(Observe(a, truth), a, Observe(b, truth), b);
    ASSERT_TRUE(s.ok) << "seed " << seed << ": " << s.why_not;
    EXPECT_POSE_NEAR(s.base_in_map, truth, 1e-9, 1e-9) << "seed " << seed;
    EXPECT_TRUE(s.covariance.allFinite());
    EXPECT_GT(s.covariance.determinant(), 0.0);
  }
}

TEST(DualTagSolverTest, RefusesDegenerateInput) {
  const TagMapEntry a = MapTag(0, 0.0, 0.0), b = MapTag(1, 0.6, 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TagPoseSolution s = SolveDualTag(At(0, 2, 0.3), a, At(1, 2, 0.3), b);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not,
            "tags 0 and 1 are coincident (their observed positions are less than 1e-9 m apart): "
            "the rotation is undetermined");
  s = SolveDualTag(At(0, 2, 0.3), a, At(1, 2, -0.3), MapTag(1, 0.0, 0.0));
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not,
            "tags 0 and 1 are coincident (their map positions are less than 1e-9 m apart): "
            "the rotation is undetermined");
  s = SolveDualTag(At(0, 2, 0.05), a, At(1, 2, -0.05), MapTag(1, 0.1, 0.0));
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not, "tags 0 and 1: map baseline 0.1 m is shorter than min_baseline (0.2 m)");
  s = SolveDualTag(At(0, nan, 0.3), a, At(1, 2, -0.3), b);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not, "tag 0: measured position is not finite");
  s = SolveDualTag(At(0, 2, 0.3), a, At(0, 2, -0.3), a);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not, "tags 0 and 0: the same tag twice, two different tags are needed");
  s = SolveDualTag(At(0, 9, 0.3), a, At(1, 9, -0.3), b);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not, "tag 0 at range 9.005 m is beyond max_range (8 m)");
}

// A map entry 1 m off (tag moved along the face, or a wrong id): the observed
// baseline 0.6 m disagrees with the map's 1.6 m, so the pair is refused.
TEST(DualTagSolverTest, WrongMapEntryIsRejectedByGating) {
  const Pose2 truth(1.0, 1.0, M_PI / 2);
  const TagMapEntry a = MapTag(2, 0.7, 4.0), b = MapTag(3, 1.3, 4.0);
  TagMapEntry wrong = b;
  wrong.x += 1.0;
  const TagPoseSolution s = SolveDualTag(Observe(a, truth), a, Observe(b, truth), wrong);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.why_not,
            "tags 2 and 3: observed baseline 0.6 m differs from the map baseline 1.6 m by more "
            "than 0.1 m (wrong id, moved tag or misdetection)");
  // Moved 1 m perpendicular to the face: baseline sqrt(0.36 + 1) = 1.166 m.
  wrong = b;
  wrong.y += 1.0;
  EXPECT_FALSE(SolveDualTag(Observe(a, truth), a, Observe(b, truth), wrong).ok);
}

TEST(DualTagSolverTest, CovarianceGrowsWithRange) {
  const TagMapEntry a = MapTag(0, -0.3, 0.0), b = MapTag(1, 0.3, 0.0);
  double previous_xy = 0.0, previous_yaw = 0.0;
  for (double range : {1.0, 2.0, 3.0, 5.0}) {
    const Pose2 truth(0.0, -range, M_PI / 2);
    const TagPoseSolution s = SolveDualTag(Observe(a, truth), a, Observe(b, truth), b);
    ASSERT_TRUE(s.ok) << s.why_not;
    const double xy = s.covariance(0, 0) + s.covariance(1, 1);
    EXPECT_GT(xy, previous_xy) << "range " << range;
    EXPECT_GT(s.covariance(2, 2), previous_yaw) << "range " << range;
    previous_xy = xy;
    previous_yaw = s.covariance(2, 2);
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
