// TagPoseEstimator on rendered raw C920 frames (plumb_bob distortion) with
// tags at known poses, on corners projected exactly through each supported
// distortion model, and its refusals; ObserveTagInBase against the truth.

#include "tag_amcl/tags/tag_pose_estimator.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/tags/apriltag_detector.h"
#include "unit/tags/rendered_tag_scene.h"

namespace tag_amcl {
namespace {

const double kDeg = M_PI / 180.0;

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

// Corners of a tag of edge `size` at `tag_in_camera`, projected through the
// calibration's full model, in the detection's corner order.
TagDetection ProjectedDetection(const CameraCalibration& c, const Eigen::Isometry3d& tag_in_camera, double size) {
  const double h = size / 2.0;
  const Eigen::Vector3d in_tag[4] = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  std::vector<cv::Point3d> points;
  for (const Eigen::Vector3d& p : in_tag) {
    const Eigen::Vector3d q = tag_in_camera * p;
    points.emplace_back(q.x(), q.y(), q.z());
  }
  cv::Matx33d K;
  cv::eigen2cv(c.K, K);
  std::vector<cv::Point2d> pixels;
  if (c.distortion_model == "equidistant") {
    cv::fisheye::projectPoints(points, pixels, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, c.D);
  } else {
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, c.D, pixels);
  }
  TagDetection d;
  d.id = 4;
  d.family = "tag36h11";
  for (int k = 0; k < 4; ++k) d.corners[k] = Eigen::Vector2d(pixels[k].x, pixels[k].y);
  d.center = (d.corners[0] + d.corners[2]) / 2.0;
  return d;
}

// A tag 1.8 m ahead, 0.5 m left, 0.2 m up, turned 25 deg about its vertical.
Eigen::Isometry3d SomeTagInCamera() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  // Tag frame (x right, y up, z out of the face towards the camera) in the
  // optical frame (x right, y down, z forward), turned about the tag's y.
  Eigen::Matrix3d facing;
  facing << 1, 0, 0,  //
      0, -1, 0,       //
      0, 0, -1;
  t.linear() = facing * Eigen::AngleAxisd(25 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(-0.5, -0.2, 1.8);
  return t;
}

TEST(TagPoseEstimatorTest, ExactCornersGiveTheExactPoseForEveryDistortionModel) {
  CameraCalibration c = LoadCameraCalibration(testing::C920Calibration720());
  struct Model {
    std::string name;
    std::vector<double> D;
  };
  const std::vector<Model> models = {
      {"plumb_bob", {0.092, -0.201, 0.0006, -0.0009, 0.01}},
      {"rational_polynomial", {0.092, -0.201, 0.0006, -0.0009, 0.01, 0.02, -0.01, 0.005}},
      {"equidistant", {0.05, -0.02, 0.01, -0.003}},
      {"none", {}},
  };
  const Eigen::Isometry3d truth = SomeTagInCamera();
  for (const Model& m : models) {
    c.distortion_model = m.name;
    c.D = m.D;
    const TagPoseEstimator estimator(c);
    Eigen::Isometry3d estimated;
    double reprojection = -1.0;
    std::string why;
    ASSERT_TRUE(estimator.estimate(ProjectedDetection(c, truth, 0.16), 0.16, &estimated, &reprojection, &why))
        << m.name << ": " << why;
    EXPECT_LT((estimated.translation() - truth.translation()).norm(), 1e-6) << m.name;
    EXPECT_LT(AngleBetween(estimated.linear(), truth.linear()), 1e-6) << m.name;
    EXPECT_LT(reprojection, 1e-5) << m.name;
  }
}

// The pose of a tag at a known place in a rendered raw frame: position
// within 1 cm at 2 m, orientation within 2 deg.
TEST(TagPoseEstimatorTest, RecoversRenderedTagPoseAtTwoMetres) {
  // Two tags on stands 0.3 m in front of the wall, turned 0.2 and -0.3 rad.
  testing::RenderedTagScene scene({testing::Tag(2, Pose3{0.3, 0.6, 0.8, 0.0, 0.0, 0.2}),
                                   testing::Tag(5, Pose3{0.3, -0.4, 0.3, 0.0, 0.0, -0.3})});
  const Pose2 base(2.3 - 0.1, 0.0, M_PI);  // the camera 2 m from the tags
  AprilTagDetector detector{AprilTagDetectorParams{}};
  detector.setCalibration(scene.calibration());
  const TagPoseEstimator estimator(scene.calibration());
  for (uint64_t seed : {1, 2, 3}) {
    const std::vector<TagDetection> detections = detector.detect(scene.render(base, seed));
    ASSERT_EQ(detections.size(), 2u);
    for (const TagDetection& d : detections) {
      const size_t index = d.id == 2 ? 0 : 1;
      const Eigen::Isometry3d truth = scene.tagInCamera(index, base);
      Eigen::Isometry3d estimated;
      double reprojection = 0.0;
      std::string why;
      ASSERT_TRUE(estimator.estimate(d, 0.16, &estimated, &reprojection, &why)) << why;
      const double position_error = (estimated.translation() - truth.translation()).norm();
      EXPECT_LT(position_error, 0.01) << "tag " << d.id << " seed " << seed;
      EXPECT_LT(AngleBetween(estimated.linear(), truth.linear()), 2.0 * kDeg) << "tag " << d.id;
      EXPECT_LT(reprojection, 0.5);
    }
  }
}

// Skipping the undistortion (treating the raw C920 corners as pinhole ones)
// must cost accuracy, or the test does not prove the estimator undistorts.
TEST(TagPoseEstimatorTest, UndistortionMatters) {
  // A tag near the image corner, where the C920's distortion is largest.
  testing::RenderedTagScene scene({testing::Tag(1, Pose3{0.0, 1.0, 0.95, 0.0, 0.0, 0.0})});
  const Pose2 base(2.0 + 0.1, 0.0, M_PI);  // the camera 2 m from the wall
  AprilTagDetector detector{AprilTagDetectorParams{}};
  detector.setCalibration(scene.calibration());
  const std::vector<TagDetection> detections = detector.detect(scene.render(base, 1));
  ASSERT_EQ(detections.size(), 1u);
  const Eigen::Isometry3d truth = scene.tagInCamera(0, base);
  CameraCalibration pinhole = scene.calibration();
  pinhole.distortion_model = "none";
  pinhole.D.clear();
  Eigen::Isometry3d with, without;
  double reprojection_with = 0.0, reprojection_without = 0.0;
  ASSERT_TRUE(TagPoseEstimator(scene.calibration()).estimate(detections[0], 0.16, &with, &reprojection_with, nullptr));
  ASSERT_TRUE(TagPoseEstimator(pinhole).estimate(detections[0], 0.16, &without, &reprojection_without, nullptr));
  const double error_with = (with.translation() - truth.translation()).norm();
  const double error_without = (without.translation() - truth.translation()).norm();
  std::printf("tag near the image corner: position error %.1f mm undistorted, %.1f mm without undistortion\n",
              error_with * 1e3, error_without * 1e3);
  EXPECT_LT(error_with, 0.01);
  EXPECT_GT(error_without, 0.01);  // measured 15 mm: beyond the 1 cm the estimator must meet
  EXPECT_GT(error_without, 4.0 * error_with);
}

// libapriltag's corner order is what the tag frame assumes: the corners
// shifted by one give the tag rolled by 90 deg about its normal, and the
// mirrored order (clockwise) is refused.
TEST(TagPoseEstimatorTest, CornerOrder) {
  const CameraCalibration c = LoadCameraCalibration(testing::C920Calibration720());
  const TagPoseEstimator estimator(c);
  const Eigen::Isometry3d truth = SomeTagInCamera();
  const TagDetection d = ProjectedDetection(c, truth, 0.16);
  TagDetection shifted = d;
  for (int k = 0; k < 4; ++k) shifted.corners[k] = d.corners[(k + 1) % 4];
  Eigen::Isometry3d estimated;
  ASSERT_TRUE(estimator.estimate(shifted, 0.16, &estimated, nullptr, nullptr));
  // Corner k of `shifted` is corner k+1 of the tag: the estimated frame is the
  // true one turned by 90 deg about its z (Rz(90) takes corner k to k+1).
  const Eigen::Matrix3d expected =
      truth.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT(AngleBetween(estimated.linear(), expected), 1e-6);
  EXPECT_LT((estimated.translation() - truth.translation()).norm(), 1e-6);

  TagDetection mirrored = d;
  std::swap(mirrored.corners[1], mirrored.corners[3]);
  std::string why;
  EXPECT_FALSE(estimator.estimate(mirrored, 0.16, &estimated, nullptr, &why));
  EXPECT_NE(why.find("clockwise"), std::string::npos) << why;
}

TEST(TagPoseEstimatorTest, RefusesBadInput) {
  const CameraCalibration c = LoadCameraCalibration(testing::C920Calibration720());
  const TagPoseEstimator estimator(c);
  const TagDetection good = ProjectedDetection(c, SomeTagInCamera(), 0.16);
  Eigen::Isometry3d pose;
  std::string why;
  ASSERT_TRUE(estimator.estimate(good, 0.16, &pose, nullptr, &why)) << why;

  TagDetection nan_corner = good;
  nan_corner.corners[2].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(estimator.estimate(nan_corner, 0.16, &pose, nullptr, &why));
  EXPECT_NE(why.find("not finite"), std::string::npos) << why;
  TagDetection inf_corner = good;
  inf_corner.corners[0].y() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(estimator.estimate(inf_corner, 0.16, &pose, nullptr, &why));

  TagDetection collapsed = good;
  for (auto& p : collapsed.corners) p = good.corners[0];
  EXPECT_FALSE(estimator.estimate(collapsed, 0.16, &pose, nullptr, &why));
  EXPECT_NE(why.find("shorter than 1 px"), std::string::npos) << why;
  TagDetection collinear = good;
  for (int k = 0; k < 4; ++k) collinear.corners[k] = Eigen::Vector2d(100.0 + 20.0 * k, 200.0);
  EXPECT_FALSE(estimator.estimate(collinear, 0.16, &pose, nullptr, &why));
  TagDetection crossed = good;
  std::swap(crossed.corners[1], crossed.corners[2]);
  EXPECT_FALSE(estimator.estimate(crossed, 0.16, &pose, nullptr, &why));

  EXPECT_FALSE(estimator.estimate(good, 0.0, &pose, nullptr, &why));
  EXPECT_NE(why.find("tag size (0) must be > 0"), std::string::npos) << why;
  EXPECT_FALSE(estimator.estimate(good, -0.16, &pose, nullptr, &why));
  EXPECT_FALSE(estimator.estimate(good, std::numeric_limits<double>::quiet_NaN(), &pose, nullptr, &why));
  // Null outputs are allowed.
  EXPECT_TRUE(estimator.estimate(good, 0.16, nullptr, nullptr, nullptr));

  CameraCalibration bad = c;
  bad.distortion_model = "kannala_brandt";
  EXPECT_THROW(TagPoseEstimator{bad}, std::invalid_argument);
  bad = c;
  bad.D.assign(9, 0.0);
  EXPECT_THROW(TagPoseEstimator{bad}, std::invalid_argument);
}

// ObserveTagInBase on a rendered frame: centre, floor position, normal yaw
// and incidence against the truth.
TEST(ObserveTagInBaseTest, RenderedTagSeenObliquely) {
  // A tag on a stand 0.5 m off the wall, its face turned 25 deg from +x,
  // away from the robot: seen at about 45 deg incidence.
  testing::RenderedTagScene scene({testing::Tag(8, Pose3{0.5, -0.4, 0.5, 0.0, 0.0, -25 * kDeg})});
  const Pose2 base(2.6, 0.3, M_PI + 0.15);
  AprilTagDetector detector{AprilTagDetectorParams{}};
  detector.setCalibration(scene.calibration());
  const auto detections = detector.detect(scene.render(base, 4));
  ASSERT_EQ(detections.size(), 1u);
  Eigen::Isometry3d tag_in_camera;
  ASSERT_TRUE(TagPoseEstimator(scene.calibration()).estimate(detections[0], 0.16, &tag_in_camera, nullptr, nullptr));
  const TagObservation o = ObserveTagInBase(detections[0], tag_in_camera, testing::C920OpticalInBase());
  EXPECT_EQ(o.id, 8);
  EXPECT_EQ(o.family, "tag36h11");

  const Eigen::Isometry3d truth_in_base = ToIsometry3(base).inverse() * scene.world().tags()[0].tag_in_map;
  EXPECT_LT((o.center_in_base - truth_in_base.translation()).norm(), 0.02);
  EXPECT_NEAR(o.center_in_base.z(), 0.5, 0.01);
  EXPECT_EQ(o.position_in_base, o.center_in_base.head<2>());
  const double true_normal_yaw = NormalizeAngle(-25 * kDeg - base.yaw);
  EXPECT_NEAR(NormalizeAngle(o.normal_yaw_in_base - true_normal_yaw), 0.0, 2.0 * kDeg);
  // True incidence: the normal against the direction from the tag to the camera.
  const Eigen::Vector3d camera_in_base = testing::C920OpticalInBase().translation();
  const Eigen::Vector3d to_camera = (camera_in_base - truth_in_base.translation()).normalized();
  const double true_incidence = std::acos(truth_in_base.linear().col(2).dot(to_camera));
  EXPECT_GT(true_incidence, 30 * kDeg);
  EXPECT_NEAR(o.incidence, true_incidence, 2.0 * kDeg);
}

// Hand-built: a tag 3 m straight ahead of the camera, facing it.
TEST(ObserveTagInBaseTest, HeadOnTagByHand) {
  Eigen::Isometry3d tag_in_camera = Eigen::Isometry3d::Identity();
  tag_in_camera.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // z out of the face, towards the camera
  tag_in_camera.translation() = Eigen::Vector3d(0.0, 0.0, 3.0);
  TagDetection d;
  d.id = 11;
  d.family = "tag25h9";
  const TagObservation o = ObserveTagInBase(d, tag_in_camera, testing::C920OpticalInBase());
  EXPECT_EQ(o.id, 11);
  EXPECT_EQ(o.family, "tag25h9");
  EXPECT_NEAR(o.center_in_base.x(), 3.1, 1e-12);
  EXPECT_NEAR(o.center_in_base.y(), 0.0, 1e-12);
  EXPECT_NEAR(o.center_in_base.z(), 0.45, 1e-12);
  EXPECT_NEAR(o.range(), 3.1, 1e-12);
  EXPECT_NEAR(std::abs(o.normal_yaw_in_base), M_PI, 1e-12);  // the normal points back at the robot
  EXPECT_NEAR(o.incidence, 0.0, 1e-7);
  // Turned 40 deg about its vertical axis (the tag's y).
  tag_in_camera.linear() = tag_in_camera.linear() * Eigen::AngleAxisd(40 * kDeg, Eigen::Vector3d::UnitY());
  const TagObservation turned = ObserveTagInBase(d, tag_in_camera, testing::C920OpticalInBase());
  EXPECT_NEAR(turned.incidence, 40 * kDeg, 1e-9);
  EXPECT_NEAR(std::abs(NormalizeAngle(turned.normal_yaw_in_base - M_PI)), 40 * kDeg, 1e-9);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
