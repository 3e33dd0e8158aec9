// Tests the tag seeding of include/tag_amcl/filter/localizer.h (submitTagSeed,
// requestReseed, inconsistentSeedsInRow, transitionReason) and
// include/tag_amcl/filter/tag_seed.h: seeding from UNINITIALIZED, the seed
// moved through odometry, the covariance floors, the particle count against
// the map's area, and while TRACKING the consistency gate, reweight fusion,
// kidnap by disagreeing seeds, re-seeding and the ignored seeds. Scans come
// from the test's own exact ray caster (testing/scan_simulator.h).
#include "tag_amcl/filter/localizer.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/map/map_loader.h"
#include "testing/ascii_map.h"
#include "testing/particle_stats.h"
#include "testing/pose_matchers.h"
#include "testing/scan_simulator.h"
#include "testing/shared_data.h"
#include "testing/worlds.h"
#include "unit/filter/room_localizer_test.h"

namespace tag_amcl {
namespace {

using testing::ComputeSampleStats;
using testing::PoseNear;
using testing::SampleStats;

using testing::HasErrorNaming;

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Eigen::Matrix3d Sigmas(double sigma_xy, double sigma_yaw) {
  return Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_yaw * sigma_yaw).asDiagonal();
}

TagSeed MakeSeed(const Pose2& base_in_map, const Eigen::Matrix3d& covariance, const Pose2& odom_at_stamp) {
  TagSeed seed;
  seed.base_in_map = base_in_map;
  seed.covariance = covariance;
  seed.odom_at_stamp = odom_at_stamp;
  return seed;
}

// A copy of the particle poses and weights, to compare sets bit for bit.
struct Snapshot {
  std::vector<double> x, y, yaw, w;
  explicit Snapshot(const ParticleSet& s)
      : x(s.x(), s.x() + s.size()), y(s.y(), s.y() + s.size()), yaw(s.yaw(), s.yaw() + s.size()),
        w(s.weight(), s.weight() + s.size()) {}
  bool samePoses(const Snapshot& o) const { return x == o.x && y == o.y && yaw == o.yaw; }
  bool operator==(const Snapshot& o) const { return samePoses(o) && w == o.w; }
};

// --- tag_seed.h ------------------------------------------------------------------

TEST(TagSeedParams, DefaultsAreValid) { EXPECT_TRUE(ValidateTagSeedParams(TagSeedParams()).empty()); }

TEST(TagSeedParams, MessagesNameTheFieldAndTheValue) {
  const std::vector<testing::ValidationCase<TagSeedParams>> cases = {
      {"seed_particles (0) must be >= 1", [](TagSeedParams* p) { p->seed_particles = 0; }},
      {"seed_min_sigma_xy (-0.1) must be >= 0 m", [](TagSeedParams* p) { p->seed_min_sigma_xy = -0.1; }},
      {"seed_min_sigma_xy (nan)", [](TagSeedParams* p) { p->seed_min_sigma_xy = NAN; }},
      {"seed_min_sigma_xy (inf)", [](TagSeedParams* p) { p->seed_min_sigma_xy = INFINITY; }},
      {"seed_min_sigma_yaw (-1) must be >= 0 rad", [](TagSeedParams* p) { p->seed_min_sigma_yaw = -1; }},
      {"seed_consistency_chi2 (0) must be > 0", [](TagSeedParams* p) { p->seed_consistency_chi2 = 0; }},
      {"seed_consistency_chi2 (nan)", [](TagSeedParams* p) { p->seed_consistency_chi2 = NAN; }},
  };
  testing::ExpectEveryCaseReported(cases, [](const TagSeedParams& p) { return ValidateTagSeedParams(p); });
  // Zero floors are allowed (a seed trusted as given).
  TagSeedParams zero;
  zero.seed_min_sigma_xy = zero.seed_min_sigma_yaw = 0.0;
  EXPECT_TRUE(ValidateTagSeedParams(zero).empty());
}

TEST(TagSeedParams, LocalizerValidationIncludesThem) {
  LocalizerParams p;
  p.seeding.seed_particles = -5;
  EXPECT_TRUE(HasErrorNaming(ValidateLocalizerParams(p), "seed_particles (-5)"));
}

TEST(SeedFusion, ParsesAndPrintsItsNames) {
  SeedFusion f = SeedFusion::kNone;
  ASSERT_TRUE(ParseSeedFusion("reweight", &f));
  EXPECT_EQ(f, SeedFusion::kReweight);
  EXPECT_EQ(ToString(f), "reweight");
  ASSERT_TRUE(ParseSeedFusion("none", &f));
  EXPECT_EQ(f, SeedFusion::kNone);
  EXPECT_EQ(ToString(f), "none");
  f = SeedFusion::kReweight;
  EXPECT_FALSE(ParseSeedFusion("Reweight", &f));
  EXPECT_FALSE(ParseSeedFusion("", &f));
  EXPECT_EQ(f, SeedFusion::kReweight);  // unchanged on failure
}

TEST(SeedOutcome, Names) {
  EXPECT_EQ(ToString(SeedOutcome::kSeeded), "seeded");
  EXPECT_EQ(ToString(SeedOutcome::kConsistent), "consistent");
  EXPECT_EQ(ToString(SeedOutcome::kInconsistent), "inconsistent");
  EXPECT_EQ(ToString(SeedOutcome::kIgnored), "ignored");
}

// --- Localizer seeding -----------------------------------------------------------

class LocalizerSeedTest : public testing::RoomLocalizerTest {
 protected:
  LocalizerSeedTest() {
    // seed_particles differs from min (100) and max so the count says who chose it.
    params_.filter.max_particles = 2000;
    params_.seeding.seed_particles = 300;
  }

  // A scan with no usable reading: the filter update carries no weighing,
  // so the set is exactly what seeding drew.
  LaserScan blindScan() const {
    LaserScan scan = scanAt(truth_);
    scan.ranges.assign(scan.ranges.size(), std::numeric_limits<float>::quiet_NaN());
    return scan;
  }

  // Seeded at truth_ (odometry = map pose) and three more forced updates:
  // TRACKING with an estimate.
  void startTracking(Localizer* localizer) const {
    localizer->submitTagSeed(MakeSeed(truth_, Sigmas(0.05, 0.03), truth_));
    ASSERT_EQ(localizer->processScan(truth_, scanAt(truth_)).seed_outcome, SeedOutcome::kSeeded);
    for (int k = 0; k < 3; ++k) {
      localizer->requestNoMotionUpdate();
      ASSERT_TRUE(localizer->processScan(truth_, scanAt(truth_)).filter_updated);
    }
    ASSERT_EQ(localizer->state(), LocalizationState::kTracking);
    ASSERT_TRUE(PoseNear(localizer->estimate(), truth_, 0.05, 0.03));
  }

  // Another free place in the room, 2.9 m away.
  const Pose2 elsewhere_{3.6, 1.0, -2.0};
};

TEST_F(LocalizerSeedTest, TightSeedFromUninitializedDrawsSeedParticlesAndTracks) {
  Localizer localizer(params_, map_);
  ASSERT_EQ(localizer.state(), LocalizationState::kUninitialized);
  localizer.submitTagSeed(MakeSeed(truth_, Sigmas(0.05, 0.03), truth_));
  EXPECT_TRUE(localizer.hasPendingSeed());
  EXPECT_EQ(localizer.state(), LocalizationState::kUninitialized);  // applied with the next scan only

  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_FALSE(localizer.hasPendingSeed());
  EXPECT_TRUE(u.seed_applied);
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_TRUE(u.filter_updated);  // the first update follows at once
  EXPECT_FALSE(u.resampled);      // resample_interval 2
  EXPECT_EQ(localizer.particles().size(), 300u);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_EQ(localizer.transitionReason(), "seeded from tags");
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
  EXPECT_EQ(localizer.updateCount(), 1u);
  EXPECT_TRUE(localizer.hasEstimate());
  EXPECT_TRUE(PoseNear(localizer.estimate(), truth_, 0.03, 0.02));
}

TEST_F(LocalizerSeedTest, WideSeedFromUninitializedConverges) {
  Localizer localizer(params_, map_);
  localizer.submitTagSeed(MakeSeed(truth_, Sigmas(0.4, 0.3), truth_));
  const ScanUpdate u = localizer.processScan(truth_, blindScan());
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_TRUE(u.filter_updated);
  EXPECT_EQ(u.used_beams, 0);
  EXPECT_EQ(localizer.particles().size(), 300u);
  EXPECT_EQ(localizer.state(), LocalizationState::kConverging);
  EXPECT_EQ(localizer.transitionReason(), "seeded from tags");
  const SampleStats s = ComputeSampleStats(localizer.particles());
  EXPECT_NEAR(s.sd_x, 0.4, 0.06);
  EXPECT_NEAR(s.sd_y, 0.4, 0.06);
  EXPECT_NEAR(s.sd_yaw, 0.3, 0.045);
  // The scans narrow it down to TRACKING at the truth.
  for (int k = 0; k < 20 && localizer.state() != LocalizationState::kTracking; ++k) {
    localizer.requestNoMotionUpdate();
    localizer.processScan(truth_, scanAt(truth_));
  }
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_EQ(localizer.transitionReason(), "particle set converged");
  EXPECT_TRUE(PoseNear(localizer.estimate(), truth_, 0.1, 0.05));
}

TEST_F(LocalizerSeedTest, SeedIsMovedThroughOdometryFromItsStampToTheScan) {
  // Between the image and the scan odometry advanced 1 m forward and turned
  // 90 degrees left. The odometry frame is not the map frame.
  const Pose2 odom_at_image(0.5, -0.3, 0.4);
  const Pose2 odom_at_scan = odom_at_image * Pose2(1.0, 0.0, M_PI / 2);
  const Pose2 seed_at_image(2.0, 1.5, 0.0);
  // By hand: (2, 1.5, 0) moved 1 m along its x, then turned: (3, 1.5, pi/2).
  const Pose2 expected(3.0, 1.5, M_PI / 2);
  ASSERT_TRUE(PoseNear(seed_at_image * Between(odom_at_image, odom_at_scan), expected, 1e-12));

  Localizer localizer(params_, map_);
  localizer.submitTagSeed(MakeSeed(seed_at_image, Sigmas(0.05, 0.03), odom_at_image));
  const ScanUpdate u = localizer.processScan(odom_at_scan, scanAt(expected));
  ASSERT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  ASSERT_EQ(localizer.particles().size(), 300u);
  // The drawn set (unweighted, before any resampling) is centred on the moved seed:
  // standard error 0.05 / sqrt(300) = 3 mm.
  const SampleStats s = ComputeSampleStats(localizer.particles());
  EXPECT_TRUE(PoseNear(s.mean, expected, 0.012, 0.008));
  EXPECT_TRUE(PoseNear(localizer.estimate(), expected, 0.03, 0.02));
  // map -> odom follows: the scan's odometry pose maps onto the moved seed.
  EXPECT_TRUE(PoseNear(localizer.poseAt(odom_at_scan), localizer.estimate(), 1e-9));
  EXPECT_TRUE(PoseNear(localizer.mapToOdom(), expected * odom_at_scan.inverse(), 0.05, 0.02));
}

TEST_F(LocalizerSeedTest, ZeroCovarianceSeedSpreadsBySeedMinSigmas) {
  for (const auto& [floor_xy, floor_yaw] : {std::pair<double, double>{0.02, 0.0175}, {0.1, 0.05}}) {
    params_.seeding.seed_min_sigma_xy = floor_xy;
    params_.seeding.seed_min_sigma_yaw = floor_yaw;
    Localizer localizer(params_, map_);
    localizer.submitTagSeed(MakeSeed(truth_, Eigen::Matrix3d::Zero(), truth_));
    ASSERT_EQ(localizer.processScan(truth_, blindScan()).seed_outcome, SeedOutcome::kSeeded);
    ASSERT_EQ(localizer.particles().size(), 300u);
    // Sample sd of 300 normal draws: relative standard error 1 / sqrt(600) = 4 %.
    const SampleStats s = ComputeSampleStats(localizer.particles());
    EXPECT_NEAR(s.sd_x, floor_xy, 0.15 * floor_xy) << "floor " << floor_xy;
    EXPECT_NEAR(s.sd_y, floor_xy, 0.15 * floor_xy) << "floor " << floor_xy;
    EXPECT_NEAR(s.sd_yaw, floor_yaw, 0.15 * floor_yaw) << "floor " << floor_yaw;
    EXPECT_TRUE(PoseNear(s.mean, truth_, 0.3 * floor_xy, 0.3 * floor_yaw));
    EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  }
}

TEST_F(LocalizerSeedTest, FloorsOnlyRaiseTheVariances) {
  // x above the floor stays, y and yaw below it are raised; the x-y
  // correlation of the seed is kept.
  params_.seeding.seed_min_sigma_xy = 0.1;
  params_.seeding.seed_min_sigma_yaw = 0.05;
  params_.seeding.seed_particles = 2000;
  Localizer localizer(params_, map_);
  Eigen::Matrix3d covariance = Eigen::Vector3d(0.3 * 0.3, 0.01 * 0.01, 0.0).asDiagonal();
  localizer.submitTagSeed(MakeSeed(truth_, covariance, truth_));
  ASSERT_EQ(localizer.processScan(truth_, blindScan()).seed_outcome, SeedOutcome::kSeeded);
  const SampleStats s = ComputeSampleStats(localizer.particles());
  EXPECT_NEAR(s.sd_x, 0.3, 0.03);
  EXPECT_NEAR(s.sd_y, 0.1, 0.01);
  EXPECT_NEAR(s.sd_yaw, 0.05, 0.005);
  // sd_x 0.3 > converged_sigma_xy 0.25.
  EXPECT_EQ(localizer.state(), LocalizationState::kConverging);
}

// Seeds the localizer on `map` at `pose` (a free pose, scan ray-cast there)
// and returns the particle count at the seeding update.
size_t ParticlesAtSeeding(const LocalizerParams& params, std::shared_ptr<const OccupancyMap> map,
                          const Pose2& pose, size_t* after_resampling) {
  testing::ScanGeometry geometry;
  geometry.angle_min = -M_PI;
  geometry.angle_increment = 2 * M_PI / 90;
  geometry.beam_count = 90;
  Localizer localizer(params, map);
  localizer.submitTagSeed(MakeSeed(pose, Sigmas(0.05, 0.03), pose));
  const ScanUpdate u = localizer.processScan(pose, testing::SimulateScan(*map, pose, geometry));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_TRUE(u.filter_updated);
  const size_t at_seeding = localizer.particles().size();
  for (int k = 0; k < 4; ++k) {
    localizer.requestNoMotionUpdate();
    localizer.processScan(pose, testing::SimulateScan(*map, pose, geometry));
  }
  *after_resampling = localizer.particles().size();
  EXPECT_TRUE(PoseNear(localizer.estimate(), pose, 0.1, 0.05));
  return at_seeding;
}

TEST_F(LocalizerSeedTest, ParticleCountAfterSeedingDoesNotDependOnTheMapArea) {
  // The room (24 m^2) and an empty 60 m x 40 m map: 100 times the area.
  auto big = std::make_shared<const OccupancyMap>(testing::BoxMap(600, 400, 0.1));
  ASSERT_EQ(static_cast<double>(big->width()) * big->height(), 100.0 * map_->width() * map_->height());
  size_t room_later = 0, big_later = 0;
  EXPECT_EQ(ParticlesAtSeeding(params_, map_, truth_, &room_later), 300u);
  EXPECT_EQ(ParticlesAtSeeding(params_, big, Pose2(30.0, 20.0, 0.2), &big_later), 300u);
  // After two KLD resamplings the size follows the (tight) spread, not the
  // area: at most 500 (issue 5's goal) on both maps.
  EXPECT_LE(room_later, 500u);
  EXPECT_LE(big_later, 500u);
  // Uniform global localization on the big map takes max_particles instead.
  Localizer global(params_, big);
  ASSERT_TRUE(global.globalLocalization());
  EXPECT_EQ(global.particles().size(), 2000u);
}

TEST_F(LocalizerSeedTest, ParticleCountAfterSeedingOnWillowGarage) {
  const std::string yaml = testing::SharedDataFile("maps/willow-full-0.05.yaml");
  TAG_AMCL_SKIP_IF_MISSING(yaml);
  auto willow = std::make_shared<const OccupancyMap>(LoadMapFromYaml(yaml));
  // ~2750 m^2 at 0.05 m: more than 100 times the room.
  ASSERT_GT(static_cast<double>(willow->width()) * willow->height() * 0.05 * 0.05, 100.0 * 24.0);
  // A free pose with free cells all around it (0.5 m), nearest the map centre.
  Pose2 pose;
  bool found = false;
  const int ci = willow->width() / 2, cj = willow->height() / 2;
  for (int r = 0; r < 400 && !found; ++r) {
    for (int i = ci - r; i <= ci + r && !found; ++i) {
      for (int j : {cj - r, cj + r}) {
        bool clear = true;
        for (int di = -10; di <= 10 && clear; ++di)
          for (int dj = -10; dj <= 10 && clear; ++dj) clear = willow->inBounds(i + di, j + dj) && willow->isFree(i + di, j + dj);
        if (!clear) continue;
        double x, y;
        willow->cellCenter(i, j, &x, &y);
        pose = Pose2(x, y, 0.3);
        found = true;
        break;
      }
    }
  }
  ASSERT_TRUE(found);
  size_t later = 0;
  EXPECT_EQ(ParticlesAtSeeding(params_, willow, pose, &later), 300u);
  EXPECT_LE(later, 500u);
}

// --- While tracking -------------------------------------------------------------

TEST_F(LocalizerSeedTest, ConsistentSeedWithoutFusionLeavesTheSetAlone) {
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  const Snapshot before(localizer.particles());
  const Pose2 estimate_before = localizer.estimate();
  const Pose2 near_truth = truth_ * Pose2(0.03, -0.02, 0.01);
  localizer.submitTagSeed(MakeSeed(near_truth, Sigmas(0.05, 0.03), truth_));
  // No motion: the seed is applied, the filter does not update.
  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_TRUE(u.seed_applied);
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kConsistent);
  EXPECT_FALSE(u.filter_updated);
  EXPECT_GT(u.seed_mahalanobis2, 0.0);
  EXPECT_LE(u.seed_mahalanobis2, params_.seeding.seed_consistency_chi2);
  EXPECT_TRUE(Snapshot(localizer.particles()) == before);
  EXPECT_TRUE(PoseNear(localizer.estimate(), estimate_before, 0.0));
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
}

TEST_F(LocalizerSeedTest, MahalanobisDistanceOfTheSeedByHand) {
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  // d = (0.1, 0, 0) from the current estimate; combined covariance = seed
  // (floors below it) + estimate covariance.
  const Pose2 estimate = localizer.poseAt(truth_);
  const Pose2 seed_pose(estimate.x + 0.1, estimate.y, estimate.yaw);
  const Eigen::Matrix3d seed_cov = Sigmas(0.05, 0.03);
  const Eigen::Matrix3d combined = seed_cov + localizer.covariance();
  const Eigen::Vector3d d(0.1, 0.0, 0.0);
  const double expected = d.dot(combined.inverse() * d);
  localizer.submitTagSeed(MakeSeed(seed_pose, seed_cov, truth_));
  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_NEAR(u.seed_mahalanobis2, expected, 1e-9 * expected);
  // Without the estimate's own covariance it would be 0.1^2 / 0.05^2 = 4.
  EXPECT_LT(u.seed_mahalanobis2, 4.0);
}

TEST_F(LocalizerSeedTest, ConsistentSeedWithReweightMultipliesWeightsByItsLikelihood) {
  params_.seeding.seed_fusion = SeedFusion::kReweight;
  Localizer fused(params_, map_);
  params_.seeding.seed_fusion = SeedFusion::kNone;
  Localizer plain(params_, map_);
  startTracking(&fused);
  startTracking(&plain);
  const Snapshot before(fused.particles());
  ASSERT_TRUE(before == Snapshot(plain.particles()));  // same seed, same inputs

  const Pose2 seed_pose = truth_ * Pose2(0.05, 0.0, 0.0);
  const Eigen::Matrix3d seed_cov = Sigmas(0.05, 0.03);
  for (Localizer* l : {&fused, &plain}) {
    l->submitTagSeed(MakeSeed(seed_pose, seed_cov, truth_));
    ASSERT_EQ(l->processScan(truth_, scanAt(truth_)).seed_outcome, SeedOutcome::kConsistent);
  }
  // Poses untouched, weights multiplied by exp(-d' C^-1 d / 2), then normalised:
  // w_after / (w_before * likelihood) is the same for every particle.
  const Snapshot after(fused.particles());
  ASSERT_TRUE(after.samePoses(before));
  ASSERT_FALSE(after == before);
  const Eigen::Matrix3d information = seed_cov.inverse();
  std::vector<double> ratio(before.w.size());
  double sum_after = 0.0;
  for (size_t i = 0; i < ratio.size(); ++i) {
    const Eigen::Vector3d d(before.x[i] - seed_pose.x, before.y[i] - seed_pose.y,
                            AngleDiff(before.yaw[i], seed_pose.yaw));
    ratio[i] = after.w[i] / (before.w[i] * std::exp(-0.5 * d.dot(information * d)));
    sum_after += after.w[i];
  }
  EXPECT_NEAR(sum_after, 1.0, 1e-12);
  for (size_t i = 1; i < ratio.size(); ++i) ASSERT_NEAR(ratio[i], ratio[0], 1e-9 * ratio[0]) << "particle " << i;
  EXPECT_TRUE(Snapshot(plain.particles()) == before);

  // The next update's estimate is pulled towards the seed.
  for (Localizer* l : {&fused, &plain}) {
    l->requestNoMotionUpdate();
    ASSERT_TRUE(l->processScan(truth_, scanAt(truth_)).filter_updated);
  }
  auto distance = [&](const Pose2& p) { return std::hypot(p.x - seed_pose.x, p.y - seed_pose.y); };
  EXPECT_LT(distance(fused.estimate()), distance(plain.estimate()) - 0.002)
      << "fused " << testing::ToString(fused.estimate()) << " plain " << testing::ToString(plain.estimate());
}

TEST_F(LocalizerSeedTest, InconsistentSeedsInARowDeclareKidnappedThenTheNextSeedReseeds) {
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  ASSERT_EQ(params_.kidnap.kidnap_seed_count, 2);
  // The robot was carried to elsewhere_; odometry did not notice.
  const TagSeed far = MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_);
  localizer.submitTagSeed(far);
  ScanUpdate u = localizer.processScan(truth_, scanAt(elsewhere_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kInconsistent);
  EXPECT_GT(u.seed_mahalanobis2, params_.seeding.seed_consistency_chi2);
  EXPECT_FALSE(u.kidnap_declared);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 1);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);

  localizer.submitTagSeed(far);
  u = localizer.processScan(truth_, scanAt(elsewhere_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kInconsistent);
  EXPECT_TRUE(u.kidnap_declared);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 2);
  EXPECT_EQ(localizer.state(), LocalizationState::kKidnapped);
  EXPECT_TRUE(Contains(localizer.transitionReason(), "2 tag seeds in a row disagree with the estimate"))
      << localizer.transitionReason();

  // The next seed while KIDNAPPED replaces the set at the seed.
  localizer.submitTagSeed(far);
  u = localizer.processScan(truth_, scanAt(elsewhere_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_TRUE(u.filter_updated);
  EXPECT_EQ(localizer.particles().size(), 300u);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_EQ(localizer.transitionReason(), "re-seeded from tags after the kidnap");
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
  EXPECT_TRUE(PoseNear(ComputeSampleStats(localizer.particles()).mean, elsewhere_, 0.015, 0.01));
  EXPECT_TRUE(PoseNear(localizer.poseAt(truth_), elsewhere_, 0.03, 0.02));
}

// Tags 0.25 m / 3 deg from a tight estimate: the estimate drifted (clutter,
// odometry), the robot was not carried away. Two such seeds in a row re-seed
// the set and the state stays TRACKING: no KIDNAPPED for a correction.
TEST_F(LocalizerSeedTest, NearInconsistentSeedsCorrectTheEstimateWithoutKidnapped) {
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  const Pose2 corrected = truth_ * Pose2(0.25, 0.0, 0.05);
  const TagSeed near = MakeSeed(corrected, Sigmas(0.03, 0.02), truth_);
  localizer.submitTagSeed(near);
  ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kInconsistent);
  EXPECT_GT(u.seed_mahalanobis2, params_.seeding.seed_consistency_chi2);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);  // not kidnap evidence
  localizer.submitTagSeed(near);
  u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_FALSE(u.kidnap_declared);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_TRUE(Contains(localizer.transitionReason(), "re-seeded while tracking (a correction, not a kidnap)"))
      << localizer.transitionReason();
  EXPECT_EQ(localizer.particles().size(), 300u);
  EXPECT_TRUE(PoseNear(ComputeSampleStats(localizer.particles()).mean, corrected, 0.015, 0.01));
  // With the correction off, the same seeds are kidnap evidence again.
  params_.seeding.seed_correction_distance = 0.0;
  Localizer strict(params_, map_);
  startTracking(&strict);
  strict.submitTagSeed(near);
  strict.processScan(truth_, scanAt(truth_));
  strict.submitTagSeed(near);
  EXPECT_TRUE(strict.processScan(truth_, scanAt(truth_)).kidnap_declared);
}

TEST_F(LocalizerSeedTest, AConsistentSeedResetsTheCount) {
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  const TagSeed far = MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_);
  const TagSeed near = MakeSeed(truth_, Sigmas(0.05, 0.03), truth_);
  for (const TagSeed* seed : {&far, &near, &far}) {
    localizer.submitTagSeed(*seed);
    localizer.processScan(truth_, scanAt(truth_));
  }
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 1);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
}

// BUG (src/filter/localizer.cpp): setPose() and globalLocalization() keep
// inconsistent_seeds_in_row_, so a seed that disagreed with the OLD estimate
// still counts after the user gave a new pose: one disagreeing seed after
// the new pose declares KIDNAPPED at once (kidnap_seed_count 2). Enable with
// the fix proposed in the report.
TEST_F(LocalizerSeedTest, ANewPoseForgetsTheDisagreeingSeeds) {
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
  localizer.processScan(truth_, scanAt(truth_));
  ASSERT_EQ(localizer.inconsistentSeedsInRow(), 1);
  // The user sets the pose again (initialpose).
  localizer.setPose(truth_, Sigmas(0.05, 0.03));
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kInconsistent);
  EXPECT_FALSE(u.kidnap_declared);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
}

TEST_F(LocalizerSeedTest, KidnapSeedCountIsHonouredAndADisabledMonitorNeverDeclares) {
  params_.kidnap.kidnap_seed_count = 3;
  {
    Localizer localizer(params_, map_);
    startTracking(&localizer);
    for (int k = 1; k <= 3; ++k) {
      localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
      const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
      EXPECT_EQ(u.kidnap_declared, k == 3) << "seed " << k;
      EXPECT_EQ(localizer.state(), k == 3 ? LocalizationState::kKidnapped : LocalizationState::kTracking) << k;
    }
    EXPECT_TRUE(Contains(localizer.transitionReason(), "3 tag seeds in a row")) << localizer.transitionReason();
  }
  params_.kidnap.enabled = false;
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  for (int k = 1; k <= 5; ++k) {
    localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
    const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
    EXPECT_EQ(u.seed_outcome, SeedOutcome::kInconsistent);
    EXPECT_FALSE(u.kidnap_declared);
  }
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 5);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
}

TEST_F(LocalizerSeedTest, RequestReseedMakesTheNextSeedReplaceTheSetWhileTracking) {
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  localizer.requestReseed();
  // Even a seed 1 cm from the estimate replaces the set.
  const Pose2 near = truth_ * Pose2(0.01, 0.0, 0.0);
  localizer.submitTagSeed(MakeSeed(near, Sigmas(0.05, 0.03), truth_));
  ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_TRUE(u.filter_updated);
  EXPECT_EQ(localizer.particles().size(), 300u);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  EXPECT_EQ(localizer.transitionReason(), "seeded from tags");

  // And a seed elsewhere, after another request, moves the set there at once.
  localizer.requestReseed();
  localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
  u = localizer.processScan(truth_, scanAt(elsewhere_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_FALSE(u.kidnap_declared);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
  EXPECT_TRUE(PoseNear(ComputeSampleStats(localizer.particles()).mean, elsewhere_, 0.015, 0.01));

  // The request is used up: the next seed is compared again.
  localizer.submitTagSeed(MakeSeed(truth_, Sigmas(0.05, 0.03), truth_));
  u = localizer.processScan(truth_, scanAt(elsewhere_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kInconsistent);
}

TEST_F(LocalizerSeedTest, UseTagSeedsFalseIgnoresSeeds) {
  params_.seeding.use_tag_seeds = false;
  Localizer localizer(params_, map_);
  localizer.submitTagSeed(MakeSeed(truth_, Sigmas(0.05, 0.03), truth_));
  ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_TRUE(u.seed_applied);
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kIgnored);
  EXPECT_FALSE(u.filter_updated);
  EXPECT_EQ(localizer.state(), LocalizationState::kUninitialized);
  EXPECT_EQ(localizer.particles().size(), 0u);

  // While tracking (from a given pose) a far seed changes nothing either.
  localizer.setPose(truth_, Sigmas(0.05, 0.03));
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  const Snapshot before(localizer.particles());
  for (int k = 0; k < 3; ++k) {
    localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
    u = localizer.processScan(truth_, scanAt(truth_));
    EXPECT_EQ(u.seed_outcome, SeedOutcome::kIgnored);
  }
  EXPECT_TRUE(Snapshot(localizer.particles()) == before);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  // requestReseed does not override the switch.
  localizer.requestReseed();
  localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
  EXPECT_EQ(localizer.processScan(truth_, scanAt(truth_)).seed_outcome, SeedOutcome::kIgnored);
  EXPECT_TRUE(Snapshot(localizer.particles()) == before);
}

TEST_F(LocalizerSeedTest, NonFiniteSeedIsIgnored) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<TagSeed> bad;
  bad.push_back(MakeSeed(Pose2(nan, 2.5, 0.2), Sigmas(0.05, 0.03), truth_));
  bad.push_back(MakeSeed(Pose2(1.0, 2.5, nan), Sigmas(0.05, 0.03), truth_));
  bad.push_back(MakeSeed(Pose2(INFINITY, 2.5, 0.2), Sigmas(0.05, 0.03), truth_));
  Eigen::Matrix3d nan_cov = Sigmas(0.05, 0.03);
  nan_cov(0, 1) = nan;
  bad.push_back(MakeSeed(truth_, nan_cov, truth_));
  bad.push_back(MakeSeed(truth_, Sigmas(0.05, 0.03), Pose2(0.0, nan, 0.0)));

  for (size_t k = 0; k < bad.size(); ++k) {
    Localizer localizer(params_, map_);
    localizer.submitTagSeed(bad[k]);
    const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
    EXPECT_EQ(u.seed_outcome, SeedOutcome::kIgnored) << "seed " << k;
    EXPECT_EQ(localizer.state(), LocalizationState::kUninitialized) << "seed " << k;
    EXPECT_EQ(localizer.particles().size(), 0u) << "seed " << k;
  }
  // While tracking: the set, the count and the state stay.
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  const Snapshot before(localizer.particles());
  for (size_t k = 0; k < bad.size(); ++k) {
    localizer.submitTagSeed(bad[k]);
    const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
    EXPECT_EQ(u.seed_outcome, SeedOutcome::kIgnored) << "seed " << k;
  }
  EXPECT_TRUE(Snapshot(localizer.particles()) == before);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
  // A NaN seed does not use up a re-seed request.
  localizer.requestReseed();
  localizer.submitTagSeed(bad[0]);
  localizer.processScan(truth_, scanAt(truth_));
  localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
  EXPECT_EQ(localizer.processScan(truth_, scanAt(elsewhere_)).seed_outcome, SeedOutcome::kSeeded);
}

TEST_F(LocalizerSeedTest, ANewerSeedReplacesTheQueuedOne) {
  Localizer localizer(params_, map_);
  localizer.submitTagSeed(MakeSeed(truth_, Sigmas(0.05, 0.03), truth_));
  localizer.submitTagSeed(MakeSeed(elsewhere_, Sigmas(0.05, 0.03), truth_));
  const ScanUpdate u = localizer.processScan(truth_, scanAt(elsewhere_));
  ASSERT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_TRUE(PoseNear(ComputeSampleStats(localizer.particles()).mean, elsewhere_, 0.015, 0.01));
  // Applied once: the next scan has no seed.
  EXPECT_FALSE(localizer.processScan(truth_, scanAt(elsewhere_)).seed_applied);
}

TEST_F(LocalizerSeedTest, SeedDuringGlobalLocalizationReseeds) {
  Localizer localizer(params_, map_);
  ASSERT_TRUE(localizer.globalLocalization());
  localizer.submitTagSeed(MakeSeed(truth_, Sigmas(0.05, 0.03), truth_));
  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_EQ(localizer.particles().size(), 300u);
  EXPECT_EQ(localizer.state(), LocalizationState::kTracking);
}

// BUG (src/filter/localizer.cpp, applySeed): a seed replaces the set when
// GLOBAL, but GLOBAL lasts only until the next scan (updateState turns it
// into CONVERGING while the particles are still all over the map). A seed
// after that is compared with the heaviest cluster of the uniform search:
// with its wide covariance it passes as "consistent" and is dropped (fusion
// none), so after the kidnap fallback to global localization (or the
// global_localization service) the next tag sighting does not re-seed.
// Enable with the fix proposed in the report.
TEST_F(LocalizerSeedTest, SeedWhileGlobalLocalizationIsStillNarrowingReseeds) {
  Localizer localizer(params_, map_);
  ASSERT_TRUE(localizer.globalLocalization());
  ASSERT_TRUE(localizer.processScan(truth_, scanAt(truth_)).filter_updated);
  ASSERT_EQ(localizer.state(), LocalizationState::kConverging);
  localizer.submitTagSeed(MakeSeed(truth_, Sigmas(0.05, 0.03), truth_));
  const ScanUpdate u = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(u.seed_outcome, SeedOutcome::kSeeded);
  EXPECT_EQ(localizer.particles().size(), 300u);
  EXPECT_TRUE(PoseNear(ComputeSampleStats(localizer.particles()).mean, truth_, 0.015, 0.01));
}

// --- Camera timing (issue 12, item 4) ---------------------------------------------

TEST(TagSeedParams, CameraTimingMessagesNameTheField) {
  TagSeedParams p;
  p.camera_time_offset = 2.0;
  p.seed_stamp_sigma = -0.1;
  p.camera_time_offset_sigma = 3.0;
  p.seed_yaw_rate_sigma_xy = -1.0;
  const std::vector<std::string> errors = ValidateTagSeedParams(p);
  EXPECT_TRUE(HasErrorNaming(errors, "seed_yaw_rate_sigma_xy (-1)"));
  EXPECT_TRUE(HasErrorNaming(errors, "camera_time_offset (2)"));
  EXPECT_TRUE(HasErrorNaming(errors, "seed_stamp_sigma (-0.1)"));
  EXPECT_TRUE(HasErrorNaming(errors, "camera_time_offset_sigma (3)"));
}

TEST_F(LocalizerSeedTest, TheMotionOverTheStampUncertaintyWidensTheGate) {
  // A seed turned by 1.5 rad/s x 0.1 s of latency: inconsistent as an ideal
  // seed, consistent once its yaw rate and the stamp's uncertainty count.
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  const Pose2 estimate = localizer.poseAt(truth_);
  TagSeed seed = MakeSeed(Pose2(estimate.x, estimate.y, estimate.yaw - 0.15), Sigmas(0.02, 0.0175), truth_);
  localizer.submitTagSeed(seed);
  const ScanUpdate ideal = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(ideal.seed_outcome, SeedOutcome::kInconsistent);
  SetSeedMotion(Pose2(0, 0, 0), Pose2(0, 0, 0.06), 0.04, &seed);
  EXPECT_NEAR(seed.yaw_rate, 1.5, 1e-12);
  localizer.submitTagSeed(seed);
  const ScanUpdate timed = localizer.processScan(truth_, scanAt(truth_));
  EXPECT_EQ(timed.seed_outcome, SeedOutcome::kConsistent);
  EXPECT_LT(timed.seed_mahalanobis2, ideal.seed_mahalanobis2 / 5.0);
  EXPECT_EQ(localizer.inconsistentSeedsInRow(), 0);
  // Without the inflation (both sigmas 0) the same seed is inconsistent again.
  params_.seeding.seed_stamp_sigma = 0.0;
  params_.seeding.camera_time_offset_sigma = 0.0;
  Localizer strict(params_, map_);
  startTracking(&strict);
  strict.submitTagSeed(seed);
  EXPECT_EQ(strict.processScan(truth_, scanAt(truth_)).seed_outcome, SeedOutcome::kInconsistent);
}

TEST_F(LocalizerSeedTest, TheOffsetIsEstimatedFromTurningSeedsAndThenUsed) {
  params_.seeding.camera_time_offset = -0.02;  // the user's guess
  Localizer localizer(params_, map_);
  startTracking(&localizer);
  EXPECT_DOUBLE_EQ(localizer.cameraTimeOffset(), -0.02);
  // Seeds whose yaw is off by yaw_rate x (true - applied offset), as a camera
  // stamped 0.1 s late gives them; the shell applies cameraTimeOffset().
  const double truth_offset = -0.1;
  for (int k = 0; k < 80; ++k) {
    const double rate = (k % 4 == 0) ? 0.0 : (k % 4 == 1 ? 1.2 : (k % 4 == 2 ? -1.5 : 0.6));
    const Pose2 estimate = localizer.poseAt(truth_);
    TagSeed seed;
    seed.applied_time_offset = localizer.cameraTimeOffset();
    seed = MakeSeed(Pose2(estimate.x, estimate.y, estimate.yaw + rate * (truth_offset - seed.applied_time_offset)),
                    Sigmas(0.02, 0.0175), truth_);
    seed.applied_time_offset = localizer.cameraTimeOffset();
    SetSeedMotion(Pose2(), Pose2(0, 0, rate * 0.04), 0.04, &seed);
    localizer.submitTagSeed(seed);
    EXPECT_NE(localizer.processScan(truth_, scanAt(truth_)).seed_outcome, SeedOutcome::kInconsistent) << k;
  }
  ASSERT_TRUE(localizer.cameraTimeOffsetEstimator().reporting());
  EXPECT_NEAR(localizer.cameraTimeOffsetEstimator().offset(), truth_offset, 0.002);
  EXPECT_NEAR(localizer.cameraTimeOffset(), truth_offset, 0.002);
  // estimate_camera_time_offset false: estimated, reported, not used.
  params_.seeding.estimate_camera_time_offset = false;
  Localizer fixed(params_, map_);
  startTracking(&fixed);
  for (int k = 0; k < 80; ++k) {
    const double rate = (k % 2 == 0) ? 1.2 : -1.2;
    const Pose2 estimate = fixed.poseAt(truth_);
    TagSeed seed = MakeSeed(Pose2(estimate.x, estimate.y, estimate.yaw + rate * (truth_offset + 0.02)),
                            Sigmas(0.02, 0.0175), truth_);
    seed.applied_time_offset = -0.02;
    SetSeedMotion(Pose2(), Pose2(0, 0, rate * 0.04), 0.04, &seed);
    fixed.submitTagSeed(seed);
    fixed.processScan(truth_, scanAt(truth_));
  }
  ASSERT_TRUE(fixed.cameraTimeOffsetEstimator().reporting());
  EXPECT_NEAR(fixed.cameraTimeOffsetEstimator().offset(), truth_offset, 0.002);
  EXPECT_DOUBLE_EQ(fixed.cameraTimeOffset(), -0.02);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
