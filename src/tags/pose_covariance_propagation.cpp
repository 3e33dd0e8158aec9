#include "tag_amcl/tags/pose_covariance_propagation.h"

#include "tag_amcl/common/angles.h"

namespace tag_amcl {

Eigen::Matrix3d PropagatePoseCovariance(const std::function<Pose2(const Eigen::VectorXd&)>& solve,
                                        const Eigen::VectorXd& measurements,
                                        const Eigen::VectorXd& variances, double step) {
  const int n = static_cast<int>(measurements.size());
  Eigen::MatrixXd jacobian(3, n);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd plus = measurements, minus = measurements;
    plus[k] += step;
    minus[k] -= step;
    const Pose2 a = solve(plus), b = solve(minus);
    jacobian(0, k) = (a.x - b.x) / (2 * step);
    jacobian(1, k) = (a.y - b.y) / (2 * step);
    jacobian(2, k) = AngleDiff(a.yaw, b.yaw) / (2 * step);
  }
  const Eigen::Matrix3d covariance = jacobian * variances.asDiagonal() * jacobian.transpose();
  return 0.5 * (covariance + covariance.transpose());
}

}  // namespace tag_amcl
