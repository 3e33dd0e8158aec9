#include "tag_amcl/camera/omni_camera_model.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/yaml_file.h"

namespace tag_amcl {
namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& what) {
  throw std::runtime_error("omnicamera calibration " + file + ": " + what);
}

// Model frame: z along the mirror axis pointing down (towards the camera
// under the mirror), x forward, y right; omnicam_link is this turned by pi
// about x.
Eigen::Vector3d LinkToModel(const Eigen::Vector3d& p) { return {p.x(), -p.y(), -p.z()}; }

}  // namespace

std::vector<std::string> ValidateOmniCameraCalibration(const OmniCameraCalibration& c) {
  std::vector<std::string> errors;
  if (c.model != "unified") errors.push_back("model '" + c.model + "' must be unified");
  if (c.width <= 0 || c.height <= 0) errors.push_back("image_width x image_height must be positive");
  if (!(c.xi >= 0.0 && c.xi <= 1.0)) errors.push_back("xi (" + FormatNumber(c.xi) + ") must be in [0, 1]");
  if (!(c.gamma_x > 0.0) || !(c.gamma_y > 0.0)) errors.push_back("gamma must be > 0");
  if (!(c.r_min >= 0.0) || !(c.r_max > c.r_min)) {
    errors.push_back("annulus r_min (" + FormatNumber(c.r_min) + ") must be >= 0 and < r_max (" + FormatNumber(c.r_max) + ")");
  }
  if (c.mirror_foci_distance > 0.0 || c.mirror_latus_rectum > 0.0 || c.camera_focal_length > 0.0) {
    const double d = c.mirror_foci_distance, lr = c.mirror_latus_rectum, f = c.camera_focal_length;
    if (!(d > 0.0 && lr > 0.0 && f > 0.0)) {
      errors.push_back("mirror needs foci_distance, latus_rectum and camera_focal_length, all > 0");
    } else {
      const double n = std::sqrt(d * d + lr * lr / 4.0);  // sqrt(d^2 + 4p^2) with 4p = lr
      const double xi = d / n, gamma = f * (lr / 2.0) / n;
      if (std::fabs(xi - c.xi) > 0.01 * xi) {
        errors.push_back("xi (" + FormatNumber(c.xi) + ") disagrees with the mirror's " + FormatNumber(xi));
      }
      if (std::fabs(gamma - c.gamma_x) > 0.01 * gamma || std::fabs(gamma - c.gamma_y) > 0.01 * gamma) {
        errors.push_back("gamma (" + FormatNumber(c.gamma_x) + ", " + FormatNumber(c.gamma_y) +
                         ") disagrees with the mirror's " + FormatNumber(gamma));
      }
    }
  }
  return errors;
}

OmniCameraCalibration LoadOmniCameraCalibration(const std::string& yaml_path) {
  YAML::Node root;
  std::string why;
  if (!ReadYamlMapping(yaml_path, &root, &why)) Fail(yaml_path, why);
  OmniCameraCalibration c;
  auto num = [&](const YAML::Node& n, const std::string& key, double* out, bool required) {
    if (!n[key]) {
      if (required) Fail(yaml_path, "missing field '" + key + "'");
      return;
    }
    try {
      *out = n[key].as<double>();
    } catch (const YAML::Exception&) {
      Fail(yaml_path, "field '" + key + "' must be a number");
    }
    if (!std::isfinite(*out)) Fail(yaml_path, "field '" + key + "' must be finite");
  };
  try {
    if (root["camera_name"]) c.camera_name = root["camera_name"].as<std::string>();
    if (root["model"]) c.model = root["model"].as<std::string>();
    if (!root["image_width"] || !root["image_height"]) Fail(yaml_path, "missing image_width / image_height");
    c.width = root["image_width"].as<int>();
    c.height = root["image_height"].as<int>();
  } catch (const YAML::Exception&) {
    Fail(yaml_path, "image_width / image_height must be integers");
  }
  num(root, "xi", &c.xi, true);
  const YAML::Node gamma = root["gamma"];
  if (!gamma || !gamma.IsSequence() || gamma.size() != 2) Fail(yaml_path, "field 'gamma' must be [gamma_x, gamma_y]");
  const YAML::Node center = root["center"];
  if (!center || !center.IsSequence() || center.size() != 2) Fail(yaml_path, "field 'center' must be [cx, cy]");
  try {
    c.gamma_x = gamma[0].as<double>();
    c.gamma_y = gamma[1].as<double>();
    c.cx = center[0].as<double>();
    c.cy = center[1].as<double>();
  } catch (const YAML::Exception&) {
    Fail(yaml_path, "gamma and center must hold numbers");
  }
  if (const YAML::Node d = root["distortion"]) {
    if (!d.IsSequence() || d.size() != 4) Fail(yaml_path, "field 'distortion' must be [k1, k2, p1, p2]");
    try {
      c.k1 = d[0].as<double>();
      c.k2 = d[1].as<double>();
      c.p1 = d[2].as<double>();
      c.p2 = d[3].as<double>();
    } catch (const YAML::Exception&) {
      Fail(yaml_path, "field 'distortion' must hold numbers");
    }
  }
  const YAML::Node annulus = root["annulus"];
  if (!annulus || !annulus.IsMap()) Fail(yaml_path, "missing field 'annulus' {r_min, r_max}");
  num(annulus, "r_min", &c.r_min, true);
  num(annulus, "r_max", &c.r_max, true);
  if (const YAML::Node mirror = root["mirror"]) {
    num(mirror, "foci_distance", &c.mirror_foci_distance, true);
    num(mirror, "latus_rectum", &c.mirror_latus_rectum, true);
    num(mirror, "camera_focal_length", &c.camera_focal_length, true);
  }
  const std::vector<std::string> errors = ValidateOmniCameraCalibration(c);
  if (!errors.empty()) Fail(yaml_path, errors.front());
  return c;
}

OmniCameraModel::OmniCameraModel(const OmniCameraCalibration& calibration) : c_(calibration) {
  const std::vector<std::string> errors = ValidateOmniCameraCalibration(c_);
  if (!errors.empty()) throw std::invalid_argument("omnicamera calibration: " + errors.front());
}

bool OmniCameraModel::project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  const double n = point.norm();
  if (!(n > 0.0)) return false;
  const Eigen::Vector3d s = LinkToModel(point) / n;
  const double denom = s.z() + c_.xi;
  if (!(denom > 1e-9)) return false;
  double x = s.x() / denom, y = s.y() / denom;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + c_.k1 * r2 + c_.k2 * r2 * r2;
  const double xd = x * radial + 2.0 * c_.p1 * x * y + c_.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + c_.p1 * (r2 + 2.0 * y * y) + 2.0 * c_.p2 * x * y;
  *pixel = Eigen::Vector2d(c_.gamma_x * xd + c_.cx, c_.gamma_y * yd + c_.cy);
  return true;
}

bool OmniCameraModel::unproject(double u, double v, Eigen::Vector3d* ray) const {
  const double xd = (u - c_.cx) / c_.gamma_x, yd = (v - c_.cy) / c_.gamma_y;
  double x = xd, y = yd;
  if (c_.k1 != 0.0 || c_.k2 != 0.0 || c_.p1 != 0.0 || c_.p2 != 0.0) {
    // Fixed-point inversion of the distortion (it is mild by construction).
    for (int iter = 0; iter < 40; ++iter) {
      const double r2 = x * x + y * y;
      const double radial = 1.0 + c_.k1 * r2 + c_.k2 * r2 * r2;
      const double dx = 2.0 * c_.p1 * x * y + c_.p2 * (r2 + 2.0 * x * x);
      const double dy = c_.p1 * (r2 + 2.0 * y * y) + 2.0 * c_.p2 * x * y;
      x = (xd - dx) / radial;
      y = (yd - dy) / radial;
    }
  }
  // Lift onto the sphere (Mei & Rives, eq. 7).
  const double r2 = x * x + y * y;
  const double disc = 1.0 + (1.0 - c_.xi * c_.xi) * r2;
  if (disc < 0.0) return false;
  const double f = (c_.xi + std::sqrt(disc)) / (r2 + 1.0);
  const Eigen::Vector3d s(f * x, f * y, f - c_.xi);
  *ray = LinkToModel(s).normalized();  // the map is its own inverse
  return ray->allFinite();
}

bool OmniCameraModel::inAnnulus(double u, double v) const {
  const double r = std::hypot(u - c_.cx, v - c_.cy);
  return r >= c_.r_min && r <= c_.r_max;
}

double OmniCameraModel::azimuthOfPixel(double u, double v) const {
  return std::atan2(c_.cy - v, u - c_.cx);
}

}  // namespace tag_amcl
