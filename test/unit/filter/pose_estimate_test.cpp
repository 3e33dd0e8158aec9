// Tests include/tag_amcl/filter/pose_estimate.h: spread and clusters.
#include "tag_amcl/filter/pose_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

struct P {
  double x, y, yaw, w;
};

ParticleSet Make(const std::vector<P>& particles) {
  ParticleSet set(particles.size());
  set.resize(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    set.setPose(i, Pose2(particles[i].x, particles[i].y, particles[i].yaw));
    set.weight()[i] = particles[i].w;
  }
  return set;
}

// --- ComputeSpread ------------------------------------------------------------

TEST(ComputeSpread, WeightedMeanAndStandardDeviation) {
  // x: 0 (weight 3) and 4 (weight 1): mean 1, variance (3*1 + 9)/4 = 3.
  const ParticleSpread s = ComputeSpread(Make({{0, 1, 0.2, 3}, {4, 1, 0.2, 1}}));
  EXPECT_NEAR(s.mean.x, 1.0, 1e-12);
  EXPECT_NEAR(s.mean.y, 1.0, 1e-12);
  EXPECT_NEAR(s.sigma_x, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.sigma_y, 0.0, 1e-12);
  EXPECT_NEAR(s.mean.yaw, 0.2, 1e-12);
  EXPECT_NEAR(s.sigma_yaw, 0.0, 1e-6);
}

TEST(ComputeSpread, CircularYawAcrossThePiSeam) {
  // 179.4 and -179.4 deg: mean 180 deg, circular sd sqrt(-2 ln cos 0.01).
  const double d = 0.01;
  const ParticleSpread s = ComputeSpread(Make({{0, 0, M_PI - d, 1}, {0, 0, -M_PI + d, 1}}));
  EXPECT_NEAR(std::fabs(s.mean.yaw), M_PI, 1e-9);
  EXPECT_NEAR(s.sigma_yaw, std::sqrt(-2.0 * std::log(std::cos(d))), 1e-9);
  EXPECT_LT(s.sigma_yaw, 0.02);  // a linear sd would say ~3.14
}

TEST(ComputeSpread, HandComputedCircularSd) {
  // Yaws +-0.1: R = cos(0.1), sd = sqrt(-2 ln R) = 0.1000835.
  const ParticleSpread s = ComputeSpread(Make({{0, 0, 0.1, 1}, {0, 0, -0.1, 1}}));
  EXPECT_NEAR(s.sigma_yaw, 0.10008352, 1e-8);
}

TEST(ComputeSpread, OppositeHeadingsAreMaximallySpread) {
  const ParticleSpread s = ComputeSpread(Make({{0, 0, 0.0, 1}, {0, 0, M_PI, 1}}));
  EXPECT_GT(s.sigma_yaw, 3.0);
}

TEST(ComputeSpread, FarFromTheOriginNoCancellation) {
  const ParticleSpread s = ComputeSpread(Make({{1e6, -1e6, 0, 1}, {1e6 + 0.02, -1e6, 0, 1}}));
  EXPECT_NEAR(s.sigma_x, 0.01, 1e-9);
}

TEST(ComputeSpread, ZeroWeightsOrEmptyGiveZeros) {
  const ParticleSpread s = ComputeSpread(Make({{1, 2, 3, 0}, {4, 5, 6, 0}}));
  EXPECT_EQ(s.sigma_x, 0.0);
  EXPECT_EQ(s.sigma_yaw, 0.0);
  EXPECT_EQ(ComputeSpread(ParticleSet()).sigma_x, 0.0);
}

// --- ComputeClusters ----------------------------------------------------------

class ComputeClustersTest : public ::testing::Test {
 protected:
  PoseBins bins_;  // amcl's 0.5 m / 10 deg
};

TEST_F(ComputeClustersTest, EmptySet) { EXPECT_TRUE(ComputeClusters(ParticleSet(), &bins_).empty()); }

TEST_F(ComputeClustersTest, TwoSeparatedGroupsHeaviestFirst) {
  std::vector<P> ps;
  for (int k = 0; k < 30; ++k) ps.push_back({0.2 + 0.001 * k, 0.2, 0.05, 0.01});  // weight 0.3
  for (int k = 0; k < 70; ++k) ps.push_back({5.2, 5.2 + 0.001 * k, 1.0, 0.01});  // weight 0.7
  const auto clusters = ComputeClusters(Make(ps), &bins_);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[0].weight, 0.7, 1e-12);
  EXPECT_EQ(clusters[0].count, 70);
  EXPECT_TRUE(PoseNear(clusters[0].mean, Pose2(5.2, 5.2 + 0.0345, 1.0), 1e-9));
  EXPECT_NEAR(clusters[1].weight, 0.3, 1e-12);
  EXPECT_EQ(clusters[1].count, 30);
  EXPECT_TRUE(PoseNear(clusters[1].mean, Pose2(0.2145, 0.2, 0.05), 1e-9));
}

TEST_F(ComputeClustersTest, HeaviestIsByWeightNotByCount) {
  std::vector<P> ps;
  for (int k = 0; k < 90; ++k) ps.push_back({0.2, 0.2, 0.0, 0.001});  // 0.09
  for (int k = 0; k < 10; ++k) ps.push_back({8.2, 0.2, 0.0, 0.091});  // 0.91
  const auto clusters = ComputeClusters(Make(ps), &bins_);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].count, 10);
  EXPECT_NEAR(clusters[0].mean.x, 8.2, 1e-12);
}

TEST_F(ComputeClustersTest, TouchingBinsJoinAndAGapSeparates) {
  // Bins 0 and 2 along x: separate. A particle in bin 1 chains them.
  EXPECT_EQ(ComputeClusters(Make({{0.25, 0.25, 0, 1}, {1.25, 0.25, 0, 1}}), &bins_).size(), 2u);
  EXPECT_EQ(ComputeClusters(Make({{0.25, 0.25, 0, 1}, {0.75, 0.25, 0, 1}, {1.25, 0.25, 0, 1}}), &bins_).size(),
            1u);
  // Diagonal neighbours (x, y and yaw all one bin apart) touch.
  EXPECT_EQ(ComputeClusters(Make({{0.25, 0.25, 0.05, 1}, {0.75, 0.75, 0.25, 1}}), &bins_).size(), 1u);
  // Same place, headings three bins apart: separate.
  EXPECT_EQ(ComputeClusters(Make({{0.25, 0.25, 0.05, 1}, {0.25, 0.25, 0.6, 1}}), &bins_).size(), 2u);
}

TEST_F(ComputeClustersTest, YawWrapsInTheSameCluster) {
  // Headings +-179 deg fall in yaw bins 35 and 0: neighbours across the seam.
  const double d = 0.0175;
  const auto clusters = ComputeClusters(Make({{1.2, 1.2, M_PI - d, 1}, {1.2, 1.2, -M_PI + d, 1}}), &bins_);
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].count, 2);
  EXPECT_NEAR(std::fabs(clusters[0].mean.yaw), M_PI, 1e-9);
  EXPECT_NEAR(clusters[0].covariance(2, 2), -2.0 * std::log(std::cos(d)), 1e-9);
}

TEST_F(ComputeClustersTest, CovarianceValues) {
  // Four corners of a 0.2 m square around (1.25, 1.25): var x = var y = 0.01, cov 0.
  const auto square = ComputeClusters(
      Make({{1.15, 1.15, 0.1, 1}, {1.35, 1.15, -0.1, 1}, {1.15, 1.35, 0.1, 1}, {1.35, 1.35, -0.1, 1}}), &bins_);
  ASSERT_EQ(square.size(), 1u);
  const Eigen::Matrix3d& c = square[0].covariance;
  EXPECT_NEAR(c(0, 0), 0.01, 1e-12);
  EXPECT_NEAR(c(1, 1), 0.01, 1e-12);
  EXPECT_NEAR(c(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(c(2, 2), -2.0 * std::log(std::cos(0.1)), 1e-12);  // 0.0100167
  EXPECT_EQ(c(0, 2), 0.0);
  EXPECT_EQ(c(2, 1), 0.0);
  EXPECT_TRUE(PoseNear(square[0].mean, Pose2(1.25, 1.25, 0.0), 1e-12));

  // On a diagonal: perfectly correlated, cov = var = 0.01.
  const auto diag = ComputeClusters(Make({{1.1, 1.1, 0, 1}, {1.3, 1.3, 0, 1}}), &bins_);
  ASSERT_EQ(diag.size(), 1u);
  EXPECT_NEAR(diag[0].covariance(0, 1), 0.01, 1e-12);
  EXPECT_NEAR(diag[0].covariance(1, 0), 0.01, 1e-12);

  // Weighted: x 1.0 (0.75) and 1.4 (0.25): mean 1.1, var 0.75*0.01 + 0.25*0.09 = 0.03.
  const auto weighted = ComputeClusters(Make({{1.0, 1.2, 0, 0.75}, {1.4, 1.2, 0, 0.25}}), &bins_);
  ASSERT_EQ(weighted.size(), 1u);
  EXPECT_NEAR(weighted[0].mean.x, 1.1, 1e-12);
  EXPECT_NEAR(weighted[0].covariance(0, 0), 0.03, 1e-12);
  EXPECT_NEAR(weighted[0].weight, 1.0, 1e-12);
}

TEST_F(ComputeClustersTest, YawVarianceIsNormalisedByTheClusterWeight) {
  // A light cluster (weight 0.1) of identical headings has zero circular
  // variance; amcl's -2 ln |sum w e^{i yaw}| would give -2 ln 0.1 = 4.6.
  std::vector<P> ps = {{0.2, 0.2, 0.5, 0.05}, {0.2, 0.2, 0.5, 0.05}, {9.2, 9.2, 0.0, 0.9}};
  const auto clusters = ComputeClusters(Make(ps), &bins_);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_NEAR(clusters[1].weight, 0.1, 1e-12);
  EXPECT_NEAR(clusters[1].covariance(2, 2), 0.0, 1e-12);
}

TEST_F(ComputeClustersTest, ManyParticlesAllAccounted) {
  std::vector<P> ps;
  for (int k = 0; k < 1000; ++k) ps.push_back({0.01 * (k % 100), 0.01 * (k / 100), 0.001 * k, 0.001});
  const auto clusters = ComputeClusters(Make(ps), &bins_);
  int count = 0;
  double weight = 0;
  for (const auto& c : clusters) {
    count += c.count;
    weight += c.weight;
  }
  EXPECT_EQ(count, 1000);
  EXPECT_NEAR(weight, 1.0, 1e-9);
  EXPECT_EQ(clusters.size(), 1u);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
