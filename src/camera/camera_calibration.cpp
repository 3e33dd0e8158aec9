#include "tag_amcl/camera/camera_calibration.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/yaml_file.h"

namespace tag_amcl {
namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("camera calibration " + file + ": " + what);
}

std::vector<double> ReadMatrix(const YAML::Node& root, const std::string& key, int rows, int cols,
                               const std::string& file, bool required) {
  const YAML::Node node = root[key];
  if (!node) {
    if (required) Fail(file, "missing field '" + key + "'");
    return {};
  }
  const YAML::Node data = node["data"];
  if (!data || !data.IsSequence()) Fail(file, "field '" + key + "' needs a 'data' list");
  if (node["rows"] && node["cols"] && rows > 0) {
    if (node["rows"].as<int>(-1) != rows || node["cols"].as<int>(-1) != cols) {
      Fail(file, "field '" + key + "' must be " + std::to_string(rows) + "x" + std::to_string(cols));
    }
  }
  std::vector<double> out;
  for (const YAML::Node& v : data) {
    try {
      out.push_back(v.as<double>());
    } catch (const YAML::Exception&) {
      Fail(file, "field '" + key + "' must hold numbers");
    }
    if (!std::isfinite(out.back())) Fail(file, "field '" + key + "' must hold finite numbers");
  }
  if (rows > 0 && out.size() != static_cast<size_t>(rows * cols)) {
    Fail(file, "field '" + key + "' has " + std::to_string(out.size()) + " numbers, expected " +
                   std::to_string(rows * cols));
  }
  return out;
}

}  // namespace

int MaxDistortionCoefficients(const std::string& model) {
  if (model == "plumb_bob") return 5;
  if (model == "rational_polynomial") return 8;
  if (model == "equidistant") return 4;
  if (model == "none") return 0;
  return -1;
}

std::vector<std::string> ValidateCameraCalibration(const CameraCalibration& c) {
  std::vector<std::string> errors;
  if (c.width <= 0 || c.height <= 0 || c.width > kMaxCameraSide || c.height > kMaxCameraSide) {
    errors.push_back("image_width x image_height (" + std::to_string(c.width) + "x" +
                     std::to_string(c.height) + ") must be 1 to " + std::to_string(kMaxCameraSide) + " a side");
  }
  if (!c.K.allFinite()) {
    errors.push_back("camera_matrix must be finite");
  } else if (!(c.K(0, 0) > 0.0) || !(c.K(1, 1) > 0.0)) {
    errors.push_back("camera_matrix fx and fy must be > 0");
  } else if (c.width > 0 && c.height > 0) {
    // A lens sees between ~0.06 deg (fx = 1000 image widths) and a fisheye's
    // 180 deg and more (fx ~ a third of the width): beyond, a typo or another camera's file.
    const double side = std::max(c.width, c.height);
    for (const double f : {c.K(0, 0), c.K(1, 1)}) {
      if (f < kMinFocalPerSide * side || f > kMaxFocalPerSide * side) {
        errors.push_back("camera_matrix focal length " + FormatNumber(f) + " px is implausible for a " +
                         std::to_string(c.width) + "x" + std::to_string(c.height) + " image (" +
                         FormatNumber(kMinFocalPerSide * side) + " to " + FormatNumber(kMaxFocalPerSide * side) +
                         " px)");
        break;
      }
    }
    if (c.K(0, 2) < -c.width || c.K(0, 2) > 2.0 * c.width || c.K(1, 2) < -c.height || c.K(1, 2) > 2.0 * c.height) {
      errors.push_back("camera_matrix principal point (" + FormatNumber(c.K(0, 2)) + ", " + FormatNumber(c.K(1, 2)) +
                       ") is far outside the " + std::to_string(c.width) + "x" + std::to_string(c.height) + " image");
    }
  }
  if (c.K(2, 0) != 0.0 || c.K(2, 1) != 0.0 || c.K(2, 2) != 1.0 || c.K(1, 0) != 0.0) {
    errors.push_back("camera_matrix must be upper triangular with K[2][2] = 1");
  }
  const int max_coefficients = MaxDistortionCoefficients(c.distortion_model);
  if (max_coefficients < 0) {
    errors.push_back("distortion_model '" + c.distortion_model +
                     "' is not supported (plumb_bob, rational_polynomial, equidistant or none)");
  } else if (c.D.size() > static_cast<size_t>(max_coefficients)) {
    errors.push_back("distortion_coefficients has " + std::to_string(c.D.size()) + " numbers; " +
                     c.distortion_model + " takes at most " + std::to_string(max_coefficients));
  }
  for (double d : c.D) {
    if (!std::isfinite(d)) {
      errors.push_back("distortion_coefficients must be finite");
      break;
    }
  }
  return errors;
}

CameraCalibration LoadCameraCalibration(const std::string& yaml_path) {
  YAML::Node root;
  std::string why;
  if (!ReadYamlMapping(yaml_path, &root, &why)) Fail(yaml_path, why);
  CameraCalibration c;
  try {
    if (!root["image_width"] || !root["image_height"]) Fail(yaml_path, "missing image_width / image_height");
    c.width = root["image_width"].as<int>();
    c.height = root["image_height"].as<int>();
    c.camera_name = root["camera_name"] ? root["camera_name"].as<std::string>() : "camera";
    c.distortion_model = root["distortion_model"] ? root["distortion_model"].as<std::string>() : "none";
  } catch (const YAML::Exception&) {
    Fail(yaml_path, "image_width / image_height must be integers, camera_name / distortion_model strings");
  }
  const std::vector<double> k = ReadMatrix(root, "camera_matrix", 3, 3, yaml_path, true);
  for (int r = 0; r < 3; ++r) for (int q = 0; q < 3; ++q) c.K(r, q) = k[r * 3 + q];
  c.D = ReadMatrix(root, "distortion_coefficients", -1, -1, yaml_path, false);
  const std::vector<double> rect = ReadMatrix(root, "rectification_matrix", 3, 3, yaml_path, false);
  if (!rect.empty()) for (int r = 0; r < 3; ++r) for (int q = 0; q < 3; ++q) c.R(r, q) = rect[r * 3 + q];
  const std::vector<double> proj = ReadMatrix(root, "projection_matrix", 3, 4, yaml_path, false);
  if (!proj.empty()) {
    for (int r = 0; r < 3; ++r) for (int q = 0; q < 4; ++q) c.P(r, q) = proj[r * 4 + q];
  } else {
    c.P.leftCols<3>() = c.K;
  }
  const std::vector<std::string> errors = ValidateCameraCalibration(c);
  if (!errors.empty()) Fail(yaml_path, errors.front());
  return c;
}

}  // namespace tag_amcl
