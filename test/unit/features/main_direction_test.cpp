// The heading error recovered from the histogram of main directions (Fig.
// 7-8): noisy scans of a room turned by 17 degrees with a wall stub at
// another angle, the estimate's heading off by up to 25 degrees.

#include "tag_amcl/features/main_direction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "feature_test_scenes.h"
#include "tag_amcl/features/hough_line_extractor.h"

namespace tag_amcl {
namespace {

using testing::Deg;
using testing::TiltedRoom;
using testing::Wall;

// The walls as a feature map (their true lines, seen from inside the room).
FeatureMap WallMap(const std::vector<Wall>& walls, const Eigen::Vector2d& inside) {
  std::vector<LineSegment> lines;
  for (const Wall& w : walls) lines.push_back(testing::TrueLine(w, Pose2(inside.x(), inside.y(), 0.0)));
  for (LineSegment& l : lines) l = TransformLine(l, Pose2(inside.x(), inside.y(), 0.0));
  return FeatureMap(FeatureGrid{Pose2(-10, -10, 0), 1.0, 30, 30, 1}, lines, {});
}

std::vector<LineSegment> ScanLines(const std::vector<Wall>& walls, const Pose2& base, Rng* rng) {
  LinePointSet points;
  ScanToLinePoints(testing::ScanWalls(walls, base, testing::S300{}, rng), ScanPointParams{}, &points);
  HoughLineExtractor extractor(HoughLineExtractorParams{});
  std::vector<LineSegment> lines;
  extractor.extract(points, &lines);
  return lines;
}

void ExpectOffsetsRecovered(const MainDirectionParams& params) {
  const std::vector<Wall> walls = TiltedRoom();
  const FeatureMap map = WallMap(walls, {4.0, 1.5});
  MainDirectionEstimator estimator(params, map);
  Rng rng(4);
  double worst = 0.0;
  for (double error_deg : {-25.0, -7.3, -0.4, 0.0, 3.0, 11.6, 25.0}) {
    for (const Pose2& truth : {Pose2(4.0, 1.5, 0.3), Pose2(3.0, 2.5, -2.0), Pose2(5.5, 1.2, 1.4)}) {
      const std::vector<LineSegment> lines = ScanLines(walls, truth, &rng);
      const Pose2 estimate(truth.x + 0.2, truth.y - 0.1, truth.yaw + error_deg * M_PI / 180.0);
      const HeadingCorrection h = estimator.estimate(lines, estimate);
      ASSERT_TRUE(h.valid) << "error " << error_deg << " deg: confidence " << h.confidence;
      const double residual = AngleDiff(estimate.yaw + h.offset, truth.yaw);
      EXPECT_LE(Deg(std::fabs(residual)), 0.5) << "heading error " << error_deg << " deg, offset " << Deg(h.offset);
      EXPECT_GT(h.confidence, 0.8);
      worst = std::max(worst, std::fabs(residual));
    }
  }
  std::printf("[ heading  ] period %.0f deg: worst residual heading error %.3f deg (errors up to 25 deg)\n",
              Deg(params.period), Deg(worst));
}

TEST(MainDirectionTest, RecoversTheHeadingErrorFoldedByAQuarterTurn) { ExpectOffsetsRecovered(MainDirectionParams{}); }

TEST(MainDirectionTest, RecoversTheHeadingErrorFoldedByAHalfTurn) {
  MainDirectionParams params;
  params.period = M_PI;
  ExpectOffsetsRecovered(params);
}

TEST(MainDirectionTest, ErrorsBeyondTheWindowAreNotClaimed) {
  const std::vector<Wall> walls = TiltedRoom();
  const FeatureMap map = WallMap(walls, {4.0, 1.5});
  MainDirectionEstimator estimator(MainDirectionParams{}, map);
  const Pose2 truth(4.0, 1.5, 0.3);
  const std::vector<LineSegment> lines = ScanLines(walls, truth, nullptr);
  // 38 deg: beyond max_offset (30); folded by 90 it would read as -52.
  const HeadingCorrection h = estimator.estimate(lines, Pose2(truth.x, truth.y, truth.yaw + 38.0 * M_PI / 180.0));
  EXPECT_FALSE(h.valid) << "offset " << Deg(h.offset) << " confidence " << h.confidence;
  // No lines: nothing to say.
  EXPECT_FALSE(estimator.estimate({}, truth).valid);
}

TEST(MainDirectionTest, HistogramPeaksAtTheFoldedOrientations) {
  const FeatureMap map(FeatureGrid{Pose2(), 1.0, 2, 2, 1}, {}, {});
  MainDirectionEstimator estimator(MainDirectionParams{}, map);
  LineSegment a;
  a.alpha = 0.2;
  a.start = {0, 0};
  a.end = {0, 3};
  LineSegment b = a;
  b.alpha = NormalizeAngle(0.2 + M_PI / 2 + M_PI);  // perpendicular, seen from the other side
  std::vector<double> h;
  estimator.histogram({a, b}, 0.0, &h);
  const int peak = static_cast<int>(std::max_element(h.begin(), h.end()) - h.begin());
  const double bin = (M_PI / 2) / estimator.bins();
  EXPECT_NEAR((peak + 0.5) * bin, 0.2, bin);
  EXPECT_NEAR(h[peak], 2 * 3.0, 0.1);  // both walls, 3 m each, on the same bin
}

TEST(MainDirectionTest, BadParametersAreNamed) {
  MainDirectionParams p;
  p.max_offset = 50.0 * M_PI / 180.0;
  const std::vector<std::string> errors = ValidateMainDirectionParams(p);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].rfind("main_direction.max_offset (0.872665) must be < period / 2 (0.785398)", 0), 0u)
      << errors[0];
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
