// FeatureMapRecorder on the corridor world (scenarios/corridor.yaml): driven
// along the corridor with the true poses, the recorded map's long walls are
// the map-built ones and its points the world's vertical edges; poses offset
// by 0.3 m give a map offset by 0.3 m; bad parameters and an empty record
// are refused with messages.

#include "tag_amcl/features/feature_map_recorder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "tag_amcl/common/random.h"
#include "tag_amcl/features/landmark_extractor.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/world.h"
#include "testing/simulated_laser.h"
#include "testing/validation_cases.h"

namespace tag_amcl {
namespace {

constexpr double kDeg = M_PI / 180.0;

// What the landmark extraction measured at one pose of the drive.
struct Measured {
  Pose2 truth;
  LinePointSet points;                 // base_link
  std::vector<PointLandmark> landmarks;  // base_link
};

// The corridor driven once (its laser and omnicamera at each pose through
// the plugin's extraction), for all tests: rendering is the slow part.
struct CorridorDrive {
  Scenario scenario;
  std::unique_ptr<World> world;
  FeatureMap built;  // from the occupancy map and the world's edges, as sim_run does
  std::vector<Measured> drive;

  CorridorDrive() {
    scenario = LoadScenario(std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios/corridor.yaml");
    world = std::make_unique<World>(scenario.world, LoadMapFromYaml(scenario.world.map_yaml));
    LaserSimulator laser(scenario.laser, *world);
    OmniCameraRenderer renderer(scenario.omnicam.render, scenario.omnicam.calibration,
                                scenario.omnicam.omnicam_in_base.toIsometry(), *world);
    const Pose3& m = scenario.omnicam.omnicam_in_base;
    const OmniCameraModel model(scenario.omnicam.calibration);
    LandmarkExtractor extractor(LandmarkExtractorParams{}, &model, Pose2(m.x, m.y, m.yaw));
    std::vector<Eigen::Vector2d> edges;
    for (const VerticalEdge& e : world->verticalEdges()) edges.emplace_back(e.x, e.y);
    built = BuildFeatureMap(world->map(), FeatureMapBuildParams{}, edges);

    Rng rng(11);
    // Along the corridor with some weave and yaw, as a driver would.
    for (double x = 10.0; x <= 28.0 + 1e-9; x += 0.25) {
      Measured s;
      s.truth = Pose2(x, 1.0 + 0.2 * std::sin(0.8 * x), 0.08 * std::sin(0.5 * x));
      const LaserScan scan = testing::LaserScanFrom(laser, s.truth, &rng);
      cv::Mat image;
      renderer.render(s.truth, &rng, &image);
      LandmarkObservation observation;
      extractor.extract(scan, &image, &observation);
      s.points = extractor.lastPoints();
      s.landmarks = observation.points;
      drive.push_back(std::move(s));
    }
  }

  // A recorder fed the drive, each pose moved by `offset_in_map` first.
  FeatureMapRecorder record(const Eigen::Vector2d& offset_in_map = Eigen::Vector2d::Zero(),
                            const FeatureMapRecorderParams& params = {}) const {
    FeatureMapRecorder recorder(params);
    for (const Measured& s : drive) {
      const Pose2 pose(s.truth.x + offset_in_map.x(), s.truth.y + offset_in_map.y(), s.truth.yaw);
      recorder.add(pose, s.points, s.landmarks);
    }
    return recorder;
  }
};

const CorridorDrive& Drive() {
  static CorridorDrive drive;
  return drive;
}

// The line of `map` with the same orientation (within 2 deg) nearest in c; nullptr if none within 0.5 m.
const LineSegment* Matching(const FeatureMap& map, const LineSegment& line) {
  const LineSegment* best = nullptr;
  double best_dc = 0.5;
  for (const LineSegment& l : map.lines()) {
    if (std::fabs(AngleDiff(l.alpha, line.alpha)) > 2.0 * kDeg) continue;
    const double dc = std::fabs(l.c - line.c);
    if (dc < best_dc) {
      best_dc = dc;
      best = &l;
    }
  }
  return best;
}

std::vector<const LineSegment*> LongWalls(const FeatureMap& map) {
  std::vector<const LineSegment*> out;
  for (const LineSegment& l : map.lines()) {
    if (l.length() > 10.0) out.push_back(&l);
  }
  return out;
}

TEST(FeatureMapRecorderTest, TruePosesGiveTheMapsWallsAndTheWorldsEdges) {
  const CorridorDrive& d = Drive();
  const FeatureMapRecorder recorder = d.record();
  const FeatureMap recorded = recorder.build(FeatureMapBuildParams{});
  std::printf("recorded %d updates: %zu surface points, %d landmark sightings in %zu clusters -> %zu lines, "
              "%zu points\n",
              recorder.updates(), recorder.surfacePoints(), recorder.landmarkObservations(),
              recorder.landmarkClusters(), recorded.lines().size(), recorded.points().size());

  // The corridor's two long walls (y = 0 and y = 2), as the builder makes them from the map.
  const std::vector<const LineSegment*> walls = LongWalls(d.built);
  ASSERT_EQ(walls.size(), 2u);
  for (const LineSegment* wall : walls) {
    const LineSegment* r = Matching(recorded, *wall);
    ASSERT_NE(r, nullptr) << "no recorded line for the wall alpha " << wall->alpha << " c " << wall->c;
    std::printf("wall alpha %+.2f deg c %.3f m: recorded alpha %+.3f deg, c %+.4f m off; %.1f m long (%d inliers)\n",
                wall->alpha / kDeg, wall->c, AngleDiff(r->alpha, wall->alpha) / kDeg, r->c - wall->c, r->length(),
                r->inlier_count);
    EXPECT_LT(std::fabs(AngleDiff(r->alpha, wall->alpha)), 0.5 * kDeg);
    EXPECT_LT(std::fabs(r->c - wall->c), 0.02);
    EXPECT_GT(r->length(), 15.0);  // seen from x = 10 .. 28 with an 8 m laser
  }

  // Every recorded landmark is a world edge; most edges on the corridor's
  // faces (y = 0, 2; the regions' far sides are inside the walls) are recorded.
  std::vector<Eigen::Vector2d> edges;
  for (const VerticalEdge& e : d.world->verticalEdges()) edges.emplace_back(e.x, e.y);
  int landmarks = 0;
  double worst = 0.0;
  for (const MapPoint& p : recorded.points()) {
    if (p.kind != MapPointKind::kVerticalEdge) continue;
    ++landmarks;
    double best = 1e9;
    for (const Eigen::Vector2d& e : edges) best = std::min(best, (p.position - e).norm());
    worst = std::max(worst, best);
    EXPECT_LT(best, 0.04) << "recorded landmark at " << p.position.transpose() << " is no world edge";
  }
  int passed = 0, found = 0;
  for (const Eigen::Vector2d& e : edges) {
    if (e.x() < 11.0 || e.x() > 27.0 || e.y() < -0.01 || e.y() > 2.01) continue;
    ++passed;
    double best = 1e9;
    for (const MapPoint& p : recorded.points()) best = std::min(best, (p.position - e).norm());
    found += best < 0.04;
  }
  std::printf("%d recorded landmarks, worst %.3f m from a world edge; %d of the %d visible edges at x 11..27 "
              "recorded\n",
              landmarks, worst, found, passed);
  EXPECT_GE(landmarks, 10);
  EXPECT_GE(10 * found, 8 * passed);

  // The recorded map works as a map: a grid that holds what it recorded.
  int i, j;
  ASSERT_TRUE(recorded.cellOf(19.0, 0.0, &i, &j));
  EXPECT_FALSE(recorded.lineCandidates(recorded.cellIndex(i, j)).empty());
}

TEST(FeatureMapRecorderTest, OffsetPosesGiveAnOffsetMap) {
  const CorridorDrive& d = Drive();
  const FeatureMap straight = d.record().build(FeatureMapBuildParams{});
  const Eigen::Vector2d offset(0.0, 0.3);
  const FeatureMap shifted = d.record(offset).build(FeatureMapBuildParams{});
  for (const LineSegment* wall : LongWalls(d.built)) {
    const LineSegment* a = Matching(straight, *wall);
    ASSERT_NE(a, nullptr);
    LineSegment moved = *a;
    moved.c += offset.dot(a->normal());  // the same wall 0.3 m north
    const LineSegment* b = Matching(shifted, moved);
    ASSERT_NE(b, nullptr);
    std::printf("wall alpha %+.1f deg: c %.4f -> %.4f m with poses 0.3 m north\n", a->alpha / kDeg, a->c, b->c);
    EXPECT_NEAR(b->c - a->c, offset.dot(a->normal()), 0.005);
    EXPECT_NEAR(AngleDiff(b->alpha, a->alpha), 0.0, 0.1 * kDeg);
  }
  // The landmarks move with them.
  size_t moved = 0;
  for (const MapPoint& p : straight.points()) {
    if (p.kind != MapPointKind::kVerticalEdge) continue;
    double best = 1e9;
    for (const MapPoint& q : shifted.points()) best = std::min(best, (q.position - p.position - offset).norm());
    moved += best < 0.005;
  }
  EXPECT_GE(moved, 10u);
}

TEST(FeatureMapRecorderTest, BadParametersAreNamed) {
  FeatureMapRecorderParams p;
  p.point_cell = 0.0;
  p.landmark_merge_distance = -0.1;
  p.landmark_min_observations = 0;
  const std::vector<std::string> errors = ValidateFeatureMapRecorderParams(p);
  ASSERT_NO_FATAL_FAILURE(testing::ExpectErrorsAre(errors, {"recorder.point_cell (0) must be in (0, 0.5] m",
                                                              "recorder.landmark_merge_distance (-0.1) must be > 0",
                                                              "recorder.landmark_min_observations (0) must be >= 1"}));
  try {
    FeatureMapRecorder recorder(p);
    FAIL() << "bad parameters accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("recorder.point_cell (0)"), std::string::npos) << e.what();
  }
  // The build's own parameters are the builder's, named as the builder names them.
  FeatureMapBuildParams build;
  build.cell_size = -1.0;
  try {
    Drive().record().build(build);
    FAIL() << "bad build parameters accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("feature_map.cell_size (-1) must be > 0"), std::string::npos) << e.what();
  }
}

TEST(FeatureMapRecorderTest, EmptyRecordRefusesToBuild) {
  FeatureMapRecorder recorder{FeatureMapRecorderParams{}};
  recorder.add(Pose2(1, 2, 0), LinePointSet{}, {});  // an update that saw nothing
  try {
    recorder.build(FeatureMapBuildParams{});
    FAIL() << "an empty record was built";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "feature map recorder: nothing recorded (no scan points in 1 updates): cannot build a feature map");
  }
}

TEST(FeatureMapRecorderTest, LandmarksSeenTooRarelyAreDropped) {
  FeatureMapRecorderParams params;
  params.landmark_min_observations = 3;
  FeatureMapRecorder recorder(params);
  PointLandmark l;
  l.position = Eigen::Vector2d(2.0, 0.0);
  for (int k = 0; k < 3; ++k) recorder.add(Pose2(0.01 * k, 0, 0), LinePointSet{}, {l});  // x 2.00, 2.01, 2.02
  recorder.add(Pose2(0, 1.0, 0), LinePointSet{}, {l});  // once only, 1 m away
  ASSERT_EQ(recorder.landmarkClusters(), 2u);
  const std::vector<Eigen::Vector2d> kept = recorder.landmarks();
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_NEAR(kept[0].x(), 2.01, 1e-12);
  EXPECT_NEAR(kept[0].y(), 0.0, 1e-12);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
