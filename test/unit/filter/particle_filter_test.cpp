// Tests include/tag_amcl/filter/particle_filter.h.
#include "tag_amcl/filter/particle_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tag_amcl/filter/kld_sampling.h"
#include "testing/ascii_map.h"
#include "testing/fake_sensor_model.h"
#include "testing/particle_stats.h"
#include "testing/pose_matchers.h"
#include "testing/scan_simulator.h"
#include "testing/validation_cases.h"

namespace tag_amcl {
namespace {

using testing::ComputeSampleStats;
using testing::FakeSensorModel;
using testing::PoseNear;

// Any non-empty beam set: the fake sensor model ignores it.
SelectedBeams SomeBeams() { return testing::MakeBeams({{1.0, 0.0}}, 10.0); }

int CountFartherThan(const ParticleSet& set, const Pose2& centre, double radius) {
  int n = 0;
  for (size_t i = 0; i < set.size(); ++i) n += std::hypot(set.x()[i] - centre.x, set.y()[i] - centre.y) > radius;
  return n;
}

class ParticleFilterTest : public ::testing::Test {
 protected:
  using UUT = ParticleFilter;
  // A 20 m x 20 m free box.
  ParticleFilterTest() : map_(testing::BoxMap(200, 200, 0.1)), rng_(17) {}
  ParticleFilterParams params(int min_particles, int max_particles) const {
    ParticleFilterParams p;
    p.min_particles = min_particles;
    p.max_particles = max_particles;
    return p;
  }
  OccupancyMap map_;
  Rng rng_;
};

TEST_F(ParticleFilterTest, ValidParamsByDefault) {
  EXPECT_TRUE(ValidateParticleFilterParams(ParticleFilterParams()).empty());
}

TEST_F(ParticleFilterTest, ValidationNamesTheParameter) {
  ParticleFilterParams p;
  p.min_particles = 800;
  p.max_particles = 500;
  auto errors = ValidateParticleFilterParams(p);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectErrorsAre(errors, {"min_particles (800) must be <= max_particles (500)"}));

  p = ParticleFilterParams();
  p.kld_err = 0.0;
  p.kld_z = -1;
  p.recovery_alpha_slow = 0.1;
  p.recovery_alpha_fast = 0.05;
  errors = ValidateParticleFilterParams(p);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("kld_err"), std::string::npos);
  EXPECT_NE(errors[1].find("kld_z"), std::string::npos);
  EXPECT_NE(errors[2].find("recovery_alpha_fast (0.05"), std::string::npos) << errors[2];
  EXPECT_NE(errors[2].find("recovery_alpha_slow (0.1"), std::string::npos) << errors[2];
}

TEST_F(ParticleFilterTest, InitGaussianStatistics) {
  UUT filter(params(100, 20000), map_, &rng_);
  Eigen::Matrix3d cov;
  cov << 0.04, 0.03, 0.0,  //
      0.03, 0.09, 0.0,     //
      0.0, 0.0, 0.01;
  filter.initGaussian(Pose2(1, 2, 0.5), cov);
  const ParticleSet& set = filter.particles();
  ASSERT_EQ(set.size(), 20000u);
  const auto s = ComputeSampleStats(set);
  EXPECT_TRUE(PoseNear(s.mean, Pose2(1, 2, 0.5), 0.01, 0.005));
  EXPECT_NEAR(s.sd_x, 0.2, 0.2 * 0.03);
  EXPECT_NEAR(s.sd_y, 0.3, 0.3 * 0.03);
  EXPECT_NEAR(s.cov_xy, 0.03, 0.003);
  EXPECT_NEAR(s.sd_yaw, 0.1, 0.1 * 0.03);
  for (size_t i = 0; i < set.size(); ++i) ASSERT_DOUBLE_EQ(set.weight()[i], 1.0 / 20000);
}

TEST_F(ParticleFilterTest, InitGaussianCountZeroCovarianceAndYawWrap) {
  UUT filter(params(10, 1000), map_, &rng_);
  filter.initGaussian(Pose2(3, 4, M_PI - 0.01), Eigen::Matrix3d::Zero(), 123);
  ASSERT_EQ(filter.particles().size(), 123u);
  for (size_t i = 0; i < 123; ++i) ASSERT_TRUE(PoseNear(filter.particles().pose(i), Pose2(3, 4, M_PI - 0.01), 0.0));

  filter.initGaussian(Pose2(0, 0, M_PI - 0.01), Eigen::Vector3d(0, 0, 0.04).asDiagonal());
  ASSERT_EQ(filter.particles().size(), 1000u);
  int wrapped = 0;
  for (size_t i = 0; i < 1000; ++i) {
    const double yaw = filter.particles().yaw()[i];
    ASSERT_GE(yaw, -M_PI);
    ASSERT_LT(yaw, M_PI);
    wrapped += yaw < 0;
  }
  EXPECT_GT(wrapped, 300);  // about half cross the seam
}

TEST_F(ParticleFilterTest, InitGaussianToleratesTinyNegativeVariance) {
  UUT filter(params(10, 1000), map_, &rng_);
  filter.initGaussian(Pose2(1, 1, 0), Eigen::Vector3d(0.01, -1e-12, 0.0).asDiagonal());
  const auto s = ComputeSampleStats(filter.particles());
  EXPECT_TRUE(std::isfinite(s.sd_x) && std::isfinite(s.sd_y));
  EXPECT_LT(s.sd_y, 1e-5);
  EXPECT_NEAR(s.sd_x, 0.1, 0.01);
}

TEST_F(ParticleFilterTest, InitUniformOnFreeCells) {
  const OccupancyMap room = testing::MapFromAscii({"#####",
                                                   "#..?#",
                                                   "#.#.#",
                                                   "#####"},
                                                  0.5);
  UUT filter(params(10, 500), room, &rng_);
  EXPECT_TRUE(filter.hasFreeSpace());
  ASSERT_TRUE(filter.initUniform());
  ASSERT_EQ(filter.particles().size(), 500u);
  for (size_t i = 0; i < 500; ++i) {
    int ci, cj;
    room.worldToCell(filter.particles().x()[i], filter.particles().y()[i], &ci, &cj);
    ASSERT_TRUE(room.inBounds(ci, cj) && room.isFree(ci, cj));
    ASSERT_DOUBLE_EQ(filter.particles().weight()[i], 1.0 / 500);
  }
}

TEST_F(ParticleFilterTest, InitUniformFailsWithoutFreeCellsAndKeepsTheSet) {
  const OccupancyMap solid = testing::UniformMap(10, 10, 0.1, 100);
  UUT filter(params(10, 500), solid, &rng_);
  EXPECT_FALSE(filter.hasFreeSpace());
  filter.initGaussian(Pose2(1, 1, 0), Eigen::Matrix3d::Zero(), 50);
  EXPECT_FALSE(filter.initUniform());
  ASSERT_EQ(filter.particles().size(), 50u);
  EXPECT_TRUE(PoseNear(filter.particles().pose(49), Pose2(1, 1, 0), 0.0));
}

TEST_F(ParticleFilterTest, ApplyMotionMovesEveryParticle) {
  UUT filter(params(10, 100), map_, &rng_);
  filter.initGaussian(Pose2(1, 1, M_PI / 2), Eigen::Matrix3d::Zero(), 10);
  MotionModelParams zero;
  zero.alpha1 = zero.alpha2 = zero.alpha3 = zero.alpha4 = zero.alpha5 = 0;
  const auto model = CreateMotionModel(zero);
  filter.applyMotion(*model, Pose2(5, 5, 0), Pose2(6, 5, 0));
  for (size_t i = 0; i < 10; ++i) EXPECT_TRUE(PoseNear(filter.particles().pose(i), Pose2(1, 2, M_PI / 2), 1e-12));
}

// --- Measurement --------------------------------------------------------------

TEST_F(ParticleFilterTest, MeasurementWithoutBeamsChangesNothing) {
  UUT filter(params(3, 3), map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Identity());
  filter.mutableParticles().weight()[0] = 0.7;
  FakeSensorModel model([](size_t, const Pose2&) { return -5.0; });
  EXPECT_FALSE(filter.applyMeasurement(&model, testing::MakeBeams({}, 10.0)));
  EXPECT_EQ(model.calls(), 0);
  EXPECT_DOUBLE_EQ(filter.particles().weight()[0], 0.7);
}

TEST_F(ParticleFilterTest, WeightsFollowTheLikelihoods) {
  UUT filter(params(3, 3), map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Identity());
  const std::vector<double> ll = {0.0, -INFINITY, std::log(3.0)};
  FakeSensorModel model([&ll](size_t i, const Pose2&) { return ll[i]; });
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  EXPECT_NEAR(filter.particles().weight()[0], 0.25, 1e-12);
  EXPECT_EQ(filter.particles().weight()[1], 0.0);
  EXPECT_NEAR(filter.particles().weight()[2], 0.75, 1e-12);
}

TEST_F(ParticleFilterTest, PriorWeightsAreMultiplied) {
  UUT filter(params(2, 2), map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Identity());
  filter.mutableParticles().weight()[0] = 0.8;
  filter.mutableParticles().weight()[1] = 0.2;
  FakeSensorModel model([](size_t i, const Pose2&) { return i == 0 ? std::log(1.0) : std::log(2.0); });
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  // 0.8 * 1 : 0.2 * 2 = 2 : 1.
  EXPECT_NEAR(filter.particles().weight()[0], 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(filter.particles().weight()[1], 1.0 / 3.0, 1e-12);
}

TEST_F(ParticleFilterTest, VeryNegativeLogLikelihoodsDoNotUnderflow) {
  UUT filter(params(2, 2), map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Identity());
  FakeSensorModel model([](size_t i, const Pose2&) { return i == 0 ? -1000.0 : -1001.0; });
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  EXPECT_NEAR(filter.particles().weight()[0], 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
}

TEST_F(ParticleFilterTest, NoParticleSupportedGivesUniformWeights) {
  UUT filter(params(4, 4), map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Identity());
  filter.mutableParticles().weight()[0] = 0.97;
  for (int i = 1; i < 4; ++i) filter.mutableParticles().weight()[i] = 0.01;
  FakeSensorModel model([](size_t, const Pose2&) { return -INFINITY; });
  EXPECT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(filter.particles().weight()[i], 0.25);
}

TEST_F(ParticleFilterTest, AllZeroWeightsAfterMeasurementGiveUniform) {
  UUT filter(params(4, 4), map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Identity());
  // Prior mass only on particle 0, which the scan rules out.
  for (int i = 0; i < 4; ++i) filter.mutableParticles().weight()[i] = i == 0 ? 1.0 : 0.0;
  FakeSensorModel model([](size_t i, const Pose2&) { return i == 0 ? -INFINITY : 0.0; });
  EXPECT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(filter.particles().weight()[i], 0.25);
  // NaN likelihoods count as unsupported.
  FakeSensorModel nan_model([](size_t, const Pose2&) { return NAN; });
  EXPECT_TRUE(filter.applyMeasurement(&nan_model, SomeBeams()));
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(filter.particles().weight()[i], 0.25);
}

TEST_F(ParticleFilterTest, RecoveryAveragesFollowTheMeanLikelihood) {
  ParticleFilterParams p = params(10, 10);
  p.recovery_alpha_slow = 0.1;
  p.recovery_alpha_fast = 0.5;
  UUT filter(p, map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Zero());
  FakeSensorModel model([](size_t, const Pose2&) { return std::log(0.5); });
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  EXPECT_GT(filter.wSlow(), 0.0);
  EXPECT_DOUBLE_EQ(filter.wSlow(), filter.wFast());  // both start at the first average
  const double first = filter.wSlow();
  filter.mutableParticles().setUniformWeights();
  model.set([](size_t, const Pose2&) { return std::log(0.1); });
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  // The average dropped to a fifth: slow = 1 + 0.1 (0.2 - 1) = 0.92,
  // fast = 1 + 0.5 (0.2 - 1) = 0.6 (in units of the first average).
  EXPECT_NEAR(filter.wSlow() / first, 0.92, 1e-12);
  EXPECT_NEAR(filter.wFast() / first, 0.6, 1e-12);
  filter.resetRecovery();
  EXPECT_EQ(filter.wSlow(), 0.0);
  EXPECT_EQ(filter.wFast(), 0.0);
}

TEST_F(ParticleFilterTest, RecoveryOffKeepsAveragesAtZero) {
  UUT filter(params(10, 10), map_, &rng_);
  filter.initGaussian(Pose2(), Eigen::Matrix3d::Zero());
  FakeSensorModel model([](size_t, const Pose2&) { return std::log(0.5); });
  filter.applyMeasurement(&model, SomeBeams());
  EXPECT_EQ(filter.wSlow(), 0.0);
  EXPECT_EQ(filter.wFast(), 0.0);
}

// --- Resampling ---------------------------------------------------------------

TEST_F(ParticleFilterTest, ResampleShrinksAConcentratedSetToTheKldBound) {
  // 1000 particles on exactly two poses in neighbouring bins: k = 2 bins,
  // bound = ceil(50 * 1.9273) = 97 (kld_err 0.01, kld_z 0.99).
  for (const auto& [min_particles, expected] : {std::pair<int, size_t>{50, 97}, {100, 100}}) {
    UUT filter(params(min_particles, 1000), map_, &rng_);
    filter.initGaussian(Pose2(5.1, 5.1, 0.05), Eigen::Matrix3d::Zero());
    for (size_t i = 0; i < 1000; i += 2) filter.mutableParticles().setPose(i, Pose2(5.6, 5.1, 0.05));
    ASSERT_TRUE(filter.resample());
    EXPECT_EQ(filter.particles().size(), expected) << "min_particles " << min_particles;
    for (size_t i = 0; i < filter.particles().size(); ++i) {
      ASSERT_DOUBLE_EQ(filter.particles().weight()[i], 1.0 / expected);
    }
  }
}

TEST_F(ParticleFilterTest, ResampleShrinksAGaussianCloud) {
  UUT filter(params(100, 5000), map_, &rng_);
  filter.initGaussian(Pose2(5.0, 5.0, 0.0), Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal());
  ASSERT_EQ(filter.particles().size(), 5000u);
  ASSERT_TRUE(filter.resample());
  EXPECT_LT(filter.particles().size(), 1500u);
  EXPECT_GE(filter.particles().size(), 100u);
}

TEST_F(ParticleFilterTest, ResampleKeepsASpreadSetLarge) {
  UUT filter(params(100, 2000), map_, &rng_);
  ASSERT_TRUE(filter.initUniform());
  ASSERT_TRUE(filter.resample());
  EXPECT_EQ(filter.particles().size(), 2000u);
}

TEST_F(ParticleFilterTest, ResampleGrowsASmallSpreadSet) {
  UUT filter(params(10, 3000), map_, &rng_);
  filter.initGaussian(Pose2(10, 10, 0), Eigen::Vector3d(4.0, 4.0, 1.0).asDiagonal(), 50);
  ASSERT_TRUE(filter.resample());
  // 50 distinct poses in up to 50 bins: KldSampleBound(50) = 2936.
  EXPECT_GT(filter.particles().size(), 2000u);
}

TEST_F(ParticleFilterTest, ResampleFollowsTheWeights) {
  UUT filter(params(1000, 1000), map_, &rng_);
  filter.initGaussian(Pose2(2, 2, 0), Eigen::Matrix3d::Zero());
  ParticleSet& set = filter.mutableParticles();
  for (size_t i = 0; i < 1000; ++i) set.weight()[i] = 0.1 / 500;  // particles at A: 10 %
  for (size_t i = 500; i < 1000; ++i) {
    set.setPose(i, Pose2(8, 8, 0));  // particles at B: 90 %
    set.weight()[i] = 0.9 / 500;
  }
  ASSERT_TRUE(filter.resample());
  ASSERT_EQ(filter.particles().size(), 1000u);
  EXPECT_NEAR(CountFartherThan(filter.particles(), Pose2(8, 8, 0), 0.01), 100, 1);
}

TEST_F(ParticleFilterTest, SelectiveResamplingSkipsWhenWeightsAreEven) {
  ParticleFilterParams p = params(100, 500);
  p.selective_resampling = true;
  UUT filter(p, map_, &rng_);
  filter.initGaussian(Pose2(5, 5, 0), Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal());
  EXPECT_FALSE(filter.resample());
  EXPECT_EQ(filter.particles().size(), 500u);
  // One dominant particle: N_eff ~ 1 < 0.5 N -> resample.
  for (size_t i = 0; i < 500; ++i) filter.mutableParticles().weight()[i] = i == 7 ? 1.0 : 1e-9;
  EXPECT_TRUE(filter.resample());
}

TEST_F(ParticleFilterTest, ResampleOfAnEmptySetDoesNothing) {
  UUT filter(params(10, 100), map_, &rng_);
  EXPECT_FALSE(filter.resample());
  EXPECT_TRUE(filter.clusters().empty());
}

TEST_F(ParticleFilterTest, RecoveryInjectsRandomParticlesWhenTheFastAverageDrops) {
  ParticleFilterParams p = params(500, 500);  // fixed size
  p.recovery_alpha_slow = 0.001;
  p.recovery_alpha_fast = 0.1;
  UUT filter(p, map_, &rng_);
  const Pose2 centre(10, 10, 0);
  filter.initGaussian(centre, Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal());
  FakeSensorModel model([](size_t, const Pose2&) { return 0.0; });
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  ASSERT_TRUE(filter.resample());
  EXPECT_EQ(CountFartherThan(filter.particles(), centre, 1.0), 0) << "no injection while w_fast == w_slow";

  // The scan suddenly fits 1000x worse: w_fast / w_slow ~ 0.9 -> ~10 % random.
  model.set([](size_t, const Pose2&) { return std::log(1e-3); });
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  EXPECT_LT(filter.wFast(), 0.95 * filter.wSlow());
  ASSERT_TRUE(filter.resample());
  const int injected = CountFartherThan(filter.particles(), centre, 1.0);
  EXPECT_GT(injected, 20);
  EXPECT_LT(injected, 100);
  // Injected particles lie on free cells.
  for (size_t i = 0; i < filter.particles().size(); ++i) {
    int ci, cj;
    map_.worldToCell(filter.particles().x()[i], filter.particles().y()[i], &ci, &cj);
    ASSERT_TRUE(map_.inBounds(ci, cj) && map_.isFree(ci, cj));
  }
  // amcl: the averages restart after an injection (a burst, not a stream).
  EXPECT_EQ(filter.wSlow(), 0.0);
  EXPECT_EQ(filter.wFast(), 0.0);
}

TEST_F(ParticleFilterTest, NoInjectionWithoutRecovery) {
  UUT filter(params(500, 500), map_, &rng_);
  const Pose2 centre(10, 10, 0);
  filter.initGaussian(centre, Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal());
  FakeSensorModel model([](size_t, const Pose2&) { return 0.0; });
  filter.applyMeasurement(&model, SomeBeams());
  filter.resample();
  model.set([](size_t, const Pose2&) { return std::log(1e-3); });
  filter.applyMeasurement(&model, SomeBeams());
  filter.resample();
  EXPECT_EQ(CountFartherThan(filter.particles(), centre, 1.0), 0);
}

// The augmented-MCL average must be the mean likelihood of the particles
// (Probabilistic Robotics table 8.3: w_avg = 1/M sum p(z | x_m)). The filter
// divides Σ w_i p_i of *normalised* weights by N once more (as amcl's
// pf_update_sensor does), so w_avg scales with 1/N: when KLD grows the set,
// the average drops although the scan fits exactly as well, w_fast falls
// below w_slow and random particles are injected into a healthy filter.
TEST_F(ParticleFilterTest, KldGrowthAloneDoesNotTriggerRecovery) {
  ParticleFilterParams p = params(50, 5000);
  p.recovery_alpha_slow = 0.001;
  p.recovery_alpha_fast = 0.1;
  UUT filter(p, map_, &rng_);
  const Pose2 centre(10, 10, 0);
  filter.initGaussian(centre, Eigen::Vector3d(0.09, 0.09, 0.09).asDiagonal(), 100);
  FakeSensorModel model([](size_t, const Pose2&) { return std::log(0.5); });  // always the same fit
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  ASSERT_TRUE(filter.resample());
  const size_t grown = filter.particles().size();
  ASSERT_GT(grown, 1000u) << "the test needs KLD to grow the set";
  ASSERT_TRUE(filter.applyMeasurement(&model, SomeBeams()));
  EXPECT_NEAR(filter.wFast() / filter.wSlow(), 1.0, 1e-9)
      << "same likelihood, different particle count: w_slow " << filter.wSlow() << ", w_fast "
      << filter.wFast();
  ASSERT_TRUE(filter.resample());
  EXPECT_EQ(CountFartherThan(filter.particles(), centre, 2.5), 0)
      << "random particles injected although every scan fit equally well";
}

TEST_F(ParticleFilterTest, ClustersOfTheSet) {
  UUT filter(params(10, 200), map_, &rng_);
  filter.initGaussian(Pose2(3.2, 4.2, 0.3), Eigen::Vector3d(0.0004, 0.0004, 0.0001).asDiagonal());
  const auto clusters = filter.clusters();
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_TRUE(PoseNear(clusters[0].mean, Pose2(3.2, 4.2, 0.3), 0.01, 0.01));
  EXPECT_NEAR(clusters[0].weight, 1.0, 1e-9);
  EXPECT_EQ(filter.spread().mean.x, ComputeSpread(filter.particles()).mean.x);
}

TEST_F(ParticleFilterTest, SameSeedSameRun) {
  auto run = [this](uint64_t seed) {
    Rng rng(seed);
    UUT filter(params(100, 1000), map_, &rng);
    filter.initGaussian(Pose2(5, 5, 0), Eigen::Vector3d(0.1, 0.1, 0.1).asDiagonal());
    FakeSensorModel model([](size_t, const Pose2& pose) { return -std::hypot(pose.x - 5.2, pose.y - 5.0); });
    filter.applyMeasurement(&model, SomeBeams());
    filter.resample();
    return filter.particles().pose(filter.particles().size() / 2);
  };
  EXPECT_TRUE(PoseNear(run(3), run(3), 0.0));
  EXPECT_FALSE(PoseNear(run(3), run(4), 1e-9));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
