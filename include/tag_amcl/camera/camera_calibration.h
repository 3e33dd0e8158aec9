#pragma once
// A camera's calibration in ROS's camera_info terms, read from the YAML that
// camera_calibration / camera_info_manager write (image_width, image_height,
// camera_name, camera_matrix, distortion_model, distortion_coefficients,
// rectification_matrix, projection_matrix).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace tag_amcl {

// The largest image side a calibration may have (a 16K sensor): larger ones
// are typos that would allocate gigabytes of lookup tables.
constexpr int kMaxCameraSide = 16384;
// Plausible focal lengths, in pixels per pixel of the image's longer side.
constexpr double kMinFocalPerSide = 0.01;
constexpr double kMaxFocalPerSide = 1000.0;

struct CameraCalibration {
  int width = 0;
  int height = 0;
  std::string camera_name;
  // ROS's names (sensor_msgs/distortion_models.h): plumb_bob (D = k1 k2 p1
  // p2 k3), rational_polynomial (k1 k2 p1 p2 k3 k4 k5 k6, OpenCV's 8-term
  // model), equidistant (k1 k2 k3 k4, OpenCV's fisheye model), none.
  // Missing trailing coefficients are 0. The tag pose estimator takes all
  // four; the simulator's PinholeCameraModel plumb_bob and none only.
  std::string distortion_model = "plumb_bob";
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<double> D;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
};

// Most coefficients distortion_model takes (plumb_bob 5, rational_polynomial
// 8, equidistant 4, none 0); -1 for a model this package does not know.
int MaxDistortionCoefficients(const std::string& distortion_model);

// Messages naming the field, the value and the rule.
std::vector<std::string> ValidateCameraCalibration(const CameraCalibration& calibration);

// Throws std::runtime_error with one line naming the file and the field.
CameraCalibration LoadCameraCalibration(const std::string& yaml_path);

}  // namespace tag_amcl
