// Tests include/tag_amcl/filter/beam_model.h: amcl's beam model and its ray
// casting, against an exact cell-traversal ray caster (testing/scan_simulator.h).
#include "tag_amcl/filter/beam_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "testing/ascii_map.h"
#include "testing/particle_stats.h"
#include "testing/scan_simulator.h"
#include "testing/worlds.h"
#include "unit/filter/sensor_model_checks.h"

namespace tag_amcl {
namespace {

using testing::BoxMap;
using testing::ExactRange;
using testing::MakeBeams;
using testing::ParticlesAt;

// Distance from (x, y) inside the free rectangle [lo_x, hi_x] x [lo_y, hi_y]
// to its boundary along `angle`.
double DistanceToRectangle(double x, double y, double angle, double lo_x, double hi_x, double lo_y,
                           double hi_y) {
  const double c = std::cos(angle), s = std::sin(angle);
  double t = INFINITY;
  if (c > 1e-12) t = std::min(t, (hi_x - x) / c);
  if (c < -1e-12) t = std::min(t, (lo_x - x) / c);
  if (s > 1e-12) t = std::min(t, (hi_y - y) / s);
  if (s < -1e-12) t = std::min(t, (lo_y - y) / s);
  return t;
}

class BeamModelBox : public ::testing::Test {
 protected:
  using UUT = BeamModel;
  // 4 m x 3 m at 0.1 m; the free inside is [0.1, 3.9] x [0.1, 2.9].
  BeamModelBox() : map_(BoxMap(40, 30, kRes)), field_(map_, 2.0), model_(LaserModelParams(), map_, field_) {}
  static constexpr double kRes = 0.1;
  OccupancyMap map_;
  LikelihoodField field_;
  UUT model_;
};

TEST_F(BeamModelBox, ReferenceRayCasterIsExact) {
  // The test's own ray caster agrees with the analytic box distances.
  for (double a = 0.0; a < 2 * M_PI; a += 0.05) {
    ASSERT_NEAR(ExactRange(map_, 2.05, 1.55, a, 10.0), DistanceToRectangle(2.05, 1.55, a, 0.1, 3.9, 0.1, 2.9),
                1e-9)
        << "angle " << a;
  }
}

TEST_F(BeamModelBox, CastRayAxisAligned) {
  // Never short of the wall, at most ~2/3 of a cell past it (sphere tracing
  // on the distance field).
  const double tol = 0.7 * kRes;
  const double x = 2.05, y = 1.55;
  const std::pair<double, double> cases[] = {{0.0, 1.85}, {M_PI / 2, 1.35}, {M_PI, 1.95}, {-M_PI / 2, 1.45}};
  for (const auto& [angle, exact] : cases) {
    const double r = model_.castRay(x, y, angle, 10.0);
    EXPECT_GE(r, exact - 1e-9) << "angle " << angle;
    EXPECT_LE(r, exact + tol) << "angle " << angle;
  }
}

TEST_F(BeamModelBox, CastRayEveryDirectionFromSeveralPoints) {
  const double tol = 0.7 * kRes;
  for (const auto& [x, y] : std::vector<std::pair<double, double>>{
           {2.05, 1.55}, {0.35, 0.35}, {3.62, 2.71}, {1.0, 2.5}, {0.15, 1.5}}) {
    for (double a = -M_PI; a < M_PI; a += 0.01) {
      const double exact = DistanceToRectangle(x, y, a, 0.1, 3.9, 0.1, 2.9);
      const double r = model_.castRay(x, y, a, 10.0);
      ASSERT_GE(r, exact - 1e-9) << "from " << x << "," << y << " angle " << a;
      ASSERT_LE(r, exact + tol) << "from " << x << "," << y << " angle " << a;
    }
  }
}

TEST_F(BeamModelBox, CastRayIsCappedAtMaxRange) {
  EXPECT_DOUBLE_EQ(model_.castRay(2.05, 1.55, 0.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(model_.castRay(2.05, 1.55, 0.3, 0.5), 0.5);
}

TEST_F(BeamModelBox, CastRayFromInsideAWallIsZero) {
  EXPECT_DOUBLE_EQ(model_.castRay(0.05, 1.55, 0.0, 10.0), 0.0);
}

TEST(BeamModel, CastRayStopsAtUnknownCells) {
  // One row: wall, free x4, unknown, free x4, wall.
  const OccupancyMap map = testing::MapFromAscii({"#....?....#"}, 0.1);
  const LikelihoodField field(map, 2.0);
  const BeamModel model(LaserModelParams(), map, field);
  const double r = model.castRay(0.15, 0.05, 0.0, 10.0);  // from the centre of cell 1
  EXPECT_GE(r, 0.35 - 1e-9);                              // unknown cell 5 starts at x = 0.5
  EXPECT_LE(r, 0.35 + 0.07);
  EXPECT_NEAR(ExactRange(map, 0.15, 0.05, 0.0, 10.0, /*stop_at_unknown=*/true), 0.35, 1e-9);
}

TEST(BeamModel, CastRayLeavingTheMapIsAHit) {
  // As amcl's map_calc_range: the map's edge stops the ray.
  const OccupancyMap map = testing::UniformMap(10, 10, 0.1, 0);
  const LikelihoodField field(map, 2.0);
  const BeamModel model(LaserModelParams(), map, field);
  const double range = model.castRay(0.5, 0.55, 0.0, 5.0);
  EXPECT_GE(range, 0.45);
  EXPECT_LE(range, 0.5 + 0.05);
  EXPECT_DOUBLE_EQ(model.castRay(-1.0, 0.5, 0.0, 5.0), 0.0);  // starting off the map
}

TEST_F(BeamModelBox, OneParticleTwoBeamsByHand) {
  LaserModelParams p;
  p.z_hit = 0.5;
  p.z_short = 0.1;
  p.z_max = 0.05;
  p.z_rand = 0.1;
  p.sigma_hit = 0.2;
  p.lambda_short = 0.1;
  BeamModel model(p, map_, field_);
  const double range_max = 10.0;
  // Beam 1: 1.85 m straight ahead (the true wall distance). Beam 2: a
  // max-range reading ("no return") to the left.
  SelectedBeams beams = MakeBeams({{1.85, 0.0}, {range_max, M_PI / 2}}, range_max);
  ASSERT_EQ(beams.is_max_range[1], 1);
  const Pose2 pose(2.05, 1.55, 0.0);
  const double e1 = model.castRay(pose.x, pose.y, 0.0, range_max);
  const double e2 = model.castRay(pose.x, pose.y, M_PI / 2, range_max);
  ASSERT_NEAR(e1, 1.85, 0.07);
  ASSERT_NEAR(e2, 1.35, 0.07);
  const double den = 2 * 0.2 * 0.2;
  double pz1 = 0.5 * std::exp(-(1.85 - e1) * (1.85 - e1) / den) + 0.1 / range_max;
  if (1.85 - e1 < 0) pz1 += 0.1 * 0.1 * std::exp(-0.1 * 1.85);
  const double pz2 = 0.5 * std::exp(-(range_max - e2) * (range_max - e2) / den) + 0.05;
  double ll = NAN;
  model.computeLogLikelihood(beams, ParticlesAt(pose, 1), &ll);
  EXPECT_NEAR(ll, std::log(1 + pz1 * pz1 * pz1 + pz2 * pz2 * pz2), 1e-9);
  // Order of magnitude check of the hand numbers: pz1 ~ 0.51, pz2 ~ 0.05.
  EXPECT_NEAR(pz1, 0.51, 0.02);
  EXPECT_NEAR(pz2, 0.05, 1e-9);
}

TEST_F(BeamModelBox, ShortReadingGetsTheShortTerm) {
  // A reading 1 m short of the wall (a person in the way): z_short term only
  // for z < z*; the same error beyond the wall gets none.
  LaserModelParams p;
  p.z_hit = 0.0;
  p.z_rand = 0.0;
  p.z_short = 0.5;
  p.lambda_short = 2.0;
  BeamModel model(p, map_, field_);
  const Pose2 pose(2.05, 1.55, 0.0);
  double ll_short = NAN, ll_long = NAN;
  model.computeLogLikelihood(MakeBeams({{0.85, 0.0}}, 10.0), ParticlesAt(pose, 1), &ll_short);
  const double pz = 0.5 * 2.0 * std::exp(-2.0 * 0.85);
  EXPECT_NEAR(ll_short, std::log(1 + pz * pz * pz), 1e-9);
  model.computeLogLikelihood(MakeBeams({{2.95, 0.0}}, 10.0), ParticlesAt(pose, 1), &ll_long);
  EXPECT_NEAR(ll_long, 0.0, 1e-12);
}

TEST_F(BeamModelBox, LaserMountIsUsedForTheRay) {
  // Laser 1 m ahead of the base: from the base at (1.05, 1.55) the wall is
  // 1.85 m ahead of the laser. A reading of 1.85 scores as at the previous
  // pose; a base-centred cast would expect 2.85.
  const LaserScan scan = testing::OneBeamScan(1.85f, Pose2(1.0, 0.0, 0.0));
  BeamSelectionParams selection;
  selection.keep_max_range = true;
  SelectedBeams beams;
  ASSERT_EQ(SelectBeams(scan, selection, &beams), 1);
  double with_mount = NAN, reference = NAN;
  model_.computeLogLikelihood(beams, ParticlesAt(Pose2(1.05, 1.55, 0.0), 1), &with_mount);
  model_.computeLogLikelihood(MakeBeams({{1.85, 0.0}}, 10.0), ParticlesAt(Pose2(2.05, 1.55, 0.0), 1),
                              &reference);
  EXPECT_NEAR(with_mount, reference, 1e-6);
}

TEST(BeamModel, TruePoseScoresHigherThanDisplacedPoses) {
  const OccupancyMap map = testing::RoomMap();
  const LikelihoodField field(map, 2.0);
  LaserModelParams params;
  params.sigma_hit = 0.1;
  BeamModel model(params, map, field);
  const Pose2 truth(3.0, 2.8, 1.0);
  testing::ScanGeometry geometry;
  geometry.angle_min = -2.3;
  geometry.angle_increment = 4.6 / 60;
  geometry.beam_count = 61;
  geometry.range_max = 4.0;  // some beams see nothing: max-range readings
  BeamSelectionParams selection;
  selection.keep_max_range = true;
  SelectedBeams beams;
  ASSERT_GT(SelectBeams(testing::SimulateScan(map, truth, geometry), selection, &beams), 30);
  const std::vector<Pose2> poses = {truth, truth * Pose2(0.2, 0, 0), truth * Pose2(0, 0.2, 0),
                                    truth * Pose2(0, 0, 0.15), truth * Pose2(-0.15, 0, -0.1)};
  testing::ExpectTruePoseScoresHighest(&model, beams, poses);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
