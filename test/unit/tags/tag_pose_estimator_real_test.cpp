// TagPoseEstimator on real photos: the rotation series of one tag36h11 tag
// (0.065 m) on a stand turned about its vertical axis from -70 to 70 deg
// (../shared/data/apriltag/rotation_series, rectified images, K and tag size
// in test_info.yaml). What is truly known: the tag centre is the same point
// in every image, and the tag's yaw changes by exactly the difference of the
// file-name angles. The axis of the turn in the camera frame is not given;
// it is estimated from the relative rotations (their mean axis).

#include "tag_amcl/tags/tag_pose_estimator.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <array>
#include <random>
#include <utility>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tag_amcl/tags/apriltag_detector.h"
#include "testing/shared_data.h"

namespace tag_amcl {
namespace {

const double kDeg = M_PI / 180.0;

struct SeriesImage {
  int angle_deg = 0;
  TagDetection detection;
  // |K^-1 h1| / |K^-1 h2| of the homography from the tag square to its
  // corners: 1 when the corners are a square's image under K.
  double column_ratio = 0.0;
  Eigen::Isometry3d tag_in_camera = Eigen::Isometry3d::Identity();
  double reprojection_px = 0.0;
  double incidence = 0.0;
  double decision_margin = 0.0;
};

// Twist angle of rotation `r` about unit axis `axis` (swing-twist split).
double TwistAngle(const Eigen::Matrix3d& r, const Eigen::Vector3d& axis) {
  const Eigen::Quaterniond q(r);
  return 2.0 * std::atan2(q.vec().dot(axis), q.w());
}

class RotationSeriesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::SharedDataFile("apriltag/rotation_series/");
    const std::string info = dir_ + "test_info.yaml";
    TAG_AMCL_SKIP_IF_MISSING(info);
    const YAML::Node root = YAML::LoadFile(info);
    calibration_.width = root["width"].as<int>();
    calibration_.height = root["height"].as<int>();
    calibration_.distortion_model = "none";  // the images are rectified
    const std::vector<double> k = root["K"].as<std::vector<double>>();
    ASSERT_EQ(k.size(), 9u);
    for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) calibration_.K(r, c) = k[r * 3 + c];
    tag_size_ = root["tag_size"].as<double>();
    ASSERT_EQ(root["family"].as<std::string>(), "tag36h11");
    for (const YAML::Node& f : root["files"]) files_.push_back(f.as<std::string>());
    ASSERT_EQ(files_.size(), 15u);
  }

  std::string dir_;
  CameraCalibration calibration_;
  double tag_size_ = 0.0;
  std::vector<std::string> files_;
};

// What one calibration makes of the series.
struct SeriesResult {
  double max_centre_offset = 0.0;  // m, from the mean centre
  double max_pair_error = 0.0;     // rad, yaw change vs file-name difference over all pairs
  double slope = 0.0;              // least squares, estimated against file-name yaw
  double max_reprojection = 0.0;   // px
  // The geometry the estimates imply, for synthesising ideal views.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();  // of the turn, camera frame
  Eigen::Vector3d mean_centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d reference_rotation = Eigen::Matrix3d::Identity();  // the 0 deg view's
};

SeriesResult Evaluate(std::vector<SeriesImage> images, const CameraCalibration& calibration, double tag_size,
                      bool print) {
  const TagPoseEstimator estimator(calibration);
  Eigen::Matrix3d K_inv = calibration.K.inverse();
  SeriesResult result;
  for (SeriesImage& s : images) {
    std::string why;
    EXPECT_TRUE(estimator.estimate(s.detection, tag_size, &s.tag_in_camera, &s.reprojection_px, &why)) << why;
    s.incidence = ObserveTagInBase(s.detection, s.tag_in_camera, Eigen::Isometry3d::Identity()).incidence;
    result.max_reprojection = std::max(result.max_reprojection, s.reprojection_px);
    std::vector<cv::Point2d> square = {{-1, 1}, {1, 1}, {1, -1}, {-1, -1}}, corners;
    for (const Eigen::Vector2d& c : s.detection.corners) corners.emplace_back(c.x(), c.y());
    Eigen::Matrix3d h;
    cv::cv2eigen(cv::Mat(cv::findHomography(square, corners, 0)), h);
    const Eigen::Matrix3d m = K_inv * h;
    s.column_ratio = m.col(0).norm() / m.col(1).norm();
  }
  const SeriesImage& reference = *std::find_if(images.begin(), images.end(),
                                               [](const SeriesImage& s) { return s.angle_deg == 0; });
  // Axis of the turn in the camera frame: mean axis of the relative
  // rotations R_i R_0^T, each oriented so that a positive file-name angle
  // turns positively (the files do not say which way is positive).
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  for (const SeriesImage& s : images) {
    if (s.angle_deg == 0) continue;
    const Eigen::AngleAxisd rel(s.tag_in_camera.linear() * reference.tag_in_camera.linear().transpose());
    axis += (s.angle_deg > 0 ? 1.0 : -1.0) * rel.angle() * rel.axis();
  }
  axis.normalize();
  Eigen::Vector3d mean_centre = Eigen::Vector3d::Zero();
  for (const SeriesImage& s : images) mean_centre += s.tag_in_camera.translation() / images.size();

  if (print) {
    std::printf("turn axis in the camera frame (%.4f %.4f %.4f)\n", axis.x(), axis.y(), axis.z());
    std::printf("| angle (deg) | centre x (mm) | y (mm) | z (mm) | off mean (mm) | yaw (deg) | yaw error (deg) | "
                "incidence (deg) | reproj. (px) | |h1|/|h2| | margin |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  }
  std::vector<double> yaw_error(images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    const SeriesImage& s = images[i];
    const Eigen::Vector3d c = s.tag_in_camera.translation();
    const double offset = (c - mean_centre).norm();
    result.max_centre_offset = std::max(result.max_centre_offset, offset);
    const double yaw = TwistAngle(s.tag_in_camera.linear() * reference.tag_in_camera.linear().transpose(), axis);
    yaw_error[i] = yaw - s.angle_deg * kDeg;
    if (print) {
      std::printf("| %d | %.1f | %.1f | %.1f | %.1f | %.2f | %+.2f | %.1f | %.2f | %.4f | %.0f |\n", s.angle_deg,
                  c.x() * 1e3, c.y() * 1e3, c.z() * 1e3, offset * 1e3, yaw / kDeg, yaw_error[i] / kDeg,
                  s.incidence / kDeg, s.reprojection_px, s.column_ratio, s.detection.decision_margin);
    }
  }
  for (size_t i = 0; i < images.size(); ++i) {
    for (size_t j = i + 1; j < images.size(); ++j) {
      result.max_pair_error = std::max(result.max_pair_error, std::abs(yaw_error[j] - yaw_error[i]));
    }
  }
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < images.size(); ++i) {
    const double x = images[i].angle_deg * kDeg;
    sxy += x * (x + yaw_error[i]);
    sxx += x * x;
  }
  result.slope = sxy / sxx;
  result.axis = axis;
  result.mean_centre = mean_centre;
  result.reference_rotation = reference.tag_in_camera.linear();
  return result;
}

// What the 1 deg goal asks of the corners. Ideal views of the series as the
// estimates under `calibration` describe it (one fixed centre, one turn
// axis), turned by exactly the file-name angles, their corners projected
// through `calibration` and perturbed by Gaussian noise of `sigma_px` per
// coordinate; each draw goes through the estimator and the same evaluation,
// whose worst pair over the 105 is collected.
std::vector<double> WorstPairUnderCornerNoise(std::vector<SeriesImage> images, const CameraCalibration& calibration,
                                              const SeriesResult& geometry, double tag_size, double sigma_px,
                                              int draws) {
  const double h = tag_size / 2.0;
  // Our tag frame (z out of the face), detection corner order.
  const std::array<Eigen::Vector3d, 4> corners = {Eigen::Vector3d(-h, -h, 0), Eigen::Vector3d(h, -h, 0),
                                                  Eigen::Vector3d(h, h, 0), Eigen::Vector3d(-h, h, 0)};
  std::vector<std::array<Eigen::Vector2d, 4>> ideal(images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(images[i].angle_deg * kDeg, geometry.axis).toRotationMatrix() * geometry.reference_rotation;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p = calibration.K * (r * corners[k] + geometry.mean_centre);
      ideal[i][k] = p.head<2>() / p.z();
    }
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, sigma_px);
  std::vector<double> worst;
  for (int d = 0; d < draws; ++d) {
    for (size_t i = 0; i < images.size(); ++i) {
      for (int k = 0; k < 4; ++k) images[i].detection.corners[k] = ideal[i][k] + Eigen::Vector2d(noise(rng), noise(rng));
    }
    worst.push_back(Evaluate(images, calibration, tag_size, false).max_pair_error);
  }
  std::sort(worst.begin(), worst.end());
  return worst;
}

TEST_F(RotationSeriesTest, CentreFixedAndYawChangeMatchesFileNames) {
  AprilTagDetectorParams params;
  params.quad_decimate = 1.0;  // a 0.065 m tag at this range: full resolution
  AprilTagDetector detector(params);
  std::vector<SeriesImage> images;
  for (const std::string& file : files_) {
    const std::string path = dir_ + file;
    const cv::Mat gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << path;
    const std::vector<TagDetection> detections = detector.detect(gray);
    ASSERT_EQ(detections.size(), 1u) << path;
    EXPECT_TRUE(detections[0].corners_refined) << path;
    SeriesImage s;
    const std::string stem = file.substr(file.rfind('_') + 1);
    s.angle_deg = std::stoi(stem.substr(0, stem.find('.')));
    s.detection = detections[0];
    images.push_back(s);
  }
  std::sort(images.begin(), images.end(),
            [](const SeriesImage& a, const SeriesImage& b) { return a.angle_deg < b.angle_deg; });

  std::printf("rotation series, the given K:\n");
  const SeriesResult given = Evaluate(images, calibration_, tag_size_, true);
  std::printf("max centre distance from the mean: %.2f mm; max |yaw change error| over all %zu pairs: %.2f deg; "
              "slope of estimated against file-name yaw %.4f\n",
              given.max_centre_offset * 1e3, images.size() * (images.size() - 1) / 2, given.max_pair_error / kDeg,
              given.slope);
  // The goal, met: the centre is one point within 1 cm.
  EXPECT_LT(given.max_centre_offset, 0.01);
  // The goal of 1 deg on every yaw change is NOT met under the given
  // K (6.6 deg, docs/tags.md). The corners are not the limit (refined by the
  // pattern alignment they move by 0.1-0.2 px and change it by tenths of a
  // degree): under the given K no square fits them, |K^-1 h1| / |K^-1 h2|
  // is 1.02-1.04 in every image instead of 1 (the images are ~3 % wider
  // than K says, or the print is not square), and a four-corner pose
  // explains that by tilting the tag, which near the frontal view trades
  // against its yaw. The bounds are what the estimator achieves, to catch
  // regressions.
  EXPECT_LT(given.max_pair_error, 7.0 * kDeg);
  EXPECT_NEAR(given.slope, 1.0, 0.03);

  // The given K with fx and fy exchanged: its fy/fx (0.9908) is what the
  // calibration below finds (0.9907), as if the file had them swapped.
  CameraCalibration swapped = calibration_;
  std::swap(swapped.K(0, 0), swapped.K(1, 1));
  const SeriesResult exchanged = Evaluate(images, swapped, tag_size_, false);
  std::printf("rotation series, the given K with fx and fy exchanged: max |yaw change error| %.2f deg, slope %.4f, "
              "worst reprojection %.2f px\n",
              exchanged.max_pair_error / kDeg, exchanged.slope, exchanged.max_reprojection);

  // The same views with K calibrated from them (Zhang: only that the tag is
  // a 0.065 m square in every view, never the file-name angles; no
  // distortion, the images are rectified). Views turning about one axis
  // constrain K poorly, so this is a diagnosis, not a calibration to ship.
  std::vector<std::vector<cv::Point3f>> object(images.size());
  std::vector<std::vector<cv::Point2f>> pixels(images.size());
  const float h = static_cast<float>(tag_size_ / 2.0);
  for (size_t i = 0; i < images.size(); ++i) {
    object[i] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
    for (const Eigen::Vector2d& c : images[i].detection.corners) {
      pixels[i].emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
    }
  }
  cv::Mat K;
  cv::eigen2cv(calibration_.K, K);
  cv::Mat D = cv::Mat::zeros(5, 1, CV_64F);
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms = cv::calibrateCamera(
      object, pixels, cv::Size(calibration_.width, calibration_.height), K, D, rvecs, tvecs,
      cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 |
          cv::CALIB_FIX_K3);
  CameraCalibration calibrated = calibration_;
  cv::cv2eigen(K, calibrated.K);
  std::printf("rotation series, K calibrated from its own corners: fx %.2f fy %.2f cx %.2f cy %.2f "
              "(given %.2f %.2f %.2f %.2f), RMS %.3f px:\n",
              calibrated.K(0, 0), calibrated.K(1, 1), calibrated.K(0, 2), calibrated.K(1, 2), calibration_.K(0, 0),
              calibration_.K(1, 1), calibration_.K(0, 2), calibration_.K(1, 2), rms);
  const SeriesResult self = Evaluate(images, calibrated, tag_size_, true);
  std::printf("max centre distance from the mean: %.2f mm; max |yaw change error| over all pairs: %.2f deg; "
              "slope %.4f; worst reprojection %.2f px (given K: %.2f px)\n",
              self.max_centre_offset * 1e3, self.max_pair_error / kDeg, self.slope, self.max_reprojection,
              given.max_reprojection);
  // A K the corners agree with explains most of the yaw error: what is left
  // (about 2 deg) is within what the stand's hand-set angles and this
  // poorly constrained K can tell apart.
  EXPECT_LT(self.max_reprojection, 0.5 * given.max_reprojection);
  EXPECT_LT(self.max_pair_error, 0.5 * given.max_pair_error);

  // How well the corners agree with a square under that K: the calibration's
  // residual per coordinate, over its degrees of freedom (8 coordinates per
  // view; 6 pose parameters per view and 4 of K fitted).
  const int dof = static_cast<int>(8 * images.size() - 6 * images.size() - 4);
  const double corner_sigma = rms * std::sqrt(4.0 * images.size() / dof);
  // The estimator is exact on ideal views of the series...
  const std::vector<double> exact = WorstPairUnderCornerNoise(images, calibrated, self, tag_size_, 0.0, 1);
  std::printf("ideal views (exact angles, one centre, one axis), no corner noise: worst pair %.4f deg\n",
              exact[0] / kDeg);
  EXPECT_LT(exact[0], 0.01 * kDeg);
  // ...and with the corner noise these images show, a perfect estimator with
  // the right K and exact angles would miss 1 deg on some pair in a good
  // part of the draws: the goal is at the data's own noise floor.
  const int draws = 200;
  for (const double sigma : {0.5 * corner_sigma, corner_sigma}) {
    const std::vector<double> worst = WorstPairUnderCornerNoise(images, calibrated, self, tag_size_, sigma, draws);
    const double within = std::count_if(worst.begin(), worst.end(), [](double w) { return w <= kDeg; }) /
                          static_cast<double>(draws);
    std::printf("ideal views, corner noise %.3f px per coordinate (%s): worst pair median %.2f deg, p95 %.2f deg, "
                "within 1 deg in %.0f%% of %d draws\n",
                sigma, sigma == corner_sigma ? "the calibration's residual" : "half of it", worst[draws / 2] / kDeg,
                worst[draws * 95 / 100] / kDeg, 100.0 * within, draws);
    if (sigma == corner_sigma) {
      EXPECT_GT(corner_sigma, 0.1);  // px: the images' corners are not better than this
      EXPECT_GT(worst[draws / 2], 0.8 * kDeg);
      EXPECT_LT(within, 0.75);
    }
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
