#pragma once
// A camera's calibration in ROS's camera_info terms, read from the YAML that
// camera_calibration / camera_info_manager write (image_width, image_height,
// camera_name, camera_matrix, distortion_model, distortion_coefficients,
// rectification_matrix, projection_matrix).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace tag_amcl {

struct CameraCalibration {
  int width = 0;
  int height = 0;
  std::string camera_name;
  std::string distortion_model = "plumb_bob";  // plumb_bob (k1 k2 p1 p2 k3) | none
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  std::vector<double> D;  // plumb_bob: k1, k2, p1, p2, k3 (missing ones are 0)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
};

// Messages naming the field, the value and the rule.
std::vector<std::string> ValidateCameraCalibration(const CameraCalibration& calibration);

// Throws std::runtime_error with one line naming the file and the field.
CameraCalibration LoadCameraCalibration(const std::string& yaml_path);

}  // namespace tag_amcl
