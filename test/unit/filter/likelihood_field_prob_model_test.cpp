// Tests include/tag_amcl/filter/likelihood_field_prob_model.h: amcl's
// likelihood_field_prob, log p = sum over beams of log pz, with beam skipping.
#include "tag_amcl/filter/likelihood_field_prob_model.h"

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

OccupancyMap ColumnMap() {
  std::vector<int8_t> cells(20 * 20, 0);
  for (int j = 0; j < 20; ++j) cells[j * 20 + 15] = 100;
  return OccupancyMap(20, 20, 0.1, Pose2(), std::move(cells));
}

double Pz(double d, double range_max = 10.0) {
  return 0.95 * std::exp(-d * d / (2 * 0.2 * 0.2)) + 0.05 / range_max;
}

class LikelihoodFieldProbModelTest : public ::testing::Test {
 protected:
  using UUT = LikelihoodFieldProbModel;
  LikelihoodFieldProbModelTest() : map_(ColumnMap()), field_(map_, 2.0) {
    params_.z_hit = 0.95;
    params_.z_rand = 0.05;
    params_.sigma_hit = 0.2;
    params_.beam_skip_distance = 0.5;
    params_.beam_skip_threshold = 0.3;
    params_.beam_skip_error_threshold = 0.9;
  }
  std::vector<double> score(const ParticleSet& set, const SelectedBeams& beams) {
    UUT model(params_, field_);
    std::vector<double> ll(set.size(), NAN);
    model.computeLogLikelihood(beams, set, ll.data());
    return ll;
  }
  OccupancyMap map_;
  LikelihoodField field_;
  LaserModelParams params_;
};

TEST_F(LikelihoodFieldProbModelTest, SumOfLogsByHand) {
  // Same geometry as the likelihood_field test: d = 0 and d = 0.5 m.
  const auto ll = score(ParticlesAt(Pose2(0.55, 1.05, 0.0), 1), MakeBeams({{1.0, 0.0}, {0.5, 0.0}}, 10.0));
  EXPECT_NEAR(ll[0], std::log(0.955) + std::log(0.95 * std::exp(-3.125) + 0.005), 1e-5);
  EXPECT_NEAR(ll[0], -3.1091970, 1e-5);  // the hand value
}

TEST_F(LikelihoodFieldProbModelTest, NoBeamsGivesZero) {
  EXPECT_DOUBLE_EQ(score(ParticlesAt(Pose2(0.55, 1.05, 0.0), 1), MakeBeams({}, 10.0))[0], 0.0);
}

TEST_F(LikelihoodFieldProbModelTest, FarFromWallsWithoutRandomTermStaysFinite) {
  params_.z_rand = 0.0;
  // d clipped at 2 m with sigma 0.01: exp(-20000) underflows to 0.
  params_.sigma_hit = 0.01;
  const auto ll = score(ParticlesAt(Pose2(0.05, 1.05, M_PI), 1), MakeBeams({{1.0, 0.0}}, 10.0));
  EXPECT_TRUE(std::isfinite(ll[0])) << ll[0];
}

// Three beams from (0.55, 1.05) facing +x: A (1.0 m) and B (0.95 m) end in
// the wall column (d = 0); C (0.5 m to the left) ends in cell (5, 15), 1 m
// from the wall: an obstacle the map does not have.
const std::vector<std::pair<double, double>> kBeamsABC = {{1.0, 0.0}, {0.95, 0.0}, {0.5, M_PI / 2}};

TEST_F(LikelihoodFieldProbModelTest, WithoutBeamSkippingEveryBeamCounts) {
  params_.do_beamskip = false;
  const auto ll = score(ParticlesAt(Pose2(0.55, 1.05, 0.0), 10), MakeBeams(kBeamsABC, 10.0));
  EXPECT_NEAR(ll[0], 2 * std::log(Pz(0)) + std::log(Pz(1.0)), 1e-5);
}

TEST_F(LikelihoodFieldProbModelTest, BeamSkippingDropsABeamNoParticleExplains) {
  params_.do_beamskip = true;
  const auto ll = score(ParticlesAt(Pose2(0.55, 1.05, 0.0), 10), MakeBeams(kBeamsABC, 10.0));
  for (double v : ll) EXPECT_NEAR(v, 2 * std::log(Pz(0)), 1e-5);
}

TEST_F(LikelihoodFieldProbModelTest, BeamIsKeptOnlyWhenMoreThanTheThresholdExplainIt) {
  // Particles at (1.45, 1.05) see beam C end 0.1 m from the wall (explained)
  // and A, B end behind it, 0.8-0.9 m away (unexplained). With 10 particles
  // and threshold 0.3, a beam needs more than 3 explaining particles.
  params_.do_beamskip = true;
  const SelectedBeams beams = MakeBeams(kBeamsABC, 10.0);
  for (int explaining_c : {3, 4}) {
    ParticleSet set = ParticlesAt(Pose2(0.55, 1.05, 0.0), 10);
    for (int k = 0; k < explaining_c; ++k) set.setPose(k, Pose2(1.45, 1.05, 0.0));
    const auto ll = score(set, beams);
    const double near_wall = ll[9];  // a particle at (0.55, 1.05)
    if (explaining_c == 3) {
      EXPECT_NEAR(near_wall, 2 * std::log(Pz(0)), 1e-5) << "C must be skipped with 3 of 10";
    } else {
      EXPECT_NEAR(near_wall, 2 * std::log(Pz(0)) + std::log(Pz(1.0)), 1e-5) << "C must count with 4 of 10";
    }
  }
}

TEST_F(LikelihoodFieldProbModelTest, TooManyUnexplainedBeamsVoidSkipping) {
  // Facing away from the wall, every endpoint is off the map (d = max): all
  // beams unexplained >= 90 %, so all are used.
  params_.do_beamskip = true;
  const auto ll = score(ParticlesAt(Pose2(0.25, 1.05, M_PI), 10), MakeBeams(kBeamsABC, 10.0));
  // A and B end outside the map (d = 2 m); C ends at (0.25, 0.55): cell
  // (2, 5), 13 cells = 1.3 m from the wall.
  EXPECT_NEAR(ll[0], 2 * std::log(Pz(2.0)) + std::log(Pz(1.3)), 1e-5);
}

TEST(LikelihoodFieldProbModel, TruePoseScoresHigherThanDisplacedPoses) {
  const OccupancyMap map = testing::RoomMap();
  const LikelihoodField field(map, 2.0);
  LaserModelParams params;
  params.sigma_hit = 0.1;
  LikelihoodFieldProbModel model(params, field);
  const Pose2 truth(4.0, 1.0, -2.0);
  testing::ScanGeometry geometry;
  geometry.angle_min = -2.0;
  geometry.angle_increment = 4.0 / 80;
  geometry.beam_count = 81;
  SelectedBeams beams;
  ASSERT_GT(SelectBeams(testing::SimulateScan(map, truth, geometry), BeamSelectionParams(), &beams), 30);
  const std::vector<Pose2> poses = {truth, truth * Pose2(0.2, 0, 0), truth * Pose2(0, 0.2, 0),
                                    truth * Pose2(0, 0, 0.15)};
  testing::ExpectTruePoseScoresHighest(&model, beams, poses);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
