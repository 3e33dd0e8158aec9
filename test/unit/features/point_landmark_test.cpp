// Point landmarks: an edge bearing met with a laser line, by hand and with
// its propagated covariance; and end to end, from a simulated S300 scan and
// a rendered omnicamera image of a world with corners, a pillar and a door,
// the points within 2 cm of the world's vertical edges.

#include "tag_amcl/features/point_landmark.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "feature_test_scenes.h"
#include "omni_test_world.h"
#include "tag_amcl/features/landmark_extractor.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "testing/simulated_laser.h"

namespace tag_amcl {
namespace {

LineSegment Wall(double alpha, double c, double t0, double t1) {
  LineSegment l;
  l.alpha = alpha;
  l.c = c;
  l.start = c * l.normal() + t0 * l.direction();
  l.end = c * l.normal() + t1 * l.direction();
  l.var_alpha = 1e-5;
  l.var_c = 4e-6;
  l.cov_alpha_c = 1e-6;
  return l;
}

VerticalEdgeBearing Bearing(double azimuth) {
  VerticalEdgeBearing b;
  b.azimuth = azimuth;
  b.confidence = 0.8;
  return b;
}

TEST(PointLandmarkTest, BearingMeetsLineByHand) {
  // Camera at (0.1, 0); bearing 45 deg; wall x = 2 (normal +x): the point is (2, 1.9).
  const std::vector<LineSegment> lines = {Wall(0.0, 2.0, -5.0, 5.0)};
  std::vector<PointLandmark> points;
  IntersectEdgesWithLines({Bearing(M_PI / 4)}, 0.1, 0.0, lines, PointLandmarkParams{}, &points);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].position.x(), 2.0, 1e-12);
  EXPECT_NEAR(points[0].position.y(), 1.9, 1e-12);
  EXPECT_EQ(points[0].edge_index, 0);
  EXPECT_EQ(points[0].line_index, 0);
  EXPECT_DOUBLE_EQ(points[0].confidence, 0.8);
}

TEST(PointLandmarkTest, CovarianceIsTheFirstOrderPropagation) {
  const PointLandmarkParams params;
  const LineSegment wall = Wall(0.3, 2.5, -4.0, 4.0);
  const double cam_x = 0.05, cam_y = -0.1, azimuth = 0.9;
  auto point = [&](double da, double dalpha, double dc) {
    LineSegment l = wall;
    l.alpha += dalpha;
    l.c += dc;
    std::vector<PointLandmark> out;
    IntersectEdgesWithLines({Bearing(azimuth + da)}, cam_x, cam_y, {l}, params, &out);
    EXPECT_EQ(out.size(), 1u);
    return out.empty() ? Eigen::Vector2d(0, 0) : out[0].position;
  };
  const double h = 1e-7;
  Eigen::Matrix<double, 2, 3> j;
  j.col(0) = (point(h, 0, 0) - point(-h, 0, 0)) / (2 * h);
  j.col(1) = (point(0, h, 0) - point(0, -h, 0)) / (2 * h);
  j.col(2) = (point(0, 0, h) - point(0, 0, -h)) / (2 * h);
  Eigen::Matrix3d in = Eigen::Matrix3d::Zero();
  in(0, 0) = params.bearing_sigma * params.bearing_sigma;
  in(1, 1) = wall.var_alpha;
  in(2, 2) = wall.var_c;
  in(1, 2) = in(2, 1) = wall.cov_alpha_c;
  const Eigen::Matrix2d expected = j * in * j.transpose();
  std::vector<PointLandmark> out;
  IntersectEdgesWithLines({Bearing(azimuth)}, cam_x, cam_y, {wall}, params, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_LT((out[0].covariance - expected).norm(), 1e-6 * expected.norm()) << out[0].covariance << "\n" << expected;
}

TEST(PointLandmarkTest, NearestWallInsideItsSegmentWins) {
  // Two walls ahead; the near one ends before the ray, the far one is hit.
  const std::vector<LineSegment> lines = {Wall(0.0, 1.0, -0.5, 0.2), Wall(0.0, 3.0, -5.0, 5.0)};
  std::vector<PointLandmark> points;
  // Bearing 30 deg meets x = 1 at y = 0.577 (beyond the near segment's 0.2 + 0.1 margin).
  IntersectEdgesWithLines({Bearing(M_PI / 6)}, 0.0, 0.0, lines, PointLandmarkParams{}, &points);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].line_index, 1);
  EXPECT_NEAR(points[0].position.x(), 3.0, 1e-12);
  // Within the margin of the near segment's end: the near wall (a corner's
  // edge). At 1 m and incidence cos 0.97 the 1.5 deg margin is 2.7 cm.
  IntersectEdgesWithLines({Bearing(std::atan2(0.22, 1.0))}, 0.0, 0.0, lines, PointLandmarkParams{}, &points);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].line_index, 0);
  // Behind the camera, or grazing: nothing.
  IntersectEdgesWithLines({Bearing(M_PI), Bearing(M_PI / 2 - 0.05)}, 0.0, 0.0, lines, PointLandmarkParams{}, &points);
  EXPECT_TRUE(points.empty());
}

TEST(PointLandmarkTest, AnEdgeOnSomethingNearerThanTheLineGivesNoPoint) {
  // A wall x = 3 seen, and scan points of a small box at x = 1.5 on the ray
  // that gave no line: the edge is the box's, not a point on the wall.
  const std::vector<LineSegment> lines = {Wall(0.0, 3.0, -5.0, 5.0)};
  LinePointSet scan;
  for (int k = -3; k <= 3; ++k) scan.add(1.5, 0.5 + 0.01 * k, 1.0, 0.0, 0.01);
  std::vector<PointLandmark> points;
  const double towards_box = std::atan2(0.5, 1.5);
  IntersectEdgesWithLines({Bearing(towards_box)}, 0.0, 0.0, lines, PointLandmarkParams{}, &points, &scan);
  EXPECT_TRUE(points.empty());
  // Without the points (or away from the box) the wall gives the point.
  IntersectEdgesWithLines({Bearing(towards_box)}, 0.0, 0.0, lines, PointLandmarkParams{}, &points);
  EXPECT_EQ(points.size(), 1u);
  IntersectEdgesWithLines({Bearing(towards_box + 0.1)}, 0.0, 0.0, lines, PointLandmarkParams{}, &points, &scan);
  EXPECT_EQ(points.size(), 1u);
}

TEST(PointLandmarkTest, WithoutACameraOrAFrameOnlyLines) {
  const auto world = testing::PillarDoorWorld();
  LaserSimParams laser_params;
  const LaserSimulator laser(laser_params, *world);
  const LaserScan scan = testing::LaserScanFrom(laser, Pose2(2.5, 2.0, 0.3), nullptr);
  LandmarkExtractor lines_only(LandmarkExtractorParams{});
  EXPECT_FALSE(lines_only.hasCamera());
  LandmarkObservation obs;
  lines_only.extract(scan, nullptr, &obs);
  EXPECT_GE(obs.lines.size(), 4u);
  EXPECT_TRUE(obs.edges.empty());
  EXPECT_TRUE(obs.points.empty());
  const OmniCameraModel model(LoadOmniCameraCalibration(testing::OmniCalibrationFile()));
  LandmarkExtractor with_camera(LandmarkExtractorParams{}, &model);
  const cv::Mat no_frame;
  with_camera.extract(scan, &no_frame, &obs);
  EXPECT_GE(obs.lines.size(), 4u);
  EXPECT_TRUE(obs.points.empty());
}

TEST(PointLandmarkTest, SimulatedScanAndImageGiveTheWorldsEdgesWithin2cm) {
  const auto world = testing::PillarDoorWorld();
  const OmniCameraCalibration calibration = LoadOmniCameraCalibration(testing::OmniCalibrationFile());
  const OmniCameraModel model(calibration);
  const Pose2 omnicam_in_base(0.0, 0.0, 0.0);
  OmniCameraRenderer renderer(OmniCameraRenderParams{}, calibration, Pose3{0, 0, 0.6, 0, 0, 0}.toIsometry(), *world);
  LaserSimParams laser_params;  // S300, 1 cm noise, clutter and dropouts
  const LaserSimulator laser(laser_params, *world);
  LandmarkExtractor extractor(LandmarkExtractorParams{}, &model, omnicam_in_base);
  Rng rng(21);
  int matched = 0, total = 0;
  double worst = 0.0;
  for (const Pose2& base : {Pose2(2.5, 2.0, 0.3), Pose2(1.5, 1.2, 2.0), Pose2(3.2, 2.9, -1.2), Pose2(5.0, 3.0, 3.0)}) {
    const LaserScan scan = testing::LaserScanFrom(laser, base, &rng);
    cv::Mat image;
    renderer.render(base, &rng, &image);
    LandmarkObservation obs;
    extractor.extract(scan, &image, &obs);
    // Every point lies on a world vertical edge (in base_link).
    const Pose2 map_to_base = base.inverse();
    for (const PointLandmark& p : obs.points) {
      double best = 1e9;
      for (const VerticalEdge& e : world->verticalEdges()) {
        Eigen::Vector2d q;
        map_to_base.transformPoint(e.x, e.y, &q.x(), &q.y());
        best = std::min(best, (q - p.position).norm());
      }
      EXPECT_LE(best, 0.02) << "point (" << p.position.transpose() << ") in base_link at pose (" << base.x << ", "
                            << base.y << ", " << base.yaw << ") is " << best << " m from any vertical edge";
      worst = std::max(worst, best);
      matched += best <= 0.02 ? 1 : 0;
      ++total;
    }
    // Most visible edges that stand on a seen wall give a point.
    const std::vector<testing::VisibleEdge> visible = testing::VisibleEdges(*world, base * omnicam_in_base);
    EXPECT_GE(obs.points.size(), visible.size() / 2) << obs.points.size() << " points for " << visible.size()
                                                      << " visible edges";
  }
  std::printf("[ points   ] %d of %d points within 2 cm of a vertical edge; worst %.1f mm\n", matched, total,
              1000 * worst);
  EXPECT_GE(total, 20);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
