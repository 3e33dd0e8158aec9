#include "tag_amcl/camera/lens_distortion.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tag_amcl {

LensDistortion::LensDistortion(const CameraCalibration& calibration) {
  const std::vector<std::string> errors = ValidateCameraCalibration(calibration);
  if (!errors.empty()) throw std::invalid_argument("camera calibration: " + errors.front());
  cv::eigen2cv(calibration.K, K_);
  const std::string& model = calibration.distortion_model;
  fisheye_ = model == "equidistant";
  if (model != "none") {
    D_ = calibration.D;
    D_.resize(model == "rational_polynomial" ? 8 : fisheye_ ? 4 : 5, 0.0);
  }
  pinhole_ = std::all_of(D_.begin(), D_.end(), [](double d) { return d == 0.0; });
}

bool LensDistortion::undistort(const std::vector<cv::Point2d>& pixels, std::vector<cv::Point2d>* normalised) const {
  const cv::TermCriteria precise(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12);
  if (fisheye_) {
#if CV_VERSION_MAJOR > 4 || (CV_VERSION_MAJOR == 4 && CV_VERSION_MINOR >= 6)
    cv::fisheye::undistortPoints(pixels, *normalised, K_, D_, cv::noArray(), cv::noArray(), precise);
#else
    // OpenCV < 4.6 (Noetic's 4.2, bullseye's 4.5.1) has no criteria argument:
    // its fixed 10 Newton steps to 1e-8 serve, being quadratic.
    cv::fisheye::undistortPoints(pixels, *normalised, K_, D_);
#endif
  } else if (D_.empty()) {
    cv::undistortPoints(pixels, *normalised, K_, cv::noArray());
  } else {
    cv::undistortPoints(pixels, *normalised, K_, D_, cv::noArray(), cv::noArray(), precise);
  }
  return std::all_of(normalised->begin(), normalised->end(),
                     [](const cv::Point2d& p) { return std::isfinite(p.x) && std::isfinite(p.y); });
}

namespace {

template <typename Point3, typename Point2>
void Project(const std::vector<Point3>& in_camera, std::vector<Point2>* pixels, const cv::Matx33d& K,
             const std::vector<double>& D, bool fisheye) {
  const cv::Vec3d zero(0.0, 0.0, 0.0);
  if (fisheye) {
    cv::fisheye::projectPoints(in_camera, *pixels, zero, zero, K, D);
  } else {
    cv::projectPoints(in_camera, zero, zero, K, D, *pixels);
  }
}

}  // namespace

void LensDistortion::project(const std::vector<cv::Point3d>& in_camera, std::vector<cv::Point2d>* pixels) const {
  Project(in_camera, pixels, K_, D_, fisheye_);
}

void LensDistortion::project(const std::vector<cv::Point3f>& in_camera, std::vector<cv::Point2f>* pixels) const {
  Project(in_camera, pixels, K_, D_, fisheye_);
}

}  // namespace tag_amcl
