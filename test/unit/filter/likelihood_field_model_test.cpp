// Tests include/tag_amcl/filter/likelihood_field_model.h against amcl's
// formula p = 1 + sum over beams of (z_hit exp(-d^2 / 2 sigma^2) + z_rand / range_max)^3.
#include "tag_amcl/filter/likelihood_field_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "testing/particle_stats.h"
#include "testing/scan_simulator.h"
#include "testing/worlds.h"
#include "unit/filter/sensor_model_checks.h"

namespace tag_amcl {
namespace {

using testing::MakeBeams;
using testing::ParticlesAt;

// A 2 m x 2 m map at 0.1 m, free except the column of cells i = 15
// (x in [1.5, 1.6)).
OccupancyMap ColumnMap(const Pose2& origin = Pose2()) {
  std::vector<int8_t> cells(20 * 20, 0);
  for (int j = 0; j < 20; ++j) cells[j * 20 + 15] = 100;
  return OccupancyMap(20, 20, 0.1, origin, std::move(cells));
}

LaserModelParams AmclDefaults() {
  LaserModelParams p;
  p.z_hit = 0.95;
  p.z_rand = 0.05;
  p.sigma_hit = 0.2;
  return p;
}

// The beam term by hand for an endpoint d metres from the nearest obstacle.
double Pz(double d, double range_max, double z_hit = 0.95, double z_rand = 0.05, double sigma = 0.2) {
  return z_hit * std::exp(-d * d / (2 * sigma * sigma)) + z_rand / range_max;
}

class LikelihoodFieldModelTest : public ::testing::Test {
 protected:
  using UUT = LikelihoodFieldModel;
  LikelihoodFieldModelTest() : map_(ColumnMap()), field_(map_, 2.0), model_(AmclDefaults(), field_) {}
  double score(const Pose2& pose, const SelectedBeams& beams) {
    const ParticleSet set = ParticlesAt(pose, 1);
    double ll = NAN;
    model_.computeLogLikelihood(beams, set, &ll);
    return ll;
  }
  OccupancyMap map_;
  LikelihoodField field_;
  UUT model_;
};

TEST_F(LikelihoodFieldModelTest, OneParticleTwoBeamsByHand) {
  // Particle at the centre of cell (5, 10) facing +x. Beam 1 (1.0 m) ends in
  // the wall cell (15, 10): d = 0. Beam 2 (0.5 m) ends in cell (10, 10): d =
  // 5 cells = 0.5 m.
  const SelectedBeams beams = MakeBeams({{1.0, 0.0}, {0.5, 0.0}}, 10.0);
  const double pz1 = 0.95 + 0.05 / 10.0;                               // 0.955
  const double pz2 = 0.95 * std::exp(-0.25 / (2 * 0.04)) + 0.05 / 10;  // 0.046740
  const double expected = std::log(1.0 + pz1 * pz1 * pz1 + pz2 * pz2 * pz2);  // log(1.871086)
  EXPECT_NEAR(expected, 0.6265190, 1e-6);  // the hand value
  EXPECT_NEAR(score(Pose2(0.55, 1.05, 0.0), beams), expected, 1e-6);
}

TEST_F(LikelihoodFieldModelTest, ParticleHeadingRotatesTheBeams) {
  // From (1.05, 0.55) facing +x, a 0.5 m beam ends in the wall cell (15, 5).
  const SelectedBeams one = MakeBeams({{0.5, 0.0}}, 10.0);
  EXPECT_NEAR(score(Pose2(1.05, 0.55, 0.0), one), std::log(1 + std::pow(Pz(0.0, 10), 3)), 1e-6);
  // Same beam, particle turned to face +y: endpoint (1.05, 1.05), d = 0.5.
  EXPECT_NEAR(score(Pose2(1.05, 0.55, M_PI / 2), one), std::log(1 + std::pow(Pz(0.5, 10), 3)), 1e-6);
}

TEST_F(LikelihoodFieldModelTest, EndpointOutsideTheMapUsesMaxDistance) {
  const SelectedBeams beams = MakeBeams({{1.0, M_PI}}, 10.0);  // ends at x = -0.45
  EXPECT_NEAR(score(Pose2(0.55, 1.05, 0.0), beams), std::log(1 + std::pow(Pz(2.0, 10), 3)), 1e-6);
}

TEST_F(LikelihoodFieldModelTest, RangeMaxEntersTheRandomTerm) {
  const Pose2 pose(0.55, 1.05, 0.0);
  SelectedBeams beams = MakeBeams({{0.5, 0.0}}, 10.0);
  const double at_10 = score(pose, beams);
  beams.range_max = 2.5;  // the table must be rebuilt for the new maximum
  const double at_2_5 = score(pose, beams);
  EXPECT_NEAR(at_10, std::log(1 + std::pow(Pz(0.5, 10.0), 3)), 1e-6);
  EXPECT_NEAR(at_2_5, std::log(1 + std::pow(Pz(0.5, 2.5), 3)), 1e-6);
  beams.range_max = 10.0;
  EXPECT_NEAR(score(pose, beams), at_10, 1e-12);
}

TEST_F(LikelihoodFieldModelTest, NoBeamsGivesLogOne) {
  EXPECT_DOUBLE_EQ(score(Pose2(0.55, 1.05, 0.0), MakeBeams({}, 10.0)), 0.0);
}

TEST_F(LikelihoodFieldModelTest, LaserMountOffsetIsPartOfTheEndpoints) {
  // Laser 0.5 m ahead of the base: a 0.5 m reading from a base at cell
  // (5, 10) reaches the wall.
  const LaserScan scan = testing::OneBeamScan(0.5f, Pose2(0.5, 0.0, 0.0));
  SelectedBeams beams;
  ASSERT_EQ(SelectBeams(scan, BeamSelectionParams(), &beams), 1);
  EXPECT_NEAR(score(Pose2(0.55, 1.05, 0.0), beams), std::log(1 + std::pow(Pz(0.0, 10), 3)), 1e-6);
}

TEST_F(LikelihoodFieldModelTest, ScoresEveryParticle) {
  ParticleSet set = ParticlesAt(Pose2(0.55, 1.05, 0.0), 3);
  set.setPose(1, Pose2(0.05, 1.05, 0.0));  // 1 m beam ends at cell (10, 10): d = 0.5
  const SelectedBeams beams = MakeBeams({{1.0, 0.0}}, 10.0);
  double ll[3];
  model_.computeLogLikelihood(beams, set, ll);
  EXPECT_NEAR(ll[0], std::log(1 + std::pow(Pz(0.0, 10), 3)), 1e-6);
  EXPECT_NEAR(ll[1], std::log(1 + std::pow(Pz(0.5, 10), 3)), 1e-6);
  EXPECT_DOUBLE_EQ(ll[2], ll[0]);
}

TEST(LikelihoodFieldModel, MapOriginWithYaw) {
  // The column map turned +90 deg about (2, 0): grid (gx, gy) is world
  // (2 - gy, gx). The particle at world (1.45, 0.55) facing +y sits at grid
  // (0.55, 0.55) facing grid +x: the same geometry as the unrotated test.
  const OccupancyMap map = ColumnMap(Pose2(2.0, 0.0, M_PI / 2));
  const LikelihoodField field(map, 2.0);
  LikelihoodFieldModel model(AmclDefaults(), field);
  const ParticleSet set = ParticlesAt(Pose2(1.45, 0.55, M_PI / 2), 1);
  const SelectedBeams beams = MakeBeams({{1.0, 0.0}, {0.5, 0.0}}, 10.0);
  double ll;
  model.computeLogLikelihood(beams, set, &ll);
  EXPECT_NEAR(ll, std::log(1 + std::pow(Pz(0, 10), 3) + std::pow(Pz(0.5, 10), 3)), 1e-6);
}

TEST(LikelihoodFieldModel, TruePoseScoresHigherThanDisplacedPoses) {
  const OccupancyMap map = testing::RoomMap();
  const LikelihoodField field(map, 2.0);
  LikelihoodFieldModel model(AmclDefaults(), field);
  const Pose2 truth(1.2, 2.5, 0.3);
  testing::ScanGeometry geometry;
  geometry.angle_min = -M_PI;
  geometry.angle_increment = 2 * M_PI / 90;
  geometry.beam_count = 90;
  const LaserScan scan = testing::SimulateScan(map, truth, geometry);
  BeamSelectionParams selection;
  selection.max_beams = 60;
  SelectedBeams beams;
  ASSERT_GT(SelectBeams(scan, selection, &beams), 30);
  const std::vector<Pose2> poses = {truth,
                                    truth * Pose2(0.3, 0, 0),
                                    truth * Pose2(0, -0.2, 0),
                                    truth * Pose2(0, 0, 0.2),
                                    truth * Pose2(-0.1, 0.1, -0.1)};
  testing::ExpectTruePoseScoresHighest(&model, beams, poses);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
