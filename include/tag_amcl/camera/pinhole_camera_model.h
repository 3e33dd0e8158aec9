#pragma once
// Pinhole projection with OpenCV's / ROS's plumb_bob distortion
// (Brown-Conrady: radial k1 k2 k3, tangential p1 p2), in the camera's optical
// frame (z forward, x right, y down). Pixel coordinates follow OpenCV and
// image_geometry: the centre of pixel (u, v) is at integer (u, v).

#include <Eigen/Core>

#include "tag_amcl/camera/camera_calibration.h"

namespace tag_amcl {

class PinholeCameraModel {
 public:
  PinholeCameraModel() = default;
  // Throws std::invalid_argument for an invalid calibration or a distortion
  // model other than plumb_bob and none.
  explicit PinholeCameraModel(const CameraCalibration& calibration);

  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }

  // Normalised undistorted coordinates (x/z, y/z) -> distorted normalised.
  Eigen::Vector2d distort(const Eigen::Vector2d& xy) const;
  // Inverse of distort (fixed-point iteration to 1e-12); returns false if
  // it did not converge (far outside the calibrated field).
  bool undistort(const Eigen::Vector2d& distorted, Eigen::Vector2d* xy) const;

  // Point in the optical frame -> pixel. False if it is not in front (z <= 0).
  bool project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const;
  // Pixel -> unit ray in the optical frame.
  bool unproject(double u, double v, Eigen::Vector3d* ray) const;

 private:
  int width_ = 0, height_ = 0;
  double fx_ = 1.0, fy_ = 1.0, cx_ = 0.0, cy_ = 0.0, skew_ = 0.0;
  double k1_ = 0.0, k2_ = 0.0, p1_ = 0.0, p2_ = 0.0, k3_ = 0.0;
};

}  // namespace tag_amcl
