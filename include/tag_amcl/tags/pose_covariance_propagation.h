#pragma once
// First-order propagation of independent measurement noise into the
// covariance of a solved Pose2: Sigma = J diag(variances) J^T, with the
// Jacobian J of the solver taken by central differences (yaw differences
// wrapped).

#include <Eigen/Core>

#include <functional>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

// `solve` maps the measurement vector to the pose; `measurements` is the
// point to linearise at and `variances` the variance of each measurement
// (same size). `step` is the finite-difference step in measurement units.
Eigen::Matrix3d PropagatePoseCovariance(const std::function<Pose2(const Eigen::VectorXd&)>& solve,
                                        const Eigen::VectorXd& measurements,
                                        const Eigen::VectorXd& variances, double step = 1e-6);

}  // namespace tag_amcl
