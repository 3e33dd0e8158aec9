#pragma once
// A calibrated camera's lens in OpenCV's terms, for the code that moves
// pixels between the raw image and normalised undistorted coordinates (x/z,
// y/z): every distortion model ROS's camera_info names (plumb_bob,
// rational_polynomial, equidistant, none), through cv::undistortPoints /
// cv::projectPoints (cv::fisheye:: for equidistant).

#include <opencv2/core.hpp>

#include <vector>

#include "tag_amcl/camera/camera_calibration.h"

namespace tag_amcl {

class LensDistortion {
 public:
  // The calibration must pass ValidateCameraCalibration (throws
  // std::invalid_argument otherwise); its K and D are used.
  explicit LensDistortion(const CameraCalibration& calibration);

  // Raw pixels -> normalised undistorted coordinates (iterated to 1e-12);
  // false when any result is not finite.
  bool undistort(const std::vector<cv::Point2d>& pixels, std::vector<cv::Point2d>* normalised) const;
  // Points in the camera's optical frame -> raw pixels.
  void project(const std::vector<cv::Point3d>& in_camera, std::vector<cv::Point2d>* pixels) const;
  void project(const std::vector<cv::Point3f>& in_camera, std::vector<cv::Point2f>* pixels) const;

  // No distortion at all (model none or every coefficient zero).
  bool isPinhole() const { return pinhole_; }
  const cv::Matx33d& K() const { return K_; }

 private:
  cv::Matx33d K_;
  std::vector<double> D_;  // OpenCV's length for the model: 5, 8 or 4 (fisheye); empty for none
  bool fisheye_ = false;
  bool pinhole_ = true;
};

}  // namespace tag_amcl
