// Radial lines in rendered omnicamera images (the simulator's
// OmniCameraRenderer) found at the azimuths of the world's vertical edges,
// with the robot's heading and the camera's mount accounted for.

#include "tag_amcl/features/vertical_edge_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "feature_test_scenes.h"
#include "omni_test_world.h"

namespace tag_amcl {
namespace {

using testing::Deg;

struct Rendered {
  cv::Mat image;
  std::vector<testing::VisibleEdge> expected;  // azimuths in base_link axes, from the camera
};

Rendered Render(const World& world, const Pose2& base, const Pose2& omnicam_in_base, uint64_t seed) {
  const OmniCameraCalibration c = LoadOmniCameraCalibration(testing::OmniCalibrationFile());
  const Eigen::Isometry3d mount =
      Pose3{omnicam_in_base.x, omnicam_in_base.y, 0.6, 0.0, 0.0, omnicam_in_base.yaw}.toIsometry();
  OmniCameraRenderer renderer(OmniCameraRenderParams{}, c, mount, world);
  Rng rng(seed);
  Rendered r;
  renderer.render(base, &rng, &r.image);
  const Pose2 eye = base * omnicam_in_base;
  r.expected = testing::VisibleEdges(world, eye);
  for (auto& e : r.expected) e.azimuth = NormalizeAngle(e.azimuth + omnicam_in_base.yaw);
  return r;
}

void ExpectEdgesFound(const Pose2& base, const Pose2& omnicam_in_base) {
  const auto world = testing::PillarDoorWorld();
  const Rendered r = Render(*world, base, omnicam_in_base, 8);
  ASSERT_GE(r.expected.size(), 7u);  // 4 room corners, >= 1 pillar corner, 2 door jambs
  const OmniCameraModel model(LoadOmniCameraCalibration(testing::OmniCalibrationFile()));
  VerticalEdgeDetector detector(VerticalEdgeDetectorParams{}, model, omnicam_in_base);
  std::vector<VerticalEdgeBearing> found;
  detector.detect(r.image, &found);
  for (const auto& e : r.expected) {
    double best = 1e9;
    for (const VerticalEdgeBearing& f : found) best = std::min(best, std::fabs(AngleDiff(f.azimuth, e.azimuth)));
    EXPECT_LE(Deg(best), 0.5) << "no edge found within 0.5 deg of the vertical edge at (" << e.x << ", " << e.y
                              << "), azimuth " << Deg(e.azimuth) << " deg, " << e.range << " m";
    std::printf("[ edges    ] edge at %8.3f deg, %.2f m: nearest detection %.3f deg away\n", Deg(e.azimuth),
                e.range, Deg(best));
  }
  // Nothing where the world has no vertical edge.
  for (const VerticalEdgeBearing& f : found) {
    double best = 1e9;
    for (const auto& e : r.expected) best = std::min(best, std::fabs(AngleDiff(f.azimuth, e.azimuth)));
    EXPECT_LE(Deg(best), 0.5) << "a detection at " << Deg(f.azimuth) << " deg (confidence " << f.confidence
                              << ") has no vertical edge";
    EXPECT_GE(f.confidence, detector.params().min_confidence);
    EXPECT_LE(f.confidence, 1.0);
  }
}

TEST(VerticalEdgeDetectorTest, FindsTheVerticalEdgesAtTheirAzimuths) {
  ExpectEdgesFound(Pose2(2.5, 2.0, 0.3), Pose2());
}

TEST(VerticalEdgeDetectorTest, FollowsTheRobotsHeadingAndTheCameraMount) {
  ExpectEdgesFound(Pose2(3.1, 2.6, -2.2), Pose2(0.1, -0.05, 0.4));
}

TEST(VerticalEdgeDetectorTest, ColourImagesGiveTheSameEdges) {
  const auto world = testing::PillarDoorWorld();
  const Rendered r = Render(*world, Pose2(2.0, 1.5, 1.0), Pose2(), 3);
  cv::Mat bgr;
  cv::cvtColor(r.image, bgr, cv::COLOR_GRAY2BGR);
  const OmniCameraModel model(LoadOmniCameraCalibration(testing::OmniCalibrationFile()));
  VerticalEdgeDetector detector(VerticalEdgeDetectorParams{}, model, Pose2());
  std::vector<VerticalEdgeBearing> from_mono, from_bgr;
  detector.detect(r.image, &from_mono);
  detector.detect(bgr, &from_bgr);
  ASSERT_EQ(from_mono.size(), from_bgr.size());
  ASSERT_FALSE(from_mono.empty());
  for (size_t k = 0; k < from_mono.size(); ++k) EXPECT_NEAR(from_mono[k].azimuth, from_bgr[k].azimuth, 1e-3);
}

TEST(VerticalEdgeDetectorTest, AUniformImageHasNoEdge) {
  const OmniCameraModel model(LoadOmniCameraCalibration(testing::OmniCalibrationFile()));
  VerticalEdgeDetector detector(VerticalEdgeDetectorParams{}, model, Pose2());
  cv::Mat image(480, 640, CV_8UC1, cv::Scalar(128));
  std::vector<VerticalEdgeBearing> edges;
  detector.detect(image, &edges);
  EXPECT_TRUE(edges.empty());
  // Concentric rings (the rim, the robot's disc, the floor's boundary) are not radial lines.
  cv::circle(image, cv::Point(320, 240), 120, cv::Scalar(20), 8);
  cv::circle(image, cv::Point(320, 240), 200, cv::Scalar(250), 5);
  detector.detect(image, &edges);
  EXPECT_TRUE(edges.empty()) << edges.size() << " edges in rings";
}

TEST(VerticalEdgeDetectorTest, WrongImagesAreRefused) {
  const OmniCameraModel model(LoadOmniCameraCalibration(testing::OmniCalibrationFile()));
  VerticalEdgeDetector detector(VerticalEdgeDetectorParams{}, model, Pose2());
  std::vector<VerticalEdgeBearing> edges;
  try {
    detector.detect(cv::Mat(240, 320, CV_8UC1, cv::Scalar(0)), &edges);
    FAIL() << "a 320x240 image was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "omnicamera image is 320x240, the calibration 640x480");
  }
  EXPECT_THROW(detector.detect(cv::Mat(480, 640, CV_32FC1, cv::Scalar(0)), &edges), std::invalid_argument);
  VerticalEdgeDetectorParams bad;
  bad.min_elevation = 0.5;
  bad.max_elevation = 0.1;
  EXPECT_THROW(VerticalEdgeDetector(bad, model, Pose2()), std::invalid_argument);
  EXPECT_EQ(ValidateVerticalEdgeDetectorParams(bad).at(0), "edges.min_elevation (0.5) must be < max_elevation (0.1)");
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
