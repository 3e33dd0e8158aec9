// Eq. 3 in log space: the Gaussian product for a line and a point checked
// against a hand computation, the gate, orientation-aware association, the
// weights applied to a particle set, the set's log-likelihoods equal to the
// single pose's, and on a simulated scan the true pose scoring best.

#include "tag_amcl/features/landmark_weighting.h"

#include <gtest/gtest.h>

#include <cmath>

#include "feature_test_scenes.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/hough_line_extractor.h"
#include "testing/scan_simulator.h"
#include "testing/validation_cases.h"
#include "testing/worlds.h"

namespace tag_amcl {
namespace {

// A map line with its normal form (alpha, c) and endpoints.
LineSegment Segment(double alpha, double c, const Eigen::Vector2d& start, const Eigen::Vector2d& end) {
  LineSegment l;
  l.alpha = alpha;
  l.c = c;
  l.start = start;
  l.end = end;
  return l;
}

// A 20 m x 10 m grid with the wall y = 2 seen from below (normal +y) and a point on it.
FeatureMap OneWallMap() {
  FeatureGrid grid;
  grid.origin = Pose2(-5.0, -5.0, 0.0);
  grid.cell_size = 0.5;
  grid.width = 40;
  grid.height = 20;
  const LineSegment wall = Segment(M_PI / 2, 2.0, {0.0, 2.0}, {10.0, 2.0});
  return FeatureMap(grid, {wall}, {{Eigen::Vector2d(3.0, 2.0), MapPointKind::kVerticalEdge}});
}

// What a robot at `pose` measures of OneWallMap, with errors added.
LandmarkObservation Measure(const Pose2& pose, double d_alpha, double d_c, const Eigen::Vector2d& d_point) {
  LandmarkObservation obs;
  LineSegment l;
  l.alpha = NormalizeAngle(M_PI / 2 - pose.yaw + d_alpha);
  l.c = 2.0 - pose.y + d_c;  // c_k - (x cos(pi/2) + y sin(pi/2))
  // A 3 m stretch of the wall in front of the robot, in base_link.
  const Pose2 inv = pose.inverse();
  inv.transformPoint(pose.x - 1.0, 2.0, &l.start.x(), &l.start.y());
  inv.transformPoint(pose.x + 2.0, 2.0, &l.end.x(), &l.end.y());
  l.var_alpha = 1e-4;
  l.var_c = 4e-4;
  obs.lines.push_back(l);
  PointLandmark p;
  inv.transformPoint(3.0, 2.0, &p.position.x(), &p.position.y());
  p.position += d_point;
  p.covariance << 1e-4, 0.0, 0.0, 2e-4;
  p.confidence = 0.9;
  obs.points.push_back(p);
  return obs;
}

double LogNormal(double delta, double variance) {
  return -0.5 * delta * delta / variance - 0.5 * std::log(2.0 * M_PI * variance);
}

TEST(LandmarkWeightingTest, GaussianProductEqualsHandComputation) {
  const FeatureMap map = OneWallMap();
  LandmarkWeightingParams params;
  LandmarkWeighting weighting(params, map);
  const Pose2 truth(1.0, 0.5, 0.2);
  const LandmarkObservation obs = Measure(truth, 0.01, 0.03, {0.02, -0.01});
  ASSERT_EQ(weighting.prepare(obs), 2);
  std::vector<FeatureAssociation> associations;
  const double ll = weighting.logLikelihood(truth, &associations);
  // Eq. 3: prod_s exp(-d_s^2 / (2 s_s^2)) / (s_s sqrt(2 pi)), s_s^2 = measured + map variance.
  const double sa2 = 1e-4 + params.sigma_alpha * params.sigma_alpha;
  const double sc2 = 4e-4 + params.sigma_c * params.sigma_c;
  const double sp2 = params.sigma_point * params.sigma_point;
  const double by_hand = LogNormal(0.01, sa2) + LogNormal(0.03, sc2) + LogNormal(0.02, 1e-4 + sp2) +
                         LogNormal(-0.01, 2e-4 + sp2);
  EXPECT_NEAR(ll, by_hand, 1e-12);
  // The product itself, not only its logarithm.
  const double w_by_hand = std::exp(-0.01 * 0.01 / (2 * sa2)) / std::sqrt(2 * M_PI * sa2) *
                           std::exp(-0.03 * 0.03 / (2 * sc2)) / std::sqrt(2 * M_PI * sc2) *
                           std::exp(-0.02 * 0.02 / (2 * (1e-4 + sp2))) / std::sqrt(2 * M_PI * (1e-4 + sp2)) *
                           std::exp(-0.01 * 0.01 / (2 * (2e-4 + sp2))) / std::sqrt(2 * M_PI * (2e-4 + sp2));
  EXPECT_NEAR(std::exp(ll), w_by_hand, 1e-12 * w_by_hand);
  ASSERT_EQ(associations.size(), 2u);
  EXPECT_TRUE(associations[0].is_line);
  EXPECT_EQ(associations[0].map_feature, 0);
  EXPECT_FALSE(associations[1].is_line);
  EXPECT_EQ(associations[1].map_feature, 0);

  // The particle set gets the same numbers.
  ParticleSet particles(3);
  particles.resize(3);
  particles.setPose(0, truth);
  particles.setPose(1, Pose2(1.3, 0.52, 0.21));   // slid along the wall: the point disagrees
  particles.setPose(2, Pose2(1.0, 0.5, 0.5));     // turned: the line disagrees
  double ll_set[3];
  weighting.computeLogLikelihood(particles, ll_set);
  EXPECT_NEAR(ll_set[0], by_hand, 1e-12);
  EXPECT_NEAR(ll_set[1], weighting.logLikelihood(particles.pose(1)), 1e-12);
  EXPECT_LT(ll_set[1], ll_set[0]);
  EXPECT_LT(ll_set[2], ll_set[0]);
}

TEST(LandmarkWeightingTest, UnexplainedFeaturesScoreAtTheGate) {
  const FeatureMap map = OneWallMap();
  LandmarkWeightingParams params;
  LandmarkWeighting weighting(params, map);
  const LandmarkObservation obs = Measure(Pose2(1.0, 0.5, 0.2), 0.0, 0.0, {0, 0});
  weighting.prepare(obs);
  std::vector<FeatureAssociation> associations;
  // Far from the wall (and outside the grid): nothing within the gate.
  for (const Pose2& far : {Pose2(1.0, -3.0, 0.2), Pose2(40.0, 0.0, 0.0)}) {
    const double ll = weighting.logLikelihood(far, &associations);
    const double sa2 = 1e-4 + params.sigma_alpha * params.sigma_alpha;
    const double sc2 = 4e-4 + params.sigma_c * params.sigma_c;
    const double sp2 = params.sigma_point * params.sigma_point;
    const double expected = -0.5 * params.gate_chi2 - std::log(2 * M_PI * std::sqrt(sa2 * sc2)) -
                            0.5 * params.gate_chi2 - std::log(2 * M_PI * std::sqrt((1e-4 + sp2) * (2e-4 + sp2)));
    EXPECT_NEAR(ll, expected, 1e-12);
    for (const FeatureAssociation& a : associations) {
      EXPECT_EQ(a.map_feature, -1);
      EXPECT_DOUBLE_EQ(a.mahalanobis2, params.gate_chi2);
    }
  }
}

TEST(LandmarkWeightingTest, LinesMatchOnlyTheFaceTheyAreSeenFrom) {
  // Both faces of a thin wall at y = 2 / 2.05; the robot below sees the lower face.
  FeatureGrid grid{Pose2(-5, -5, 0), 0.5, 40, 20, 1};
  const LineSegment lower = Segment(M_PI / 2, 2.0, {0, 2}, {10, 2});
  const LineSegment upper = Segment(-M_PI / 2, -2.05, {10, 2.05}, {0, 2.05});
  const FeatureMap map(grid, {upper, lower}, {});
  LandmarkWeighting weighting(LandmarkWeightingParams{}, map);
  LandmarkObservation obs = Measure(Pose2(1.0, 0.5, 0.0), 0.0, 0.0, {0, 0});
  obs.points.clear();
  weighting.prepare(obs);
  std::vector<FeatureAssociation> associations;
  weighting.logLikelihood(Pose2(1.0, 0.5, 0.0), &associations);
  ASSERT_EQ(associations.size(), 1u);
  EXPECT_EQ(associations[0].map_feature, 1);
  // Seen from above (a particle on the other side) the same measurement matches the upper face.
  LandmarkObservation from_above = obs;
  from_above.lines[0].alpha = -M_PI / 2;
  from_above.lines[0].c = 0.5;
  from_above.lines[0].start = {2.0, -0.5};
  from_above.lines[0].end = {-1.0, -0.5};
  weighting.prepare(from_above);
  weighting.logLikelihood(Pose2(1.0, 2.55, 0.0), &associations);
  EXPECT_EQ(associations[0].map_feature, 0);
}

TEST(LandmarkWeightingTest, ReweightMultipliesAndNormalises) {
  const FeatureMap map = OneWallMap();
  LandmarkWeighting weighting(LandmarkWeightingParams{}, map);
  const LandmarkObservation obs = Measure(Pose2(1.0, 0.5, 0.2), 0.0, 0.0, {0, 0});
  ParticleSet particles(2);
  particles.resize(2);
  particles.setPose(0, Pose2(1.0, 0.5, 0.2));
  particles.setPose(1, Pose2(1.0, 0.55, 0.2));
  particles.weight()[0] = 0.25;
  particles.weight()[1] = 0.75;
  weighting.prepare(obs);
  const double ratio = std::exp(weighting.logLikelihood(particles.pose(1)) - weighting.logLikelihood(particles.pose(0)));
  ASSERT_TRUE(weighting.reweight(obs, &particles));
  EXPECT_NEAR(particles.weight()[0] + particles.weight()[1], 1.0, 1e-12);
  EXPECT_NEAR(particles.weight()[1] / particles.weight()[0], 3.0 * ratio, 1e-9);
  // Nothing usable: weights untouched.
  LandmarkObservation empty;
  EXPECT_FALSE(weighting.reweight(empty, &particles));
}

TEST(LandmarkWeightingTest, TruePoseScoresBestOnASimulatedScan) {
  const OccupancyMap occupancy = testing::RoomMap();
  const FeatureMap map = BuildFeatureMap(occupancy, FeatureMapBuildParams{});
  const Pose2 truth(3.3, 2.1, 0.4);
  testing::ScanGeometry geometry;  // exact ray casting
  geometry.angle_min = -0.75 * M_PI;
  geometry.angle_increment = M_PI / 360;
  geometry.beam_count = 541;
  geometry.laser_in_base = Pose2(0.12, 0.0, 0.0);
  const LaserScan scan = testing::SimulateScan(occupancy, truth, geometry);
  LinePointSet points;
  ScanToLinePoints(scan, ScanPointParams{}, &points);
  HoughLineExtractor extractor(HoughLineExtractorParams{});
  LandmarkObservation obs;
  extractor.extract(points, &obs.lines);
  ASSERT_GE(obs.lines.size(), 4u);
  LandmarkWeighting weighting(LandmarkWeightingParams{}, map);
  ASSERT_GT(weighting.prepare(obs), 3);
  Pose2 best;
  double best_ll = -INFINITY;
  for (double dx = -0.2; dx <= 0.2001; dx += 0.02) {
    for (double dy = -0.2; dy <= 0.2001; dy += 0.02) {
      for (double da = -0.05; da <= 0.0501; da += 0.005) {
        const Pose2 p(truth.x + dx, truth.y + dy, truth.yaw + da);
        const double ll = weighting.logLikelihood(p);
        if (ll > best_ll) {
          best_ll = ll;
          best = p;
        }
      }
    }
  }
  EXPECT_NEAR(best.x, truth.x, 0.021);
  EXPECT_NEAR(best.y, truth.y, 0.021);
  EXPECT_NEAR(AngleDiff(best.yaw, truth.yaw), 0.0, 0.0051);
}

// computeLogLikelihood takes a whole set at once (blocks of particles, the
// map points near a tight cloud compared with all its particles together,
// the per-cell candidate lists otherwise): it must give every particle what
// the single-pose logLikelihood gives, for a tight cloud, a spread-out one
// and particles that put the features outside the grid.
TEST(LandmarkWeightingTest, TheParticleSetGetsTheSinglePoseLogLikelihoods) {
  // A 20 m x 4 m corridor: walls y = 0 (normal +y) and y = 3 (normal -y),
  // a point landmark every 0.2 m along both (two or three per cell).
  FeatureGrid grid{Pose2(0.0, -0.5, 0.0), 0.5, 40, 8, 1};
  const LineSegment lower = Segment(M_PI / 2, 0.0, {0, 0}, {20, 0});
  const LineSegment upper = Segment(-M_PI / 2, -3.0, {20, 3}, {0, 3});
  std::vector<MapPoint> map_points;
  for (double x = 0.1; x < 20.0; x += 0.2) {
    map_points.push_back({Eigen::Vector2d(x, 0.0), MapPointKind::kVerticalEdge});
    map_points.push_back({Eigen::Vector2d(x, 3.0), MapPointKind::kVerticalEdge});
  }
  const FeatureMap map(grid, {lower, upper}, map_points);
  // Measured from the truth: both walls and eight points, a little off.
  const Pose2 truth(5.0, 1.5, 0.1);
  const Pose2 inv = truth.inverse();
  LandmarkObservation obs;
  for (const LineSegment& wall : {lower, upper}) {
    LineSegment l;
    l.alpha = NormalizeAngle(wall.alpha - truth.yaw + 0.003);
    l.c = wall.c - (truth.x * std::cos(wall.alpha) + truth.y * std::sin(wall.alpha)) + 0.01;
    inv.transformPoint(truth.x - 2.0, wall.start.y(), &l.start.x(), &l.start.y());
    inv.transformPoint(truth.x + 2.0, wall.start.y(), &l.end.x(), &l.end.y());
    l.var_alpha = 1e-5;
    l.var_c = 1e-4;
    obs.lines.push_back(l);
  }
  for (int k = 0; k < 8; ++k) {
    const MapPoint& q = map_points[2 * (22 + k) + k % 2];
    PointLandmark p;
    inv.transformPoint(q.position.x() + 0.02, q.position.y() - 0.01, &p.position.x(), &p.position.y());
    // Two uncertain enough that map points beyond the candidate cells
    // would be within the gate: association must keep to the candidates.
    if (k == 6) {
      p.covariance << 0.3, 0.05, 0.05, 0.02;
    } else if (k == 7) {
      p.covariance << 0.25, 0.0, 0.0, 0.25;
    } else {
      p.covariance << 4e-4, 1e-4, 1e-4, 9e-4;
    }
    p.confidence = 1.0 - 0.01 * k;
    obs.points.push_back(p);
  }
  LandmarkWeighting weighting(LandmarkWeightingParams{}, map);
  ASSERT_EQ(weighting.prepare(obs), 10);

  Rng rng(3);
  for (const double sigma : {0.03, 1.5}) {
    ParticleSet particles(300);
    particles.resize(300);
    for (int i = 0; i < 300; ++i) {
      particles.setPose(i, Pose2(truth.x + rng.gaussian(sigma), truth.y + rng.gaussian(0.3 * sigma),
                                 truth.yaw + rng.gaussian(0.15 * sigma)));
    }
    if (sigma > 1.0) {
      particles.setPose(0, Pose2(-3.0, 1.5, 0.0));  // every feature outside the grid
      particles.setPose(1, Pose2(5.0, 6.0, 0.0));
    }
    std::vector<double> ll(300);
    weighting.computeLogLikelihood(particles, ll.data());
    int explained = 0;
    std::vector<FeatureAssociation> associations;
    for (int i = 0; i < 300; ++i) {
      const double single = weighting.logLikelihood(particles.pose(i), &associations);
      EXPECT_NEAR(ll[i], single, 1e-9 * (1.0 + std::fabs(single))) << "sigma " << sigma << ", particle " << i;
      for (const FeatureAssociation& a : associations) explained += a.map_feature >= 0 ? 1 : 0;
    }
    // The tight cloud explains nearly everything, the spread one a part.
    if (sigma < 1.0) {
      EXPECT_GT(explained, 9 * 300 * 9 / 10);
    } else {
      EXPECT_GT(explained, 300);
      EXPECT_LT(explained, 5 * 300);
    }
  }

  // Two lone map points three cells apart and an uncertain measured point
  // between them (both within its gate): a particle may match only the one
  // among its cell's candidates, also when the cloud straddles the cells.
  FeatureGrid small{Pose2(0.0, 0.0, 0.0), 0.5, 10, 2, 1};
  const FeatureMap lone(small, {},
                        {{Eigen::Vector2d(1.1, 0.25), MapPointKind::kVerticalEdge},
                         {Eigen::Vector2d(2.6, 0.25), MapPointKind::kVerticalEdge}});
  LandmarkObservation between;
  PointLandmark p;
  p.position = Eigen::Vector2d(1.0, 0.0);  // at (1.85, 0.25) from (0.85, 0.25, 0)
  p.covariance << 0.25, 0.0, 0.0, 0.25;
  p.confidence = 1.0;
  between.points.push_back(p);
  LandmarkWeighting lone_weighting(LandmarkWeightingParams{}, lone);
  ASSERT_EQ(lone_weighting.prepare(between), 1);
  ParticleSet straddling(200);
  straddling.resize(200);
  for (int i = 0; i < 200; ++i) straddling.setPose(i, Pose2(0.85 + rng.gaussian(0.15), 0.25, 0.0));
  std::vector<double> ll(200);
  lone_weighting.computeLogLikelihood(straddling, ll.data());
  std::vector<FeatureAssociation> associations;
  int first = 0, second = 0;
  for (int i = 0; i < 200; ++i) {
    const double single = lone_weighting.logLikelihood(straddling.pose(i), &associations);
    EXPECT_NEAR(ll[i], single, 1e-9 * (1.0 + std::fabs(single))) << "straddling particle " << i;
    first += associations[0].map_feature == 0 ? 1 : 0;
    second += associations[0].map_feature == 1 ? 1 : 0;
  }
  EXPECT_GT(first, 20);
  EXPECT_GT(second, 20);
}

TEST(LandmarkWeightingTest, BadParametersAreNamed) {
  LandmarkWeightingParams p;
  p.sigma_c = 0.0;
  p.max_points = -1;
  const std::vector<std::string> errors = ValidateLandmarkWeightingParams(p);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectErrorsAre(errors, {"weighting.sigma_c (0) must be > 0",
                                                              "weighting.max_points (-1) must be >= 0"}));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
