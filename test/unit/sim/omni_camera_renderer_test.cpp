// The omnicamera: its unified-model geometry, and rendered images in which
// the world's vertical edges (corners, a pillar, a painted door) are radial
// lines at their azimuths, found with a gradient-direction / azimuth
// histogram as a simple radial-line detector would.

#include "tag_amcl/sim/omni_camera_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "sim_test_worlds.h"
#include "unit/features/omni_test_world.h"

namespace tag_amcl {
namespace {

const std::string kOmniYaml = std::string(TAG_AMCL_SOURCE_DIR) + "/config/cameras/omnicam.yaml";

double Deg(double rad) { return rad * 180.0 / M_PI; }

TEST(OmniCameraModelTest, ShippedCalibrationLoadsAndRoundTrips) {
  const OmniCameraCalibration c = LoadOmniCameraCalibration(kOmniYaml);
  EXPECT_EQ(c.width, 640);
  EXPECT_DOUBLE_EQ(c.xi, 0.9);
  const OmniCameraModel model(c);
  for (double u = 90; u < 560; u += 37) {
    for (double v = 10; v < 470; v += 29) {
      if (!model.inAnnulus(u, v)) continue;
      Eigen::Vector3d ray;
      ASSERT_TRUE(model.unproject(u, v, &ray));
      EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
      Eigen::Vector2d back;
      ASSERT_TRUE(model.project(3.0 * ray, &back));
      EXPECT_NEAR(back.x(), u, 1e-9);
      EXPECT_NEAR(back.y(), v, 1e-9);
    }
  }
  // The horizon is the circle r = gamma / xi; down is the centre; forward is +u, left is -v.
  Eigen::Vector2d p;
  ASSERT_TRUE(model.project(Eigen::Vector3d(2, 0, 0), &p));
  EXPECT_NEAR(p.x(), 320.0 + 153.0 / 0.9, 1e-9);
  EXPECT_NEAR(p.y(), 240.0, 1e-9);
  ASSERT_TRUE(model.project(Eigen::Vector3d(0, 2, 0), &p));
  EXPECT_NEAR(p.y(), 240.0 - 153.0 / 0.9, 1e-9);
  ASSERT_TRUE(model.project(Eigen::Vector3d(0, 0, -1), &p));
  EXPECT_NEAR((p - Eigen::Vector2d(320, 240)).norm(), 0.0, 1e-9);
}

TEST(OmniCameraModelTest, VerticalLinesAreRadialLines) {
  const OmniCameraModel model(LoadOmniCameraCalibration(kOmniYaml));
  for (double a : {0.3, 1.9, -2.5}) {
    for (double z = -0.5; z <= 0.5; z += 0.1) {
      Eigen::Vector2d p;
      ASSERT_TRUE(model.project(Eigen::Vector3d(2.0 * std::cos(a), 2.0 * std::sin(a), z), &p));
      EXPECT_NEAR(model.azimuthOfPixel(p.x(), p.y()), a, 1e-12);
    }
  }
}

TEST(OmniCameraModelTest, MirrorMustAgreeWithTheModel) {
  OmniCameraCalibration c = LoadOmniCameraCalibration(kOmniYaml);
  c.xi = 0.8;
  const auto errors = ValidateOmniCameraCalibration(c);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("xi (0.8) disagrees with the mirror"), std::string::npos) << errors[0];
}

// A 6 m x 4 m room, a full-height pillar and a door painted on the north wall.
std::unique_ptr<World> EdgeWorld() { return testing::PillarDoorWorld(); }

TEST(WorldTest, VerticalEdgesAreCornersAndPaintBoundaries) {
  const auto world = EdgeWorld();
  int corners = 0, paint = 0;
  for (const VerticalEdge& e : world->verticalEdges()) {
    if (e.is_corner) {
      ++corners;
    } else {
      ++paint;
      EXPECT_TRUE(std::fabs(e.x - 1.0) < 1e-9 || std::fabs(e.x - 1.9) < 1e-9) << e.x;
      EXPECT_TRUE(std::fabs(e.y - 4.0) < 1e-9 || std::fabs(e.y - 4.2) < 1e-9) << e.y;
    }
    EXPECT_DOUBLE_EQ(e.height, 2.5);
  }
  EXPECT_EQ(corners, 4 + 4 + 4);  // room inside, room outside, pillar
  EXPECT_EQ(paint, 4);            // both door jambs, on both faces of the wall
}

// Azimuths (base frame) of the vertical edges the omnicamera at `eye` can see.
std::vector<double> VisibleEdgeAzimuths(const World& world, const Pose2& eye) {
  std::vector<double> out;
  for (const testing::VisibleEdge& e : testing::VisibleEdges(world, eye)) out.push_back(e.azimuth);
  return out;
}

// Radial lines: pixels of the outer ring (walls only, above the horizon)
// whose gradient is tangential vote for their azimuth, weighted by the
// gradient; peaks of the histogram, refined by a weighted mean.
struct RadialLine {
  double azimuth;  // rad
  double weight;
};
std::vector<RadialLine> FindRadialLines(const cv::Mat& image, const OmniCameraCalibration& c) {
  cv::Mat gray, gx, gy;
  image.convertTo(gray, CV_32F);
  cv::Sobel(gray, gx, CV_32F, 1, 0, 3);
  cv::Sobel(gray, gy, CV_32F, 0, 1, 3);
  constexpr int kBins = 3600;  // 0.1 degree
  std::vector<double> hist(kBins, 0.0), sum_a(kBins, 0.0);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const double du = u - c.cx, dv = v - c.cy, r = std::hypot(du, dv);
      if (r < 180.0 || r > c.r_max - 6.0) continue;
      const double g_u = gx.at<float>(v, u), g_v = gy.at<float>(v, u);
      const double mag = std::hypot(g_u, g_v);
      if (mag < 40.0) continue;
      if (std::fabs(g_u * du + g_v * dv) / (mag * r) > 0.25) continue;  // not tangential
      const double a = std::atan2(-dv, du);
      const int b = static_cast<int>((a + M_PI) / (2 * M_PI) * kBins) % kBins;
      hist[b] += mag;
      sum_a[b] += mag * a;
    }
  }
  double top = 0.0;
  for (double h : hist) top = std::max(top, h);
  std::vector<RadialLine> lines;
  for (int b = 0; b < kBins; ++b) {
    double window = 0.0;
    for (int k = -2; k <= 2; ++k) window = std::max(window, k == 0 ? 0.0 : hist[(b + k + kBins) % kBins]);
    if (hist[b] < 0.05 * top || hist[b] < window) continue;
    // Weighted mean azimuth over +-0.3 degree (unwrapped around the peak):
    // narrow, so two edges 0.8 degree apart stay two lines.
    const double centre = -M_PI + (b + 0.5) * 2 * M_PI / kBins;
    double w = 0.0, m = 0.0;
    for (int k = -3; k <= 3; ++k) {
      const int q = (b + k + kBins) % kBins;
      if (hist[q] == 0.0) continue;
      const double a = sum_a[q] / hist[q];
      w += hist[q];
      m += hist[q] * (centre + NormalizeAngle(a - centre));
    }
    lines.push_back({NormalizeAngle(m / w), w});
  }
  return lines;
}

void ExpectRadialLinesAtEdges(const Pose2& base, double yaw_mount) {
  const auto world = EdgeWorld();
  const OmniCameraCalibration c = LoadOmniCameraCalibration(kOmniYaml);
  OmniCameraRenderParams params;
  const Eigen::Isometry3d omnicam_in_base = Pose3{0.0, 0.0, 0.6, 0.0, 0.0, yaw_mount}.toIsometry();
  OmniCameraRenderer renderer(params, c, omnicam_in_base, *world);
  Rng rng(8);
  cv::Mat image;
  renderer.render(base, &rng, &image);
  const Pose2 eye = base * Pose2(0.0, 0.0, yaw_mount);
  const std::vector<double> expected = VisibleEdgeAzimuths(*world, eye);
  ASSERT_GE(expected.size(), 7u);  // 4 room corners, >= 1 pillar corner, 2 door jambs
  const std::vector<RadialLine> found = FindRadialLines(image, c);
  double top = 0.0;
  for (const RadialLine& l : found) top = std::max(top, l.weight);
  for (double a : expected) {
    double best = 1e9;
    for (const RadialLine& l : found) best = std::min(best, std::fabs(AngleDiff(l.azimuth, a)));
    EXPECT_LE(Deg(best), 0.5) << "no radial line within 0.5 deg of the edge at " << Deg(a) << " deg";
    std::printf("[ omnicam  ] edge at %8.3f deg: nearest radial line %.3f deg away\n", Deg(a), Deg(best));
  }
  // And no strong radial line where the world has no vertical edge.
  for (const RadialLine& l : found) {
    if (l.weight < 0.2 * top) continue;
    double best = 1e9;
    for (double a : expected) best = std::min(best, std::fabs(AngleDiff(l.azimuth, a)));
    EXPECT_LE(Deg(best), 0.5) << "a strong radial line at " << Deg(l.azimuth) << " deg has no edge";
  }
}

TEST(OmniCameraRendererTest, RadialLinesAtTheAzimuthsOfVerticalEdges) {
  ExpectRadialLinesAtEdges(Pose2(2.5, 2.0, 0.3), 0.0);
}

TEST(OmniCameraRendererTest, RadialLinesFollowTheRobotsHeadingAndTheMount) {
  ExpectRadialLinesAtEdges(Pose2(3.1, 2.6, -2.2), 0.4);
}

TEST(OmniCameraRendererTest, AnnulusOutsideIsDark) {
  const auto world = EdgeWorld();
  const OmniCameraCalibration c = LoadOmniCameraCalibration(kOmniYaml);
  OmniCameraRenderer renderer(OmniCameraRenderParams{}, c, Pose3{0, 0, 0.6, 0, 0, 0}.toIsometry(), *world);
  cv::Mat image;
  renderer.render(Pose2(2.5, 2.0, 0.0), nullptr, &image);
  EXPECT_EQ(image.at<uint8_t>(5, 5), 0);      // outside the mirror
  EXPECT_EQ(image.at<uint8_t>(240, 320), 40);  // the robot itself
  EXPECT_GT(image.at<uint8_t>(240, 320 + 120), 40);  // the floor
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
