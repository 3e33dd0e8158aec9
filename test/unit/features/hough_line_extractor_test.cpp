// Lines from synthetic S300 scans of known walls (any orientation, 1 cm
// range noise): every wall found, alpha within 0.2 deg and c within 5 mm;
// doorways split collinear walls; clutter gives no line; the spread of the
// parameters on long walls against the paper's 0.5 cm / 0.4 deg.

#include "tag_amcl/features/hough_line_extractor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "feature_test_scenes.h"
#include "tag_amcl/common/random.h"
#include "testing/validation_cases.h"

namespace tag_amcl {
namespace {

using testing::Deg;
using testing::S300;
using testing::TiltedRoom;
using testing::Wall;

// The extracted line matching a true one (same orientation within 2 deg, c within 5 cm), or nullptr.
const LineSegment* Match(const std::vector<LineSegment>& found, const LineSegment& truth) {
  const LineSegment* best = nullptr;
  double best_err = 1e9;
  for (const LineSegment& l : found) {
    const double da = std::fabs(AngleDiff(l.alpha, truth.alpha)), dc = std::fabs(l.c - truth.c);
    if (da > 2.0 * M_PI / 180.0 || dc > 0.05) continue;
    if (-l.length() < best_err) {  // the longest piece of the wall
      best_err = -l.length();
      best = &l;
    }
  }
  return best;
}

std::vector<LineSegment> Extract(const LaserScan& scan, const HoughLineExtractorParams& params = {}) {
  LinePointSet points;
  ScanToLinePoints(scan, ScanPointParams{}, &points);
  HoughLineExtractor extractor(params);
  std::vector<LineSegment> lines;
  extractor.extract(points, &lines);
  return lines;
}

TEST(HoughLineExtractorTest, RecoversKnownWallsFromNoisyScans) {
  const std::vector<Wall> walls = TiltedRoom();
  Rng rng(11);
  double worst_alpha = 0.0, worst_c = 0.0;
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    // Poses inside the room, various headings.
    const Pose2 base(3.0 + 0.1 * trial, 1.5 + 0.05 * trial, -1.0 + 0.37 * trial);
    const LaserScan scan = testing::ScanWalls(walls, base, S300{}, &rng);
    const std::vector<LineSegment> lines = Extract(scan);
    // What the laser really sees of each wall: the exact scan's points on it.
    LinePointSet seen;
    ScanToLinePoints(testing::ScanWalls(walls, base, S300{}, nullptr), ScanPointParams{}, &seen);
    for (size_t w = 0; w < walls.size(); ++w) {
      const LineSegment truth = testing::TrueLine(walls[w], base);
      // The longest unoccluded stretch (no gap > 0.3 m between its points).
      std::vector<double> along;
      for (size_t i = 0; i < seen.size(); ++i) {
        const Eigen::Vector2d p(seen.x[i], seen.y[i]);
        if (std::fabs(truth.signedDistance(p)) < 1e-6) along.push_back(p.dot(truth.direction()));
      }
      std::sort(along.begin(), along.end());
      double stretch = 0.0;
      int stretch_points = 0;
      for (size_t a = 0, b = 0; b < along.size(); ++b) {
        if (b > a && along[b] - along[b - 1] > 0.3) a = b;
        if (along[b] - along[a] > stretch) {
          stretch = along[b] - along[a];
          stretch_points = static_cast<int>(b - a + 1);
        }
      }
      // Long and dense enough for the tolerance to be several standard
      // deviations (sd(alpha) ~ sigma / sqrt(n L^2 / 12): ~0.07 deg here).
      if (stretch < 3.0 || stretch_points < 100) continue;
      const LineSegment* found = Match(lines, truth);
      ASSERT_NE(found, nullptr) << "trial " << trial << ": wall " << w << " (alpha " << Deg(truth.alpha)
                                << " deg, c " << truth.c << " m) not found among " << lines.size();
      const double ea = std::fabs(AngleDiff(found->alpha, truth.alpha)), ec = std::fabs(found->c - truth.c);
      EXPECT_LE(Deg(ea), 0.2) << "trial " << trial << " wall " << w << ": reported sd(alpha) "
                              << Deg(std::sqrt(found->var_alpha)) << " deg";
      EXPECT_LE(ec, 0.005) << "trial " << trial << " wall " << w << ": reported sd(c) "
                           << std::sqrt(found->var_c) << " m";
      worst_alpha = std::max(worst_alpha, ea);
      worst_c = std::max(worst_c, ec);
      ++checked;
    }
  }
  EXPECT_GE(checked, 40);
  std::printf("[ lines    ] %d wall sightings: worst |d alpha| %.3f deg, worst |d c| %.2f mm\n", checked,
              Deg(worst_alpha), 1000.0 * worst_c);
}

// sd(alpha), sd(c) of a long corridor wall over many noisy scans of `laser`.
void ExpectLongWallSpread(const S300& laser, const char* name) {
  // A corridor 2 m wide; the robot 0.8 m from the right wall, looking along it.
  const std::vector<Wall> walls = {{{-20, 0}, {20, 0}}, {{-20, 2}, {20, 2}}};
  const Pose2 base(0.0, 0.8, 0.05);
  Rng rng(5);
  const int trials = 300;
  double s_a = 0, s_aa = 0, s_c = 0, s_cc = 0, reported_a = 0, reported_c = 0;
  int n = 0;
  const LineSegment truth = testing::TrueLine(walls[0], base);
  for (int t = 0; t < trials; ++t) {
    const std::vector<LineSegment> lines = Extract(testing::ScanWalls(walls, base, laser, &rng));
    const LineSegment* l = Match(lines, truth);
    ASSERT_NE(l, nullptr);
    const double da = AngleDiff(l->alpha, truth.alpha), dc = l->c - truth.c;
    s_a += da;
    s_aa += da * da;
    s_c += dc;
    s_cc += dc * dc;
    reported_a += l->var_alpha;
    reported_c += l->var_c;
    ++n;
  }
  const double sd_a = std::sqrt(s_aa / n - std::pow(s_a / n, 2)), sd_c = std::sqrt(s_cc / n - std::pow(s_c / n, 2));
  std::printf("[ lines    ] long wall, %s, sigma 1 cm, points to 10 m, %d scans: sd(alpha) %.4f deg, "
              "sd(c) %.2f mm; reported %.4f deg, %.2f mm; bias %.4f deg, %.2f mm "
              "(paper, LMS200: <= 0.4 deg, <= 5 mm)\n",
              name, n, Deg(sd_a), 1000 * sd_c, Deg(std::sqrt(reported_a / n)), 1000 * std::sqrt(reported_c / n),
              Deg(s_a / n), 1000 * s_c / n);
  EXPECT_LT(Deg(sd_a), 0.4);
  EXPECT_LT(sd_c, 0.005);
  // The reported standard deviations describe the real spread (within 30 %).
  EXPECT_NEAR(std::sqrt(reported_a / n), sd_a, 0.3 * sd_a);
  EXPECT_NEAR(std::sqrt(reported_c / n), sd_c, 0.3 * sd_c);
}

TEST(HoughLineExtractorTest, SpreadOnLongWallsAgainstThePaper) {
  ExpectLongWallSpread(S300{}, "S300 270 deg / 0.5 deg");
  S300 lms200;  // the paper's SICK LMS 200: 180 deg in 1 deg steps
  lms200.angle_min = -M_PI / 2;
  lms200.angle_increment = M_PI / 180;
  lms200.beams = 181;
  lms200.laser_in_base = Pose2();
  ExpectLongWallSpread(lms200, "LMS200 180 deg / 1 deg");
}

TEST(HoughLineExtractorTest, DoorwaySplitsACollinearWall) {
  // A wall at y = 1.5 with a 0.9 m doorway at x in [1.0, 1.9]; a far wall behind the doorway.
  const std::vector<Wall> walls = {{{-6, 1.5}, {1.0, 1.5}}, {{1.9, 1.5}, {8, 1.5}}, {{2.0, 4.0}, {6.0, 4.0}}};
  const Pose2 base(0.0, 0.0, 0.0);
  const std::vector<LineSegment> lines = Extract(testing::ScanWalls(walls, base, S300{}, nullptr));
  std::vector<const LineSegment*> on_wall;
  for (const LineSegment& l : lines) {
    if (std::fabs(AngleDiff(l.alpha, M_PI / 2)) < 0.01 && std::fabs(l.c - 1.5) < 0.01) on_wall.push_back(&l);
  }
  ASSERT_EQ(on_wall.size(), 2u);
  // The jambs are where the segments end (within a beam spacing).
  double left_end = -1e9, right_start = 1e9;
  for (const LineSegment* l : on_wall) {
    const double x0 = std::min(l->start.x(), l->end.x()), x1 = std::max(l->start.x(), l->end.x());
    if (x1 < 1.45) left_end = x1;
    if (x0 > 1.45) right_start = x0;
  }
  EXPECT_NEAR(left_end, 1.0, 0.03);
  EXPECT_NEAR(right_start, 1.9, 0.03);
  // The wall behind the doorway is seen through it (c = 4 m).
  bool far = false;
  for (const LineSegment& l : lines) far |= std::fabs(l.c - 4.0) < 0.01 && l.length() > 0.3;
  EXPECT_TRUE(far);
}

TEST(HoughLineExtractorTest, ClutterGivesNoLine) {
  Rng rng(2);
  LinePointSet points;
  for (int k = 0; k < 150; ++k) {
    const double a = rng.uniform(-M_PI, M_PI);
    points.add(rng.uniform(-3, 3), rng.uniform(-3, 3), std::cos(a), std::sin(a), 0.02);
  }
  HoughLineExtractor extractor(HoughLineExtractorParams{});
  std::vector<LineSegment> lines;
  extractor.extract(points, &lines);
  EXPECT_TRUE(lines.empty()) << lines.size() << " lines in random points";
}

TEST(HoughLineExtractorTest, InliersAreReportedAndRepeatedCallsAgree) {
  const std::vector<Wall> walls = TiltedRoom();
  const LaserScan scan = testing::ScanWalls(walls, Pose2(4.0, 2.0, 0.4), S300{}, nullptr);
  LinePointSet points;
  ScanToLinePoints(scan, ScanPointParams{}, &points);
  HoughLineExtractor extractor(HoughLineExtractorParams{});
  std::vector<LineSegment> first, second;
  std::vector<std::vector<int>> inliers;
  extractor.extract(points, &first, &inliers);
  extractor.extract(points, &second);
  ASSERT_EQ(first.size(), second.size());
  ASSERT_EQ(inliers.size(), first.size());
  for (size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].alpha, second[k].alpha);
    EXPECT_EQ(static_cast<int>(inliers[k].size()), first[k].inlier_count);
    for (int i : inliers[k]) {
      EXPECT_LE(std::fabs(first[k].signedDistance({points.x[i], points.y[i]})), 0.04);
    }
  }
}

TEST(HoughLineExtractorTest, BadParametersAreNamed) {
  HoughLineExtractorParams p;
  p.rho_resolution = 0.0;
  p.min_points = 1;
  const std::vector<std::string> errors = ValidateHoughLineExtractorParams(p);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectErrorsAre(errors, {"lines.rho_resolution (0) must be > 0",
                                                              "lines.min_points (1) must be >= 2"}));
  EXPECT_THROW(HoughLineExtractor{p}, std::invalid_argument);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
