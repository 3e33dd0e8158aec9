#include "tag_amcl/camera/pinhole_camera_model.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace tag_amcl {

PinholeCameraModel::PinholeCameraModel(const CameraCalibration& c)
    : width_(c.width),
      height_(c.height),
      fx_(c.K(0, 0)),
      fy_(c.K(1, 1)),
      cx_(c.K(0, 2)),
      cy_(c.K(1, 2)),
      skew_(c.K(0, 1)) {
  const std::vector<std::string> errors = ValidateCameraCalibration(c);
  if (!errors.empty()) throw std::invalid_argument("camera calibration: " + errors.front());
  if (c.distortion_model != "plumb_bob" && c.distortion_model != "none") {
    throw std::invalid_argument("camera calibration: distortion_model '" + c.distortion_model +
                                "' is not supported by the pinhole camera model (plumb_bob or none)");
  }
  if (c.distortion_model == "plumb_bob") {
    const auto d = [&](size_t k) { return k < c.D.size() ? c.D[k] : 0.0; };
    k1_ = d(0);
    k2_ = d(1);
    p1_ = d(2);
    p2_ = d(3);
    k3_ = d(4);
  }
}

Eigen::Vector2d PinholeCameraModel::distort(const Eigen::Vector2d& p) const {
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
  return {x * radial + 2.0 * p1_ * x * y + p2_ * (r2 + 2.0 * x * x),
          y * radial + p1_ * (r2 + 2.0 * y * y) + 2.0 * p2_ * x * y};
}

bool PinholeCameraModel::undistort(const Eigen::Vector2d& distorted, Eigen::Vector2d* xy) const {
  // Newton's method on distort(p) = distorted with the analytic Jacobian:
  // a few steps for the mild lenses in use.
  Eigen::Vector2d p = distorted;
  for (int iter = 0; iter < 30; ++iter) {
    const Eigen::Vector2d f = distort(p) - distorted;
    if (f.norm() < 1e-14) break;
    const double x = p.x(), y = p.y(), r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1_ + r2 * (k2_ + r2 * k3_));
    const double dradial = k1_ + r2 * (2.0 * k2_ + 3.0 * r2 * k3_);  // d radial / d r2
    Eigen::Matrix2d jac;
    jac << radial + 2.0 * x * x * dradial + 2.0 * p1_ * y + 6.0 * p2_ * x,
        2.0 * x * y * dradial + 2.0 * p1_ * x + 2.0 * p2_ * y,
        2.0 * x * y * dradial + 2.0 * p1_ * x + 2.0 * p2_ * y,
        radial + 2.0 * y * y * dradial + 6.0 * p1_ * y + 2.0 * p2_ * x;
    const double det = jac.determinant();
    if (!(std::fabs(det) > 1e-12)) return false;
    p -= jac.inverse() * f;
    if (!p.allFinite()) return false;
  }
  *xy = p;
  return (distort(p) - distorted).norm() < 1e-10;
}

bool PinholeCameraModel::project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!(point.z() > 0.0)) return false;
  const Eigen::Vector2d d = distort(Eigen::Vector2d(point.x() / point.z(), point.y() / point.z()));
  *pixel = Eigen::Vector2d(fx_ * d.x() + skew_ * d.y() + cx_, fy_ * d.y() + cy_);
  return true;
}

bool PinholeCameraModel::unproject(double u, double v, Eigen::Vector3d* ray) const {
  const double yd = (v - cy_) / fy_;
  const double xd = (u - cx_ - skew_ * yd) / fx_;
  Eigen::Vector2d xy;
  if (!undistort(Eigen::Vector2d(xd, yd), &xy)) return false;
  *ray = Eigen::Vector3d(xy.x(), xy.y(), 1.0).normalized();
  return true;
}

}  // namespace tag_amcl
