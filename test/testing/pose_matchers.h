#pragma once
// Pose comparisons for gtest: translation by Euclidean distance, yaw by the
// wrapped difference (so -pi and pi compare equal).
//
//   EXPECT_TRUE(PoseNear(actual, expected, 1e-9));
//   EXPECT_POSE_NEAR(actual, expected, 0.05, 0.02);

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

namespace testing {

inline std::string ToString(const Pose2& p) {
  std::ostringstream os;
  os << std::setprecision(10) << "(x " << p.x << ", y " << p.y << ", yaw " << p.yaw << ")";
  return os.str();
}

// Passes when |actual.xy - expected.xy| <= xy_tolerance (Euclidean) and
// |AngleDiff(actual.yaw, expected.yaw)| <= yaw_tolerance.
inline ::testing::AssertionResult PoseNear(const Pose2& actual, const Pose2& expected,
                                           double xy_tolerance, double yaw_tolerance) {
  const double d = std::hypot(actual.x - expected.x, actual.y - expected.y);
  const double dyaw = std::fabs(AngleDiff(actual.yaw, expected.yaw));
  if (actual.isFinite() && d <= xy_tolerance && dyaw <= yaw_tolerance) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << ToString(actual) << " is not near " << ToString(expected) << ": distance " << d
         << " (tolerance " << xy_tolerance << "), yaw difference " << dyaw << " (tolerance "
         << yaw_tolerance << ")";
}

inline ::testing::AssertionResult PoseNear(const Pose2& actual, const Pose2& expected,
                                           double tolerance) {
  return PoseNear(actual, expected, tolerance, tolerance);
}

}  // namespace testing
}  // namespace tag_amcl

#define EXPECT_POSE_NEAR(actual, expected, xy_tol, yaw_tol) \
  EXPECT_TRUE(::tag_amcl::testing::PoseNear((actual), (expected), (xy_tol), (yaw_tol)))
#define ASSERT_POSE_NEAR(actual, expected, xy_tol, yaw_tol) \
  ASSERT_TRUE(::tag_amcl::testing::PoseNear((actual), (expected), (xy_tol), (yaw_tol)))
