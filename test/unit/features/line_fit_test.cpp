// Orthogonal regression in normal form (eq. 2): exact on exact points, the
// normal oriented by the points' facing, and the covariance it reports
// matching the spread of fits over many noisy draws.

#include "tag_amcl/features/line_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "tag_amcl/common/random.h"

namespace tag_amcl {
namespace {

// Points on x cos(alpha) + y sin(alpha) = c for t in [t0, t1], facing along the normal.
LinePointSet PointsOnLine(double alpha, double c, double t0, double t1, int n, double sigma, Rng* rng) {
  LinePointSet p;
  const Eigen::Vector2d nrm(std::cos(alpha), std::sin(alpha)), dir(-std::sin(alpha), std::cos(alpha));
  for (int k = 0; k < n; ++k) {
    const double t = t0 + (t1 - t0) * k / (n - 1);
    const Eigen::Vector2d q = c * nrm + t * dir + (rng ? rng->gaussian(sigma) : 0.0) * nrm;
    p.add(q.x(), q.y(), nrm.x(), nrm.y(), 0.01);
  }
  return p;
}

std::vector<int> All(const LinePointSet& p) {
  std::vector<int> idx(p.size());
  std::iota(idx.begin(), idx.end(), 0);
  return idx;
}

TEST(LineFitTest, ExactPointsGiveTheLine) {
  for (double alpha : {0.0, 0.7, 1.5707963, 2.9, -2.2, -0.4}) {
    const LinePointSet p = PointsOnLine(alpha, 2.5, -1.0, 3.0, 50, 0.0, nullptr);
    const std::vector<int> idx = All(p);
    LineSegment l;
    ASSERT_TRUE(FitLine(p, idx.data(), static_cast<int>(idx.size()), 0.0, &l));
    EXPECT_NEAR(AngleDiff(l.alpha, alpha), 0.0, 1e-12) << alpha;
    EXPECT_NEAR(l.c, 2.5, 1e-12);
    EXPECT_NEAR(l.length(), 4.0, 1e-9);
    EXPECT_NEAR(l.rms_residual, 0.0, 1e-12);
    EXPECT_EQ(l.inlier_count, 50);
    // Endpoints on the line, in the line's direction order.
    EXPECT_NEAR(l.signedDistance(l.start), 0.0, 1e-12);
    EXPECT_NEAR((l.end - l.start).normalized().dot(l.direction()), 1.0, 1e-12);
  }
}

TEST(LineFitTest, NormalFollowsTheFacing) {
  // The same points seen from the other side: the normal flips, c changes sign.
  LinePointSet p = PointsOnLine(0.3, 2.0, 0.0, 2.0, 20, 0.0, nullptr);
  for (size_t i = 0; i < p.size(); ++i) {
    p.facing_x[i] = -p.facing_x[i];
    p.facing_y[i] = -p.facing_y[i];
  }
  const std::vector<int> idx = All(p);
  LineSegment l;
  ASSERT_TRUE(FitLine(p, idx.data(), 20, 0.0, &l));
  EXPECT_NEAR(AngleDiff(l.alpha, 0.3 + M_PI), 0.0, 1e-12);
  EXPECT_NEAR(l.c, -2.0, 1e-12);
}

TEST(LineFitTest, DegenerateInputIsRefused) {
  LinePointSet p;
  LineSegment l;
  p.add(1.0, 1.0, 1.0, 0.0, 0.01);
  int one = 0;
  EXPECT_FALSE(FitLine(p, &one, 1, 0.0, &l));
  p.add(1.0, 1.0, 1.0, 0.0, 0.01);
  const int both[2] = {0, 1};
  EXPECT_FALSE(FitLine(p, both, 2, 0.0, &l));
}

TEST(LineFitTest, ReportedCovarianceMatchesTheSpreadOfFits) {
  // A 4 m wall seen off-centre (t in [1, 5]) so cov(alpha, c) is not zero.
  Rng rng(3);
  const double alpha = 0.9, c = 3.0, sigma = 0.01;
  const int trials = 2000;
  double sum_a = 0, sum_c = 0, sum_aa = 0, sum_cc = 0, sum_ac = 0;
  double rep_a = 0, rep_c = 0, rep_ac = 0;
  for (int t = 0; t < trials; ++t) {
    const LinePointSet p = PointsOnLine(alpha, c, 1.0, 5.0, 100, sigma, &rng);
    const std::vector<int> idx = All(p);
    LineSegment l;
    ASSERT_TRUE(FitLine(p, idx.data(), 100, 0.0, &l));
    const double da = AngleDiff(l.alpha, alpha), dc = l.c - c;
    sum_a += da;
    sum_c += dc;
    sum_aa += da * da;
    sum_cc += dc * dc;
    sum_ac += da * dc;
    rep_a += l.var_alpha;
    rep_c += l.var_c;
    rep_ac += l.cov_alpha_c;
  }
  const double var_a = sum_aa / trials - std::pow(sum_a / trials, 2);
  const double var_c = sum_cc / trials - std::pow(sum_c / trials, 2);
  const double cov = sum_ac / trials - (sum_a / trials) * (sum_c / trials);
  EXPECT_NEAR(std::sqrt(rep_a / trials), std::sqrt(var_a), 0.08 * std::sqrt(var_a));
  EXPECT_NEAR(std::sqrt(rep_c / trials), std::sqrt(var_c), 0.08 * std::sqrt(var_c));
  EXPECT_NEAR(rep_ac / trials, cov, 0.15 * std::fabs(cov));
  EXPECT_NEAR(sum_a / trials, 0.0, 3.0 * std::sqrt(var_a / trials));  // unbiased
  EXPECT_NEAR(sum_c / trials, 0.0, 3.0 * std::sqrt(var_c / trials));
}

TEST(LineFitTest, SigmaFloorBoundsTheVariance) {
  const LinePointSet p = PointsOnLine(0.0, 1.0, -1.0, 1.0, 21, 0.0, nullptr);
  const std::vector<int> idx = All(p);
  LineSegment l;
  ASSERT_TRUE(FitLine(p, idx.data(), 21, 0.005, &l));
  double s_tt = 0.0;
  for (size_t i = 0; i < p.size(); ++i) s_tt += p.y[i] * p.y[i];
  EXPECT_NEAR(l.var_alpha, 0.005 * 0.005 / s_tt, 1e-15);
  EXPECT_NEAR(l.var_c, 0.005 * 0.005 / 21, 1e-15);  // centroid at the foot of the normal
}

TEST(LineSegmentTest, TransformCarriesParametersAndCovariance) {
  LineSegment l;
  l.alpha = 0.4;
  l.c = 2.0;
  l.start = Eigen::Vector2d(2.0 * std::cos(0.4), 2.0 * std::sin(0.4));
  l.end = l.start + Eigen::Vector2d(-std::sin(0.4), std::cos(0.4));
  l.var_alpha = 1e-4;
  l.var_c = 4e-4;
  l.cov_alpha_c = 5e-5;
  const Pose2 a_in_b(1.5, -0.7, 0.9);
  const LineSegment m = TransformLine(l, a_in_b);
  EXPECT_NEAR(m.signedDistance(m.start), 0.0, 1e-12);
  EXPECT_NEAR(m.signedDistance(m.end), 0.0, 1e-12);
  EXPECT_NEAR(AngleDiff(m.alpha, 1.3), 0.0, 1e-12);
  // Covariance by the Jacobian of (alpha, c) -> (alpha + yaw, c + t . n(alpha + yaw)), numerically.
  auto forward = [&](double da, double dc) {
    LineSegment q = l;
    q.alpha += da;
    q.c += dc;
    const LineSegment r = TransformLine(q, a_in_b);
    return Eigen::Vector2d(r.alpha, r.c);
  };
  const double h = 1e-6;
  Eigen::Matrix2d j;
  j.col(0) = (forward(h, 0) - forward(-h, 0)) / (2 * h);
  j.col(1) = (forward(0, h) - forward(0, -h)) / (2 * h);
  Eigen::Matrix2d cov;
  cov << l.var_alpha, l.cov_alpha_c, l.cov_alpha_c, l.var_c;
  const Eigen::Matrix2d expected = j * cov * j.transpose();
  EXPECT_NEAR(m.var_alpha, expected(0, 0), 1e-12);
  EXPECT_NEAR(m.var_c, expected(1, 1), 1e-12);
  EXPECT_NEAR(m.cov_alpha_c, expected(0, 1), 1e-12);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
