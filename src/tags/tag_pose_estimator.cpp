#include "tag_amcl/tags/tag_pose_estimator.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {
namespace {

bool Fail(std::string* why_not, const std::string& reason) {
  if (why_not) *why_not = reason;
  return false;
}

// Detection corner k in our tag frame (x right, y up, z out of the face).
Eigen::Vector3d TagCorner(int k, double h) {
  static const double kSigns[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  return Eigen::Vector3d(kSigns[k][0] * h, kSigns[k][1] * h, 0.0);
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// "" when the four image corners form a proper quad in libapriltag's winding.
std::string CheckQuad(const std::array<Eigen::Vector2d, 4>& c) {
  for (const Eigen::Vector2d& p : c) {
    if (!p.allFinite()) return "a corner is not finite";
  }
  double twice_area = 0.0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& a = c[k];
    const Eigen::Vector2d& b = c[(k + 1) % 4];
    const Eigen::Vector2d& n = c[(k + 2) % 4];
    if ((b - a).norm() < 1.0) return "an edge of the quad is shorter than 1 px";
    // libapriltag's corners wrap counter-clockwise as seen on the screen,
    // i.e. with negative cross products in image coordinates (y down).
    if (!(Cross(b - a, n - b) < 0.0)) return "the quad is not convex or its corners wrap clockwise";
    twice_area += Cross(a, b);
  }
  if (std::abs(twice_area) < 2.0) return "the quad's area is below 1 px^2";
  return "";
}

// RMS distance (px) between the detected corners `pixels` and the corners of
// a tag of half-size `h` at `tag_in_camera` (our tag frame) projected through
// the full camera model.
double ReprojectionError(const Eigen::Isometry3d& tag_in_camera, double h, const std::vector<cv::Point2d>& pixels,
                         const LensDistortion& lens) {
  std::vector<cv::Point3d> in_camera;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = tag_in_camera * TagCorner(k, h);
    in_camera.emplace_back(p.x(), p.y(), p.z());
  }
  std::vector<cv::Point2d> projected;
  lens.project(in_camera, &projected);
  double sum_sq = 0.0;
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d d = projected[k] - pixels[k];
    sum_sq += d.x * d.x + d.y * d.y;
  }
  return std::sqrt(sum_sq / 4.0);
}

}  // namespace

namespace {

const CameraCalibration& Validated(const CameraCalibration& calibration) {
  const std::vector<std::string> errors = ValidateCameraCalibration(calibration);
  if (!errors.empty()) throw std::invalid_argument("TagPoseEstimator: camera calibration: " + errors.front());
  return calibration;
}

}  // namespace

TagPoseEstimator::TagPoseEstimator(const CameraCalibration& calibration)
    : calibration_(Validated(calibration)), lens_(calibration) {}

bool TagPoseEstimator::estimate(const TagDetection& detection, double tag_size, Eigen::Isometry3d* tag_in_camera,
                                double* reprojection_error_px, std::string* why_not) const {
  if (!std::isfinite(tag_size) || tag_size <= 0.0) {
    return Fail(why_not, "tag size (" + FormatNumber(tag_size) + ") must be > 0");
  }
  const std::string quad_problem = CheckQuad(detection.corners);
  if (!quad_problem.empty()) {
    return Fail(why_not, "tag " + std::to_string(detection.id) + ": " + quad_problem);
  }

  std::vector<cv::Point2d> pixels(4), normalised;
  for (int k = 0; k < 4; ++k) pixels[k] = cv::Point2d(detection.corners[k].x(), detection.corners[k].y());
  if (!lens_.undistort(pixels, &normalised)) return Fail(why_not, "undistortion of a corner failed");

  // SOLVEPNP_IPPE_SQUARE wants the object points (-s/2, s/2), (s/2, s/2),
  // (s/2, -s/2), (-s/2, -s/2) in this order. They are given in the "solver
  // frame" x right, y down, z into the tag (libapriltag's pose frame), where
  // they are detection corners 0, 1, 2, 3, and where a tag facing the camera
  // has a rotation near identity: in our tag frame (z out of the face) it is
  // near a half turn, where the Rodrigues vectors of solvePnP degenerate.
  const double h = tag_size / 2.0;
  const std::vector<cv::Point3d> object = {{-h, h, 0.0}, {h, h, 0.0}, {h, -h, 0.0}, {-h, -h, 0.0}};
  const std::vector<cv::Point2d>& image = normalised;
  // Our tag frame in the solver frame: y and z flipped.
  const Eigen::Matrix3d tag_in_solver_frame = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  // IPPE gives both poses that fit a square's image (for a near-frontal tag
  // the two are close and noise decides); each is refined by Levenberg-
  // Marquardt on the reprojection error (IPPE fits a homography, which is
  // not the least-squares pose when the corners are noisy), and the one that
  // reprojects better through the full camera model is kept.
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    cv::solvePnPGeneric(object, image, cv::Matx33d::eye(), cv::noArray(), rvecs, tvecs, false,
                        cv::SOLVEPNP_IPPE_SQUARE);
  } catch (const cv::Exception& e) {
    return Fail(why_not, std::string("solvePnP failed: ") + e.what());
  }
  double best_error = std::numeric_limits<double>::infinity();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (size_t s = 0; s < rvecs.size(); ++s) {
    cv::Vec3d rvec(rvecs[s].ptr<double>()), tvec(tvecs[s].ptr<double>());
    try {
      cv::solvePnPRefineLM(object, image, cv::Matx33d::eye(), cv::noArray(), rvec, tvec);
    } catch (const cv::Exception&) {
      continue;  // keep looking at the other solution
    }
    if (!std::isfinite(cv::norm(rvec)) || !std::isfinite(cv::norm(tvec)) || !(tvec[2] > 0.0)) continue;
    cv::Matx33d rotation;
    cv::Rodrigues(rvec, rotation);
    Eigen::Matrix3d r;
    cv::cv2eigen(rotation, r);
    Eigen::Isometry3d candidate = Eigen::Isometry3d::Identity();
    candidate.linear() = r * tag_in_solver_frame;
    candidate.translation() = Eigen::Vector3d(tvec[0], tvec[1], tvec[2]);
    const double error = ReprojectionError(candidate, h, pixels, lens_);
    if (error < best_error) {
      best_error = error;
      pose = candidate;
    }
  }
  if (!std::isfinite(best_error)) return Fail(why_not, "solvePnP found no pose in front of the camera");
  if (reprojection_error_px) *reprojection_error_px = best_error;
  if (tag_in_camera) *tag_in_camera = pose;
  return true;
}

TagObservation ObserveTagInBase(const TagDetection& detection, const Eigen::Isometry3d& tag_in_camera,
                                const Eigen::Isometry3d& camera_optical_in_base) {
  TagObservation o;
  o.id = detection.id;
  o.family = detection.family;
  const Eigen::Isometry3d tag_in_base = camera_optical_in_base * tag_in_camera;
  o.center_in_base = tag_in_base.translation();
  o.position_in_base = o.center_in_base.head<2>();
  const Eigen::Vector3d normal_in_base = tag_in_base.linear().col(2);
  // A tag lying flat (normal vertical) has no yaw.
  o.normal_yaw_in_base = normal_in_base.head<2>().norm() > 1e-9
                             ? std::atan2(normal_in_base.y(), normal_in_base.x())
                             : std::numeric_limits<double>::quiet_NaN();
  // Line of sight from the camera to the tag, in the camera frame; the
  // normal points out of the face, towards a camera that sees the tag.
  const Eigen::Vector3d to_camera = -tag_in_camera.translation().normalized();
  const double cos_incidence = std::clamp(tag_in_camera.linear().col(2).dot(to_camera), -1.0, 1.0);
  o.incidence = std::acos(cos_incidence);
  return o;
}

}  // namespace tag_amcl
