// Tests include/tag_amcl/filter/localizer.h: update gating, resampling
// cadence, states, and convergence on a synthetic corridor with scans
// ray-cast by the test's own simulator.
#include "tag_amcl/filter/localizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "testing/ascii_map.h"
#include "testing/pose_matchers.h"
#include "testing/scan_simulator.h"
#include "testing/worlds.h"
#include "unit/filter/room_localizer_test.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

using testing::HasErrorNaming;

// --- ValidateLocalizerParams ------------------------------------------------

TEST(ValidateLocalizerParams, DefaultsAreValid) { EXPECT_TRUE(ValidateLocalizerParams(LocalizerParams()).empty()); }

TEST(ValidateLocalizerParams, MessagesNameTheParameter) {
  const std::vector<testing::ValidationCase<LocalizerParams>> cases = {
      {"min_particles (800) must be <= max_particles (500)",
       [](LocalizerParams* p) { p->filter.min_particles = 800; p->filter.max_particles = 500; }},
      {"min_particles", [](LocalizerParams* p) { p->filter.min_particles = 0; }},
      {"max_particles", [](LocalizerParams* p) { p->filter.max_particles = 20000000; }},
      {"kld_err", [](LocalizerParams* p) { p->filter.kld_err = 1.5; }},
      {"recovery_alpha_slow", [](LocalizerParams* p) { p->filter.recovery_alpha_slow = -0.1; }},
      {"odom_alpha2", [](LocalizerParams* p) { p->motion.alpha2 = -1; }},
      {"laser_sigma_hit", [](LocalizerParams* p) { p->laser.sigma_hit = 0; }},
      {"laser_max_beams", [](LocalizerParams* p) { p->laser.beams.max_beams = 0; }},
      {"update_min_d", [](LocalizerParams* p) { p->update_min_d = -0.1; }},
      {"update_min_d", [](LocalizerParams* p) { p->update_min_d = NAN; }},
      {"update_min_a", [](LocalizerParams* p) { p->update_min_a = INFINITY; }},
      {"resample_interval", [](LocalizerParams* p) { p->resample_interval = 0; }},
      {"converged_sigma_xy", [](LocalizerParams* p) { p->converged_sigma_xy = 0; }},
      {"converged_sigma_yaw", [](LocalizerParams* p) { p->converged_sigma_yaw = -1; }},
  };
  testing::ExpectEveryCaseReported(cases, [](const LocalizerParams& p) { return ValidateLocalizerParams(p); });
}

TEST(ValidateLocalizerParams, ReportsEveryProblemAtOnce) {
  LocalizerParams p;
  p.update_min_d = -1;
  p.resample_interval = 0;
  p.motion.alpha1 = -1;
  EXPECT_EQ(ValidateLocalizerParams(p).size(), 3u);
}

// --- Localizer ------------------------------------------------------------------

// The room fixture as it is (max_particles 500); odometry equals the map
// pose in these tests.
class LocalizerTest : public testing::RoomLocalizerTest {
 protected:
  using UUT = Localizer;
  static Eigen::Matrix3d Tight() { return Eigen::Vector3d(0.01, 0.01, 0.005).asDiagonal(); }
  static Eigen::Matrix3d Wide() { return Eigen::Vector3d(1.0, 1.0, 0.5).asDiagonal(); }
};

TEST_F(LocalizerTest, ConstructorRefusesBadParametersWithTheMessages) {
  params_.filter.min_particles = 800;
  params_.filter.max_particles = 500;
  params_.resample_interval = 0;
  try {
    UUT localizer(params_, map_);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("min_particles (800) must be <= max_particles (500)"), std::string::npos) << what;
    EXPECT_NE(what.find("resample_interval"), std::string::npos) << what;
  }
}

TEST_F(LocalizerTest, UninitializedIgnoresScans) {
  UUT localizer(params_, map_);
  EXPECT_EQ(localizer.state(), LocalizationState::kUninitialized);
  EXPECT_FALSE(localizer.initialized());
  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_FALSE(u.filter_updated);
  EXPECT_FALSE(localizer.hasEstimate());
  EXPECT_EQ(localizer.updateCount(), 0u);
}

TEST_F(LocalizerTest, SetPoseStateDependsOnTheCovariance) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_EQ(localizer.particles().size(), 500u);
  localizer.setPose(truth_, Wide());
  EXPECT_EQ(localizer.state(), LocalizationState::kConverging);
  // Just over the thresholds on one axis (0.25 m, 0.15 rad).
  localizer.setPose(truth_, Eigen::Vector3d(0.01, 0.26 * 0.26, 0.01).asDiagonal());
  EXPECT_EQ(localizer.state(), LocalizationState::kConverging);
  localizer.setPose(truth_, Eigen::Vector3d(0.01, 0.01, 0.16 * 0.16).asDiagonal());
  EXPECT_EQ(localizer.state(), LocalizationState::kConverging);
  localizer.setPose(truth_, Eigen::Vector3d(0.24 * 0.24, 0.24 * 0.24, 0.14 * 0.14).asDiagonal());
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
}

TEST_F(LocalizerTest, FirstScanAfterSetPoseUpdatesWithoutMotion) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  EXPECT_FALSE(localizer.hasEstimate());
  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_TRUE(u.filter_updated);
  EXPECT_EQ(u.valid_beams, 90);
  EXPECT_EQ(u.used_beams, 30);
  EXPECT_TRUE(localizer.hasEstimate());
  EXPECT_TRUE(PoseNear(localizer.estimate(), truth_, 0.05, 0.03));
  EXPECT_EQ(localizer.updateCount(), 1u);
}

TEST_F(LocalizerTest, NoUpdateWithoutMotion) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  EXPECT_EQ(localizer.updateCount(), 1u);
}

TEST_F(LocalizerTest, UpdatesWhenTheDistanceOrTheHeadingPassesItsThreshold) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  Pose2 odom = truth_;
  ASSERT_TRUE(localizer.processScan(odom, scanAt(odom)).filter_updated);

  auto moved = [&](double dx, double dy, double dyaw) {
    odom = Pose2(odom.x + dx, odom.y + dy, NormalizeAngle(odom.yaw + dyaw));
    return localizer.processScan(odom, scanAt(odom)).filter_updated;
  };
  EXPECT_FALSE(moved(0.15, 0.0, 0.0));   // 0.15 < 0.2 in x
  EXPECT_TRUE(moved(0.1, 0.0, 0.0));     // 0.25 since the last update: the reference is the last update
  EXPECT_FALSE(moved(0.0, -0.19, 0.0));
  EXPECT_TRUE(moved(0.0, -0.02, 0.0));   // 0.21 along -y
  // update_min_d is the distance travelled (amcl's documentation; amcl's
  // code compares |dx| and |dy| separately): 0.14 on both axes is 0.198 m,
  // 0.15 on both is 0.212 m.
  EXPECT_FALSE(moved(0.14, 0.14, 0.0));
  EXPECT_TRUE(moved(0.01, 0.01, 0.0));
  EXPECT_TRUE(moved(0.15, -0.15, 0.0));
  EXPECT_FALSE(moved(0.0, 0.0, 0.45));
  EXPECT_TRUE(moved(0.0, 0.0, 0.1));     // 0.55 rad > 0.5
  EXPECT_FALSE(moved(0.0, 0.0, -0.45));
  EXPECT_TRUE(moved(0.0, 0.0, -0.1));    // turning back counts too
  EXPECT_EQ(localizer.updateCount(), 7u);
}

TEST_F(LocalizerTest, HeadingThresholdAcrossThePiSeam) {
  UUT localizer(params_, map_);
  const Pose2 start(1.0, 2.5, M_PI - 0.1);
  localizer.setPose(start, Tight());
  ASSERT_TRUE(localizer.processScan(start, scanAt(start)).filter_updated);
  // M_PI - 0.1 -> -M_PI + 0.1 is a 0.2 rad turn, not 6.08 rad.
  const Pose2 turned(1.0, 2.5, -M_PI + 0.1);
  EXPECT_FALSE(localizer.processScan(turned, scanAt(turned)).filter_updated);
}

TEST_F(LocalizerTest, RequestNoMotionUpdateForcesOneUpdate) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  localizer.requestNoMotionUpdate();
  EXPECT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  EXPECT_FALSE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  EXPECT_EQ(localizer.updateCount(), 2u);
}

TEST_F(LocalizerTest, ResampleInterval) {
  for (int interval : {1, 2, 3}) {
    params_.resample_interval = interval;
    UUT localizer(params_, map_);
    localizer.setPose(truth_, Tight());
    std::vector<bool> resampled;
    for (int k = 0; k < 6; ++k) {
      localizer.requestNoMotionUpdate();
      const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
      ASSERT_TRUE(u.filter_updated);
      resampled.push_back(u.resampled);
    }
    for (int k = 0; k < 6; ++k) EXPECT_EQ(resampled[k], (k + 1) % interval == 0) << "interval " << interval << " update " << k + 1;
  }
}

TEST_F(LocalizerTest, ScanWithoutValidBeamsCarriesTheMotionButIsNotWeighed) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  LaserScan blind = scanAt(truth_);
  blind.ranges.assign(blind.ranges.size(), std::nanf(""));
  const ScanUpdate first = localizer.processScan(truth_, blind);
  EXPECT_TRUE(first.filter_updated);
  EXPECT_EQ(first.valid_beams, 0);
  EXPECT_EQ(first.used_beams, 0);
  EXPECT_FALSE(first.resampled);
  const Pose2 moved = truth_ * Pose2(0.5, 0, 0);
  EXPECT_TRUE(localizer.processScan(moved, blind).filter_updated);
  EXPECT_FALSE(localizer.processScan(moved, blind).resampled);
  // The particles moved with odometry.
  EXPECT_TRUE(PoseNear(localizer.spread().mean, moved, 0.05, 0.03));
}

TEST_F(LocalizerTest, EstimateAndMapToOdom) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  // Odometry frame offset from the map: the robot is at `odom` in odom.
  const Pose2 map_to_odom_true(0.7, -0.4, 0.3);
  const Pose2 odom = map_to_odom_true.inverse() * truth_;
  ASSERT_TRUE(localizer.processScan(odom, scanAt(truth_)).filter_updated);
  EXPECT_TRUE(PoseNear(localizer.estimate(), truth_, 0.05, 0.03));
  EXPECT_TRUE(PoseNear(localizer.mapToOdom(), map_to_odom_true, 0.06, 0.03));
  EXPECT_TRUE(PoseNear(localizer.poseAt(odom), localizer.estimate(), 1e-9));
  // Between updates the pose moves with odometry.
  const Pose2 odom_later = odom * Pose2(0.1, 0, 0.1);
  EXPECT_FALSE(localizer.processScan(odom_later, scanAt(map_to_odom_true * odom_later)).filter_updated);
  EXPECT_TRUE(PoseNear(localizer.poseAt(odom_later), localizer.estimate() * Pose2(0.1, 0, 0.1), 1e-9));
  EXPECT_GT(localizer.covariance()(0, 0), 0.0);
}

TEST_F(LocalizerTest, ReconfigureKeepsTheSetTheStateAndTheEstimate) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  const std::vector<Pose2> before = [&] {
    std::vector<Pose2> poses;
    for (size_t i = 0; i < localizer.particles().size(); ++i) poses.push_back(localizer.particles().pose(i));
    return poses;
  }();
  const Pose2 estimate = localizer.estimate();
  LocalizerParams next = params_;
  next.laser.beams.max_beams = 12;
  next.laser.likelihood_max_dist = 1.0;
  next.laser.type = LaserModelType::kLikelihoodFieldProb;
  next.motion.type = MotionModelType::kOmniCorrected;
  next.filter.max_particles = 200;
  next.kidnap.max_scan_conflict = 0.5;
  next.random_seed = 99;  // not reconfigurable: stays
  localizer.reconfigure(next);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  ASSERT_EQ(localizer.particles().size(), before.size());
  for (size_t i = 0; i < before.size(); ++i) ASSERT_TRUE(PoseNear(localizer.particles().pose(i), before[i], 0.0));
  EXPECT_TRUE(PoseNear(localizer.estimate(), estimate, 0.0));
  EXPECT_DOUBLE_EQ(localizer.likelihoodField().maxDistance(), 1.0);
  EXPECT_EQ(localizer.params().random_seed, 1u);
  EXPECT_EQ(localizer.params().kidnap.max_scan_conflict, 0.5);
  // The next update scores the new number of beams and resamples to the new ceiling.
  const Pose2 moved = truth_ * Pose2(0.3, 0.0, 0.0);
  const ScanUpdate u = localizer.processScan(moved, scanAt(moved));
  ASSERT_TRUE(u.filter_updated);
  EXPECT_EQ(u.used_beams, 12);
  localizer.processScan(moved * Pose2(0.3, 0.0, 0.0), scanAt(moved * Pose2(0.3, 0.0, 0.0)));
  EXPECT_LE(localizer.particles().size(), 200u);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
}

TEST_F(LocalizerTest, ReconfigureRefusesBadParametersAndKeepsTheOldOnes) {
  UUT localizer(params_, map_);
  LocalizerParams bad = params_;
  bad.filter.min_particles = 900;
  EXPECT_THROW(localizer.reconfigure(bad), std::invalid_argument);
  EXPECT_EQ(localizer.params().filter.min_particles, params_.filter.min_particles);
}

TEST_F(LocalizerTest, ResetGoesBackToUninitialized) {
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Tight());
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  localizer.requestNoMotionUpdate();
  localizer.reset();
  EXPECT_EQ(localizer.state(), LocalizationState::kUninitialized);
  EXPECT_FALSE(localizer.hasEstimate());
  EXPECT_EQ(localizer.particles().size(), 0u);
  EXPECT_TRUE(PoseNear(localizer.mapToOdom(), Pose2(), 0.0));
  EXPECT_FALSE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  // A new pose works as from scratch (no stale forced update).
  localizer.setPose(truth_, Tight());
  EXPECT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  EXPECT_FALSE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
}

TEST_F(LocalizerTest, GlobalLocalizationWithoutFreeCellsFails) {
  UUT localizer(params_, std::make_shared<const OccupancyMap>(testing::UniformMap(20, 20, 0.1, 100)));
  EXPECT_FALSE(localizer.globalLocalization());
  EXPECT_EQ(localizer.state(), LocalizationState::kUninitialized);
  EXPECT_EQ(localizer.particles().size(), 0u);
}

TEST_F(LocalizerTest, GlobalLocalizationSpreadsOverFreeSpace) {
  UUT localizer(params_, map_);
  ASSERT_TRUE(localizer.globalLocalization());
  EXPECT_EQ(localizer.state(), LocalizationState::kGlobal);
  ASSERT_EQ(localizer.particles().size(), 500u);
  for (size_t i = 0; i < 500; ++i) {
    int ci, cj;
    map_->worldToCell(localizer.particles().x()[i], localizer.particles().y()[i], &ci, &cj);
    ASSERT_TRUE(map_->isFree(ci, cj));
  }
  // Still wide after one scan: GLOBAL -> CONVERGING.
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  EXPECT_EQ(localizer.state(), LocalizationState::kConverging);
}

TEST_F(LocalizerTest, ConvergingBecomesTrackingOnceTight) {
  params_.resample_interval = 1;
  UUT localizer(params_, map_);
  localizer.setPose(truth_, Eigen::Vector3d(0.3 * 0.3, 0.3 * 0.3, 0.2 * 0.2).asDiagonal());
  ASSERT_EQ(localizer.state(), LocalizationState::kConverging);
  for (int k = 0; k < 15 && localizer.state() != LocalizationState::kTracking; ++k) {
    localizer.requestNoMotionUpdate();
    localizer.processScan(truth_, scanAt(truth_));
  }
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_TRUE(PoseNear(localizer.estimate(), truth_, 0.1, 0.05));
}

TEST_F(LocalizerTest, SameSeedSameEstimate) {
  auto run = [this](uint64_t seed) {
    params_.random_seed = seed;
    UUT localizer(params_, map_);
    localizer.setPose(truth_, Wide());
    Pose2 odom = truth_;
    for (int k = 0; k < 5; ++k) {
      odom = odom * Pose2(0.25, 0, 0.05);
      localizer.processScan(odom, scanAt(odom));
    }
    return localizer.estimate();
  };
  EXPECT_TRUE(PoseNear(run(5), run(5), 0.0));
  EXPECT_FALSE(PoseNear(run(5), run(6), 1e-9));
}

// --- Convergence on a synthetic corridor --------------------------------------

Pose2 CorridorTruth(double s) {
  // Along the corridor centre line with a gentle weave: x = 1 + s, y = 2 + 0.3 sin(s / 2).
  const double x = 1.0 + s, y = 2.0 + 0.3 * std::sin(s / 2.0);
  return Pose2(x, y, std::atan(0.15 * std::cos(s / 2.0)));
}

struct ConvergenceCase {
  const char* name;
  LaserModelType laser;
  MotionModelType motion;
};

class LocalizerConvergence : public ::testing::TestWithParam<ConvergenceCase> {};

TEST_P(LocalizerConvergence, ConvergesFromAPerturbedStartOnACorridor) {
  auto map = std::make_shared<const OccupancyMap>(testing::CorridorMap());
  LocalizerParams params;
  params.filter.min_particles = 500;
  params.filter.max_particles = 3000;
  params.motion.type = GetParam().motion;
  params.motion.alpha1 = params.motion.alpha2 = params.motion.alpha3 = params.motion.alpha4 = 0.02;
  params.motion.alpha5 = 0.02;
  params.laser.type = GetParam().laser;
  params.laser.beams.max_beams = 60;
  params.laser.sigma_hit = 0.1;
  params.update_min_d = 0.1;
  params.update_min_a = 0.2;
  params.resample_interval = 1;
  params.random_seed = 42;
  Localizer localizer(params, map);

  testing::ScanGeometry geometry;
  geometry.angle_min = -3 * M_PI / 4;
  geometry.angle_increment = (3 * M_PI / 2) / 180;
  geometry.beam_count = 181;
  geometry.range_max = 8.0;
  geometry.laser_in_base = Pose2(0.1, 0.0, 0.0);

  // The odometry frame is offset from the map; odometry itself is exact.
  const Pose2 map_to_odom(1.0, -3.0, 0.7);
  const Pose2 start = CorridorTruth(0.0);
  const Pose2 guess = start * Pose2(0.3, -0.25, 0.15);
  ASSERT_GT(std::hypot(guess.x - start.x, guess.y - start.y), 0.35);
  localizer.setPose(guess, Eigen::Vector3d(0.3 * 0.3, 0.3 * 0.3, 0.2 * 0.2).asDiagonal());
  ASSERT_EQ(localizer.state(), LocalizationState::kConverging);

  double worst_late_error = 0.0, worst_late_yaw = 0.0;
  const int steps = 200;  // 0.05 m per scan over 10 m
  for (int k = 0; k <= steps; ++k) {
    const Pose2 truth = CorridorTruth(0.05 * k);
    const Pose2 odom = map_to_odom.inverse() * truth;
    localizer.processScan(odom, testing::SimulateScan(*map, truth, geometry));
    if (k >= steps / 2) {
      const Pose2 est = localizer.poseAt(odom);
      worst_late_error = std::max(worst_late_error, std::hypot(est.x - truth.x, est.y - truth.y));
      worst_late_yaw = std::max(worst_late_yaw, std::fabs(AngleDiff(est.yaw, truth.yaw)));
    }
  }
  const Pose2 final_truth = CorridorTruth(0.05 * steps);
  const Pose2 final_odom = map_to_odom.inverse() * final_truth;
  EXPECT_TRUE(PoseNear(localizer.poseAt(final_odom), final_truth, 0.1, 0.05));
  EXPECT_TRUE(PoseNear(localizer.mapToOdom(), map_to_odom, 0.15, 0.05));
  EXPECT_LT(worst_late_error, 0.15);
  EXPECT_LT(worst_late_yaw, 0.07);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_GT(localizer.updateCount(), 50u);
}

INSTANTIATE_TEST_SUITE_P(
    Models, LocalizerConvergence,
    ::testing::Values(
        ConvergenceCase{"LikelihoodFieldDiff", LaserModelType::kLikelihoodField, MotionModelType::kDiffCorrected},
        ConvergenceCase{"LikelihoodFieldOmni", LaserModelType::kLikelihoodField, MotionModelType::kOmniCorrected},
        ConvergenceCase{"LikelihoodFieldProb", LaserModelType::kLikelihoodFieldProb, MotionModelType::kDiffCorrected},
        ConvergenceCase{"Beam", LaserModelType::kBeam, MotionModelType::kDiffCorrected}),
    [](const ::testing::TestParamInfo<ConvergenceCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
