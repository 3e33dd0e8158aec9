// LandmarkReweighter on the corridor world (scenarios/corridor.yaml): its
// door frames, which the 2D scan cannot see, fix the position along the
// corridor once the omnicamera frame is used; lines alone do not. The
// heading hint recovers a wrong heading and is refused when the set is not
// concentrated; frames too old are not used; a frame taken before the scan
// is moved to the scan's time by odometry; in a Localizer it is called once
// per filter update.

#include "tag_amcl/features/landmark_reweighter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/common/random.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/filter/localizer.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/world.h"
#include "testing/simulated_laser.h"

namespace tag_amcl {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The corridor world with its sensors, built once for all tests.
struct Corridor {
  Scenario scenario;
  std::unique_ptr<World> world;
  std::unique_ptr<LaserSimulator> laser;
  std::unique_ptr<OmniCameraRenderer> renderer;
  std::shared_ptr<const FeatureMap> features;
  std::shared_ptr<const OccupancyMap> map;
  Pose2 omnicam_in_base;
  Rng rng{7};

  Corridor() {
    scenario = LoadScenario(std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios/corridor.yaml");
    world = std::make_unique<World>(scenario.world, LoadMapFromYaml(scenario.world.map_yaml));
    laser = std::make_unique<LaserSimulator>(scenario.laser, *world);
    renderer = std::make_unique<OmniCameraRenderer>(scenario.omnicam.render, scenario.omnicam.calibration,
                                                    scenario.omnicam.omnicam_in_base.toIsometry(), *world);
    omnicam_in_base = Pose2(scenario.omnicam.omnicam_in_base.x, scenario.omnicam.omnicam_in_base.y,
                            scenario.omnicam.omnicam_in_base.yaw);
    std::vector<Eigen::Vector2d> edges;
    for (const VerticalEdge& e : world->verticalEdges()) edges.emplace_back(e.x, e.y);
    features = std::make_shared<FeatureMap>(BuildFeatureMap(world->map(), FeatureMapBuildParams{}, edges));
    map = std::make_shared<OccupancyMap>(world->map());
  }

  LaserScan scan(const Pose2& pose, double stamp) {
    LaserScan s = testing::LaserScanFrom(*laser, pose, &rng);
    s.stamp = stamp;
    return s;
  }

  cv::Mat frame(const Pose2& pose) {
    cv::Mat image;
    renderer->render(pose, &rng, &image);
    return image;
  }

  std::unique_ptr<LandmarkReweighter> reweighter(const LandmarkReweighterParams& params = {}) {
    auto r = std::make_unique<LandmarkReweighter>(params, features, "landmarks");
    r->setOmniCamera(scenario.omnicam.calibration, omnicam_in_base);
    return r;
  }
};

Corridor& World_() {
  static Corridor corridor;
  return corridor;
}

ReweightContext Context(const LaserScan& scan, const Pose2& odom, const Pose2* estimate) {
  ReweightContext c;
  c.stamp = scan.stamp;
  c.scan = &scan;
  c.odom_pose = odom;
  c.has_estimate = estimate != nullptr;
  if (estimate) c.estimate = *estimate;
  return c;
}

// Particles at the truth's y and yaw, x every 2 cm over +-1 m.
ParticleSet AlongCorridor(const Pose2& truth) {
  ParticleSet set(101);
  set.resize(101);
  for (int i = 0; i < 101; ++i) set.setPose(i, Pose2(truth.x - 1.0 + 0.02 * i, truth.y, truth.yaw));
  set.setUniformWeights();
  return set;
}

void WeightedX(const ParticleSet& set, double* mean, double* sd) {
  double m = 0.0, m2 = 0.0;
  for (size_t i = 0; i < set.size(); ++i) {
    m += set.weight()[i] * set.x()[i];
    m2 += set.weight()[i] * set.x()[i] * set.x()[i];
  }
  *mean = m;
  *sd = std::sqrt(std::max(0.0, m2 - m * m));
}

TEST(LandmarkReweighterTest, ValidationNamesTheField) {
  LandmarkReweighterParams p;
  p.heading_sigma = -1.0;
  p.max_frame_age = -0.1;
  p.heading_max_sigma_xy = 0.0;
  p.weighting.sigma_c = 0.0;
  p.main_direction.max_offset = 60.0 * kDeg;
  const std::vector<std::string> errors = ValidateLandmarkReweighterParams(p);
  auto has = [&](const std::string& text) {
    for (const std::string& e : errors) {
      if (e.find(text) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("heading_sigma (-1) must be >= 0"));
  EXPECT_TRUE(has("max_frame_age (-0.1) must be >= 0"));
  EXPECT_TRUE(has("heading_max_sigma_xy (0) must be > 0"));
  EXPECT_TRUE(has("weighting.sigma_c"));
  EXPECT_TRUE(has("main_direction.max_offset"));
  EXPECT_TRUE(ValidateLandmarkReweighterParams(LandmarkReweighterParams{}).empty());
  EXPECT_THROW(LandmarkReweighter(p, World_().features), std::invalid_argument);
  EXPECT_THROW(LandmarkReweighter(LandmarkReweighterParams{}, nullptr), std::invalid_argument);
}

TEST(LandmarkReweighterTest, DoorFramesFixThePositionAlongTheCorridor) {
  Corridor& c = World_();
  for (const Pose2& truth : {Pose2(12.3, 1.0, 0.0), Pose2(17.55, 0.8, 0.1), Pose2(25.0, 1.2, -0.05)}) {
    SCOPED_TRACE(truth.x);
    const LaserScan scan = c.scan(truth, 100.0);
    const Pose2 odom(0, 0, 0);  // the frame at the scan's odometry: no motion between

    // Lines only: the walls are the same all along, the weights stay flat.
    auto lines_only = c.reweighter();
    ParticleSet set = AlongCorridor(truth);
    ASSERT_TRUE(lines_only->reweight(Context(scan, odom, nullptr), &set));
    EXPECT_GE(lines_only->lastUpdate().lines, 2);
    EXPECT_EQ(lines_only->lastUpdate().points, 0);
    EXPECT_FALSE(lines_only->lastUpdate().frame_used);
    double mean, sd;
    WeightedX(set, &mean, &sd);
    EXPECT_GT(sd, 0.4) << "lines alone should not know where along the corridor";

    // With the frame: the door frames' edges on the walls pin x.
    auto with_frame = c.reweighter();
    with_frame->setOmniFrame(c.frame(truth), scan.stamp, &odom);
    set = AlongCorridor(truth);
    ASSERT_TRUE(with_frame->reweight(Context(scan, odom, nullptr), &set));
    const LandmarkUpdateStats& s = with_frame->lastUpdate();
    EXPECT_TRUE(s.frame_used);
    EXPECT_GE(s.points, 4);
    EXPECT_GT(s.features_used, s.lines);
    WeightedX(set, &mean, &sd);
    // One update: the posterior of ~6 points at sigma_point 0.1 m each.
    EXPECT_NEAR(mean, truth.x, 0.05);
    EXPECT_LT(sd, 0.1);
    std::printf("x = %.2f: %d points, weighted mean x %+.3f m from the truth, sd %.3f m\n", truth.x, s.points,
                mean - truth.x, sd);
  }
}

TEST(LandmarkReweighterTest, FramesOlderThanMaxAgeAreNotUsed) {
  Corridor& c = World_();
  const Pose2 truth(12.3, 1.0, 0.0);
  const LaserScan scan = c.scan(truth, 100.0);
  LandmarkReweighterParams p;
  p.max_frame_age = 0.2;
  auto r = c.reweighter(p);
  const Pose2 odom;
  r->setOmniFrame(c.frame(truth), scan.stamp - 0.3, &odom);
  ParticleSet set = AlongCorridor(truth);
  r->reweight(Context(scan, odom, nullptr), &set);
  EXPECT_FALSE(r->lastUpdate().frame_used);
  EXPECT_NEAR(r->lastUpdate().frame_age, 0.3, 1e-9);
  EXPECT_EQ(r->lastUpdate().points, 0);

  // use_omnicam false: frames are ignored even when fresh.
  p.use_omnicam = false;
  auto off = c.reweighter(p);
  off->setOmniFrame(c.frame(truth), scan.stamp, &odom);
  off->reweight(Context(scan, odom, nullptr), &set);
  EXPECT_FALSE(off->lastUpdate().frame_used);
}

// A frame 0.25 m before the scan: with the odometry at its stamp the points
// land on the world's edges; without it they are 0.25 m off.
TEST(LandmarkReweighterTest, FrameMovedToTheScanTimeByOdometry) {
  Corridor& c = World_();
  const Pose2 at_frame(12.05, 1.0, 0.02), at_scan(12.3, 1.0, 0.0);
  const LaserScan scan = c.scan(at_scan, 100.0);
  const cv::Mat frame = c.frame(at_frame);
  // Odometry in its own frame: any rigid offset from the map.
  const Pose2 map_to_odom(3.0, -2.0, 0.7);
  const Pose2 odom_frame = map_to_odom.inverse() * at_frame, odom_scan = map_to_odom.inverse() * at_scan;

  auto worst_point_error = [&](LandmarkReweighter& r) {
    double worst = 0.0;
    for (const PointLandmark& p : r.lastObservation().points) {
      double mx, my;
      at_scan.transformPoint(p.position.x(), p.position.y(), &mx, &my);
      double nearest = 1e9;
      for (const VerticalEdge& e : c.world->verticalEdges()) nearest = std::min(nearest, std::hypot(e.x - mx, e.y - my));
      worst = std::max(worst, nearest);
    }
    return worst;
  };
  auto compensated = c.reweighter();
  compensated->setOmniFrame(frame, scan.stamp - 0.1, &odom_frame);
  ParticleSet set = AlongCorridor(at_scan);
  compensated->reweight(Context(scan, odom_scan, nullptr), &set);
  ASSERT_GE(compensated->lastObservation().points.size(), 4u);
  EXPECT_LT(worst_point_error(*compensated), 0.03);

  auto raw = c.reweighter();
  raw->setOmniFrame(frame, scan.stamp - 0.1, nullptr);
  raw->reweight(Context(scan, odom_scan, nullptr), &set);
  ASSERT_GE(raw->lastObservation().points.size(), 1u);
  EXPECT_GT(worst_point_error(*raw), 0.1);
}

TEST(LandmarkReweighterTest, HeadingHintRecoversTheHeading) {
  Corridor& c = World_();
  const Pose2 truth(15.0, 0.9, 0.12);
  const LaserScan scan = c.scan(truth, 100.0);
  const Pose2 odom;
  Rng rng(3);
  auto cloud = [&](const Pose2& centre, double sigma_xy, double sigma_yaw) {
    ParticleSet set(500);
    set.resize(500);
    for (int i = 0; i < 500; ++i) {
      set.setPose(i, Pose2(centre.x + rng.gaussian(sigma_xy), centre.y + rng.gaussian(sigma_xy),
                           centre.yaw + rng.gaussian(sigma_yaw)));
    }
    set.setUniformWeights();
    return set;
  };
  // The gate opened to the search window: the heading is measured within
  // 0.5 deg for errors of -20 ... +25 deg.
  LandmarkReweighterParams open;
  open.heading_gate = open.main_direction.max_offset;
  for (double error_deg : {-20.0, -8.0, 3.0, 12.0, 25.0}) {
    SCOPED_TRACE(error_deg);
    const Pose2 estimate(truth.x + 0.1, truth.y - 0.05, truth.yaw + error_deg * kDeg);
    auto r = c.reweighter(open);
    HeadingHint hint;
    ASSERT_TRUE(r->headingHint(Context(scan, odom, &estimate), cloud(estimate, 0.1, 3 * kDeg), &hint));
    EXPECT_NEAR(AngleDiff(hint.yaw, truth.yaw) / kDeg, 0.0, 0.5);
    EXPECT_DOUBLE_EQ(hint.sigma, LandmarkReweighterParams().heading_sigma);
    EXPECT_DOUBLE_EQ(hint.fraction, LandmarkReweighterParams().heading_mix);
    EXPECT_TRUE(r->lastUpdate().heading_offered);
    EXPECT_EQ(r->lastUpdate().heading_refusal, HeadingRefusal::kNone);
    EXPECT_EQ(r->lastUpdate().heading_hints, 1);
    EXPECT_LT(r->lastUpdate().heading_second_peak, 0.7);  // two long walls: one clear peak
    EXPECT_GT(r->lastUpdate().heading_map_clarity, 0.9);
  }
  // The default gate (5 deg): an offset beyond it disagrees with the laser's
  // estimate and is refused; within it, offered.
  for (double error_deg : {-20.0, -8.0, -3.0, 4.0, 12.0}) {
    SCOPED_TRACE(error_deg);
    const Pose2 estimate(truth.x + 0.1, truth.y - 0.05, truth.yaw + error_deg * kDeg);
    auto r = c.reweighter();
    HeadingHint hint;
    const bool within = std::fabs(error_deg) <= 5.0;
    EXPECT_EQ(r->headingHint(Context(scan, odom, &estimate), cloud(estimate, 0.1, 3 * kDeg), &hint), within);
    EXPECT_TRUE(r->lastUpdate().heading_valid);
    EXPECT_EQ(r->lastUpdate().heading_refusal, within ? HeadingRefusal::kNone : HeadingRefusal::kDisagrees);
    EXPECT_EQ(r->lastUpdate().heading_disagreements, within ? 0 : 1);
  }

  const Pose2 estimate(truth.x, truth.y, truth.yaw + 4 * kDeg);
  HeadingHint hint;
  auto r = c.reweighter();
  // No estimate, a spread-out set, a heading beyond the search window: none.
  EXPECT_FALSE(r->headingHint(Context(scan, odom, nullptr), cloud(estimate, 0.1, 3 * kDeg), &hint));
  EXPECT_FALSE(r->headingHint(Context(scan, odom, &estimate), cloud(estimate, 2.0, 3 * kDeg), &hint));
  EXPECT_TRUE(r->lastUpdate().heading_valid);
  EXPECT_FALSE(r->lastUpdate().heading_offered);
  EXPECT_FALSE(r->headingHint(Context(scan, odom, &estimate), cloud(estimate, 0.1, 30 * kDeg), &hint));
  const Pose2 far_off(truth.x, truth.y, truth.yaw + 38 * kDeg);
  EXPECT_FALSE(r->headingHint(Context(scan, odom, &far_off), cloud(far_off, 0.1, 3 * kDeg), &hint));
  EXPECT_FALSE(r->lastUpdate().heading_valid);
  // A map whose direction near the estimate is not clear enough: refused.
  LandmarkReweighterParams strict = LandmarkReweighterParams();
  strict.heading_min_map_clarity = 1.0;
  auto unclear = c.reweighter(strict);
  EXPECT_FALSE(unclear->headingHint(Context(scan, odom, &estimate), cloud(estimate, 0.1, 3 * kDeg), &hint));
  EXPECT_EQ(unclear->lastUpdate().heading_refusal, HeadingRefusal::kMapUnclear);
  // Switched off.
  LandmarkReweighterParams off;
  off.heading_correction = false;
  EXPECT_FALSE(c.reweighter(off)->headingHint(Context(scan, odom, &estimate), cloud(estimate, 0.1, 3 * kDeg), &hint));
}

// It stands down after heading_stand_down_after disagreements in a row, for
// heading_stand_down_updates updates, even when the heading then agrees.
TEST(LandmarkReweighterTest, HeadingHintStandsDownWhenItKeepsDisagreeing) {
  Corridor& c = World_();
  const Pose2 truth(15.0, 0.9, 0.12);
  const LaserScan scan = c.scan(truth, 100.0);
  ParticleSet set(300);
  set.resize(300);
  Rng rng(4);
  for (int i = 0; i < 300; ++i) {
    set.setPose(i, Pose2(truth.x + rng.gaussian(0.1), truth.y + rng.gaussian(0.1), truth.yaw + rng.gaussian(0.05)));
  }
  set.setUniformWeights();
  LandmarkReweighterParams p;
  p.heading_stand_down_after = 2;
  p.heading_stand_down_updates = 3;
  auto r = c.reweighter(p);
  const Pose2 wrong(truth.x, truth.y, truth.yaw + 12 * kDeg), right(truth.x, truth.y, truth.yaw + 2 * kDeg);
  HeadingHint hint;
  const Pose2 odom;
  EXPECT_FALSE(r->headingHint(Context(scan, odom, &wrong), set, &hint));
  EXPECT_EQ(r->lastUpdate().heading_stand_downs, 0);
  EXPECT_FALSE(r->headingHint(Context(scan, odom, &wrong), set, &hint));
  EXPECT_EQ(r->lastUpdate().heading_stand_downs, 1);
  for (int k = 0; k < 2; ++k) {
    EXPECT_FALSE(r->headingHint(Context(scan, odom, &right), set, &hint));
    EXPECT_EQ(r->lastUpdate().heading_refusal, HeadingRefusal::kStandingDown);
  }
  EXPECT_TRUE(r->headingHint(Context(scan, odom, &right), set, &hint));
  EXPECT_EQ(r->lastUpdate().heading_hints, 1);
  // One agreement in between resets the count.
  EXPECT_FALSE(r->headingHint(Context(scan, odom, &wrong), set, &hint));
  EXPECT_TRUE(r->headingHint(Context(scan, odom, &right), set, &hint));
  EXPECT_FALSE(r->headingHint(Context(scan, odom, &wrong), set, &hint));
  EXPECT_EQ(r->lastUpdate().heading_stand_downs, 1);
  // Bad values: one message each.
  LandmarkReweighterParams bad;
  bad.heading_mix = 1.0;
  bad.heading_gate = 0.0;
  bad.heading_stand_down_after = 0;
  bad.heading_max_second_peak = 2.0;
  const std::vector<std::string> errors = ValidateLandmarkReweighterParams(bad);
  auto has = [&](const std::string& text) { return std::find(errors.begin(), errors.end(), text) != errors.end(); };
  EXPECT_TRUE(has("heading_mix (1) must be in (0, 0.5]: a hint nudges part of the set, never replaces its yaw"));
  EXPECT_TRUE(has("heading_gate (0) must be > 0"));
  EXPECT_TRUE(has("heading_stand_down_after (0) must be >= 1"));
  EXPECT_TRUE(has("heading_max_second_peak (2) must be in [0, 1]"));
}

// A frame's edges are detected when it arrives (setOmniFrame, or
// detectEdges when the odometry comes later, as in the plugin), once, and
// an update only meets them with the scan's lines: both ways give the same
// observation and weights.
TEST(LandmarkReweighterTest, EdgesAreDetectedWhenTheFrameArrives) {
  Corridor& c = World_();
  const Pose2 truth(12.3, 1.0, 0.0), odom(0, 0, 0);
  const LaserScan scan = c.scan(truth, 50.0);
  const cv::Mat frame = c.frame(truth);

  auto whole = c.reweighter();
  whole->setOmniFrame(frame, scan.stamp, &odom);
  EXPECT_EQ(whole->lastUpdate().frames_detected, 1);
  EXPECT_GT(whole->lastUpdate().frame_ms, 0.0);
  const double frame_ms = whole->lastUpdate().frame_ms;
  ParticleSet set_whole = AlongCorridor(truth);
  ASSERT_TRUE(whole->reweight(Context(scan, odom, nullptr), &set_whole));
  // The update did not detect again.
  EXPECT_EQ(whole->lastUpdate().frames_detected, 1);
  EXPECT_EQ(whole->lastUpdate().frame_ms, frame_ms);

  auto halves = c.reweighter();
  std::vector<VerticalEdgeBearing> edges;
  ASSERT_TRUE(halves->detectEdges(frame, &edges));
  EXPECT_EQ(edges.size(), whole->lastObservation().edges.size());
  halves->setOmniEdges(edges, scan.stamp, &odom);
  ParticleSet set_halves = AlongCorridor(truth);
  ASSERT_TRUE(halves->reweight(Context(scan, odom, nullptr), &set_halves));
  EXPECT_TRUE(halves->lastUpdate().frame_used);
  EXPECT_GT(halves->lastUpdate().points, 0);
  EXPECT_EQ(halves->lastUpdate().points, whole->lastUpdate().points);
  for (size_t i = 0; i < set_whole.size(); ++i) EXPECT_EQ(set_halves.weight()[i], set_whole.weight()[i]);

  // Without a camera, or with use_omnicam false, nothing is detected.
  LandmarkReweighterParams off;
  off.use_omnicam = false;
  auto no_omnicam = c.reweighter(off);
  EXPECT_FALSE(no_omnicam->detectEdges(frame, &edges));
  EXPECT_TRUE(edges.empty());
  EXPECT_EQ(no_omnicam->lastUpdate().frames_detected, 0);
  // A new camera forgets the frame detected with the old one.
  whole->setOmniCamera(c.scenario.omnicam.calibration, c.omnicam_in_base);
  const LaserScan next = c.scan(truth, 50.1);
  whole->reweight(Context(next, odom, nullptr), &set_whole);
  EXPECT_FALSE(whole->lastUpdate().frame_used);
}

// Through the Localizer: the hint and the reweighting once per filter
// update, and the features extracted once for both.
TEST(LandmarkReweighterTest, CalledOncePerFilterUpdateInALocalizer) {
  Corridor& c = World_();
  LocalizerParams params;
  params.random_seed = 5;
  Localizer localizer(params, c.map);
  std::shared_ptr<LandmarkReweighter> r = c.reweighter();
  localizer.addReweighter(r);
  EXPECT_EQ(localizer.reweighterCount(), 1u);
  Pose2 truth(11.0, 1.0, 0.0);
  localizer.setPose(truth, Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  int updates = 0, reweighted = 0, hinted = 0;
  for (int k = 0; k < 12; ++k) {
    truth.x += 0.1;  // 0.2 m per update at the default update_min_d
    const LaserScan scan = c.scan(truth, 100.0 + 0.25 * k);
    r->setOmniFrame(c.frame(truth), scan.stamp, &truth);  // odometry = truth here
    const ScanUpdate u = localizer.processScan(truth, scan);
    if (u.filter_updated) ++updates;
    reweighted += u.reweighted;
    hinted += u.heading_hint_applied ? 1 : 0;
  }
  EXPECT_GE(updates, 4);
  EXPECT_EQ(r->lastUpdate().updates, updates);
  EXPECT_EQ(reweighted, updates);
  EXPECT_EQ(r->lastUpdate().reweighted_updates, updates);
  // The first update anchors odometry without motion: no hint there.
  EXPECT_EQ(hinted, updates - 1);
  EXPECT_EQ(r->lastUpdate().heading_hints, updates - 1);
  const Pose2 estimate = localizer.poseAt(truth);
  // A hint nudges: only hint.fraction of the set (at most half) gets the
  // hint's yaw, the rest keeps the motion model's. A hint of spread 0 marks
  // the redrawn particles exactly; no resampling in between.
  for (double asked : {0.25, 1.0}) {
    SCOPED_TRACE(asked);
    struct FixedHint : ParticleReweighter {
      double fraction = 0.0;
      bool headingHint(const ReweightContext&, const ParticleSet&, HeadingHint* hint) override {
        hint->yaw = 0.3;
        hint->sigma = 0.0;
        hint->fraction = fraction;
        return true;
      }
      bool reweight(const ReweightContext&, ParticleSet*) override { return false; }
      std::string name() const override { return "fixed"; }
    };
    auto fixed = std::make_shared<FixedHint>();
    fixed->fraction = asked;
    LocalizerParams no_resampling = params;
    no_resampling.resample_interval = 1000;
    Localizer nudged(no_resampling, c.map);
    nudged.addReweighter(fixed);
    Pose2 t(11.0, 1.0, 0.0);
    nudged.setPose(t, Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
    nudged.processScan(t, c.scan(t, 100.0));
    t.x += 0.3;
    ASSERT_TRUE(nudged.processScan(t, c.scan(t, 100.5)).heading_hint_applied);
    size_t at_hint = 0;
    for (size_t i = 0; i < nudged.particles().size(); ++i) at_hint += nudged.particles().yaw()[i] == 0.3 ? 1 : 0;
    const double expected = std::min(asked, HeadingHint::kMaxHeadingHintFraction);
    EXPECT_NEAR(static_cast<double>(at_hint) / nudged.particles().size(), expected, 0.05);
  }
  EXPECT_LT(std::hypot(estimate.x - truth.x, estimate.y - truth.y), 0.05);
  EXPECT_LT(std::fabs(AngleDiff(estimate.yaw, truth.yaw)), 1.0 * kDeg);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
