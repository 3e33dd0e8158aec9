#include "tag_amcl/tags/pose_covariance_propagation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tag_amcl {
namespace {

// Linear solver pose = (z0 + 2 z1, z1, 0.5 z0) with var(z0) = 1, var(z1) = 4:
// J = [[1, 2], [0, 1], [0.5, 0]], J diag(1, 4) J^T by hand =
// [[1 + 16, 8, 0.5], [8, 4, 0], [0.5, 0, 0.25]].
TEST(PoseCovariancePropagationTest, LinearSolverByHand) {
  const auto solve = [](const Eigen::VectorXd& z) {
    return Pose2(z[0] + 2 * z[1], z[1], 0.5 * z[0]);
  };
  Eigen::Vector2d at(0.3, -0.2), variances(1.0, 4.0);
  const Eigen::Matrix3d c = PropagatePoseCovariance(solve, at, variances);
  Eigen::Matrix3d expected;
  expected << 17, 8, 0.5, 8, 4, 0, 0.5, 0, 0.25;
  EXPECT_TRUE(c.isApprox(expected, 1e-6)) << c;
}

// The yaw derivative is taken across the +-pi seam without a 2 pi jump.
TEST(PoseCovariancePropagationTest, YawWrapsAtPi) {
  const auto solve = [](const Eigen::VectorXd& z) { return Pose2(0, 0, NormalizeAngle(z[0])); };
  Eigen::VectorXd at(1), variances(1);
  at << M_PI;
  variances << 0.01;
  const Eigen::Matrix3d c = PropagatePoseCovariance(solve, at, variances);
  EXPECT_NEAR(c(2, 2), 0.01, 1e-8);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
