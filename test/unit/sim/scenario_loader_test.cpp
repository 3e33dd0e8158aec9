// Every shipped scenario loads, validates and runs, and each world has the
// property it exists for; bad scenario files fail with messages that name
// the field.

#include "tag_amcl/sim/scenario_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <set>

#include "sim_recorder.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/simulator.h"
#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;

const std::string kRoot = TAG_AMCL_SOURCE_DIR;
const std::string kScenarios = kRoot + "/scenarios";

Scenario Load(const std::string& name) { return LoadScenario(kScenarios + "/" + name + ".yaml"); }

TEST(ScenarioLoaderTest, EveryShippedScenarioLoadsAndRuns) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    Scenario s;
    ASSERT_NO_THROW(s = LoadScenario(entry.path().string()));
    EXPECT_TRUE(ValidateScenario(s).empty());
    EXPECT_EQ(s.name, entry.path().stem().string());
    Simulator sim(s);
    testing::SimRecorder rec;
    sim.runUntil(sim.stampAt(0.1), &rec);
    EXPECT_FALSE(rec.scans.empty());
    EXPECT_FALSE(rec.odometry.empty());
  }
  EXPECT_GE(count, 4);
}

TEST(ScenarioLoaderTest, FactoryHasMachinesWithDualTagsAndEightPathPoints) {
  const Scenario s = Load("factory");
  EXPECT_GE(s.world.stations.size(), 5u);
  Simulator sim(s);
  std::set<int> ids;
  for (const WorldTag& t : sim.world().tags()) {
    EXPECT_FALSE(t.station.empty());
    EXPECT_TRUE(ids.insert(t.id).second) << "tag id " << t.id << " twice";
  }
  EXPECT_EQ(ids.size(), 2 * s.world.stations.size());
  // Path points: where the robot stands still.
  int stops = 0;
  for (size_t k = 1; k < s.waypoints.size(); ++k) {
    const Pose2 d = Between(s.waypoints[k - 1].pose, s.waypoints[k].pose);
    if (std::hypot(d.x, d.y) < 1e-9 && std::fabs(d.yaw) < 1e-9) ++stops;
  }
  EXPECT_EQ(stops, 8);
  EXPECT_DOUBLE_EQ(s.duration, 60.0);
  // Every stop faces a machine whose two tags are in the camera's view.
  const CameraRenderer* camera = sim.cameraRenderer();
  ASSERT_NE(camera, nullptr);
  for (size_t k = 1; k < s.waypoints.size(); ++k) {
    if (s.waypoints[k].t == s.waypoints[k - 1].t) continue;
    const Pose2 d = Between(s.waypoints[k - 1].pose, s.waypoints[k].pose);
    if (std::hypot(d.x, d.y) > 1e-9) continue;
    const Eigen::Isometry3d map_in_optical =
        (ToIsometry3(s.waypoints[k].pose) * camera->opticalInBase()).inverse();
    int in_view = 0;
    for (const WorldTag& t : sim.world().tags()) {
      bool all = true;
      for (const Eigen::Vector3d& c : t.cornersInMap()) {
        Eigen::Vector2d px;
        all = all && camera->model().project(map_in_optical * c, &px) && px.x() >= 0 && px.y() >= 0 &&
              px.x() < camera->model().width() && px.y() < camera->model().height();
      }
      in_view += all;
    }
    EXPECT_GE(in_view, 2) << "path point at t = " << s.waypoints[k].t;
  }
}

TEST(ScenarioLoaderTest, TrapIsSymmetricUnderAHalfTurn) {
  const Scenario s = Load("trap");
  const OccupancyMap map = LoadMapFromYaml(s.world.map_yaml);
  // The grid's centre is the map frame's origin: cell (i, j) <-> (w-1-i, h-1-j).
  double cx, cy;
  map.cellCenter(map.width() / 2, map.height() / 2, &cx, &cy);
  EXPECT_NEAR(cx - map.resolution() / 2, 0.0, 1e-9);
  EXPECT_NEAR(cy - map.resolution() / 2, 0.0, 1e-9);
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      ASSERT_EQ(map.value(i, j), map.value(map.width() - 1 - i, map.height() - 1 - j)) << i << "," << j;
    }
  }
  // So the laser sees the same scan from a pose and from its turned twin.
  Simulator sim(s);
  std::vector<float> a, b;
  for (const Pose2& p : {Pose2(-0.8, 0.3, 2.9), Pose2(0.6, -1.4, -1.2)}) {
    sim.laser()->scan(p, nullptr, &a);
    sim.laser()->scan(Pose2(-p.x, -p.y, NormalizeAngle(p.yaw + M_PI)), nullptr, &b);
    for (size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-4);
  }
  // ... while the tags (only on the machines) differ.
  std::set<std::string> stations;
  for (const WorldTag& t : sim.world().tags()) stations.insert(t.station);
  EXPECT_EQ(stations.size(), 2u);
  EXPECT_EQ(sim.world().tags().size(), 4u);
}

TEST(ScenarioLoaderTest, CorridorScanIsAmbiguousButTheOmnicameraIsNot) {
  const Scenario s = Load("corridor");
  Simulator sim(s);
  std::vector<float> a, b;
  sim.laser()->scan(Pose2(15.0, 1.0, 0.0), nullptr, &a);
  sim.laser()->scan(Pose2(15.3, 1.0, 0.0), nullptr, &b);  // 30 cm on, as in the paper
  for (size_t k = 0; k < a.size(); ++k) {
    if (std::isfinite(a[k]) || std::isfinite(b[k])) {
      EXPECT_NEAR(a[k], b[k], 1e-4) << "beam " << k;
    }
  }
  ASSERT_NE(sim.omniRenderer(), nullptr);
  cv::Mat ia, ib;
  sim.omniRenderer()->render(Pose2(15.0, 1.0, 0.0), nullptr, &ia);
  sim.omniRenderer()->render(Pose2(15.3, 1.0, 0.0), nullptr, &ib);
  cv::Mat diff;
  cv::absdiff(ia, ib, diff);
  EXPECT_GT(cv::countNonZero(diff > 30), 500);  // door frames moved
}

TEST(ScenarioLoaderTest, DistanceSweepStopsAtOneToFiveMetres) {
  const Scenario s = Load("distance_sweep");
  Simulator sim(s);
  ASSERT_EQ(sim.world().tags().size(), 2u);
  const Eigen::Isometry3d optical_in_base = sim.cameraRenderer()->opticalInBase();
  std::vector<double> distances;
  for (size_t k = 1; k < s.waypoints.size(); k += 2) {
    const Pose2 stop = s.waypoints[k].pose;
    EXPECT_TRUE(PoseNear(stop, s.waypoints[k - 1].pose, 1e-12, 1e-12));
    const Eigen::Vector3d camera = (ToIsometry3(stop) * optical_in_base).translation();
    distances.push_back(camera.x());  // the tag wall is x = 0
  }
  ASSERT_EQ(distances.size(), 5u);
  for (int d = 1; d <= 5; ++d) EXPECT_NEAR(distances[d - 1], d, 1e-9);
}

// --- bad files ---------------------------------------------------------------

std::vector<std::string> Problems(const std::string& text) {
  try {
    ParseScenario(text, kScenarios, "bad.yaml");
  } catch (const ScenarioError& e) {
    return e.problems();
  }
  return {};
}

bool Mentions(const std::vector<std::string>& problems, const std::string& what) {
  for (const std::string& p : problems) {
    if (p.find(what) != std::string::npos) return true;
  }
  return false;
}

const std::string kMinimal =
    "world: {map: ../maps/distance_sweep.yaml}\n"
    "robot: {waypoints: [[0, 3.0, 0.0, 0.0]]}\n";

TEST(ScenarioLoaderTest, MinimalScenarioTakesTheDefaults) {
  const Scenario s = ParseScenario(kMinimal, kScenarios);
  EXPECT_TRUE(s.laser_enabled);
  EXPECT_FALSE(s.camera.enabled);  // no calibration given: no camera
  EXPECT_EQ(s.laser.beams, 541);
  EXPECT_DOUBLE_EQ(s.odometry.rate, 50.0);
}

TEST(ScenarioLoaderTest, UnknownKeysAndBadValuesAreNamed) {
  const auto p = Problems(kMinimal +
                          "sensors:\n"
                          "  lasr: {rate: 10}\n"
                          "  laser: {rate: fast, angle_min: \"-135degrees\"}\n"
                          "  odometry: {model: tank}\n"
                          "events:\n"
                          "  - {type: dropout, sensor: sonar, start: 1, end: 2}\n"
                          "  - {type: teleport, t: 3}\n");
  EXPECT_TRUE(Mentions(p, "sensors.lasr is not a known key")) << ::testing::PrintToString(p);
  EXPECT_TRUE(Mentions(p, "sensors.laser.rate must be a number"));
  EXPECT_TRUE(Mentions(p, "sensors.laser.angle_min must be a number (radians, or e.g. \"90deg\")"));
  EXPECT_TRUE(Mentions(p, "events[1].type 'teleport' must be kidnap or dropout"));
}

TEST(ScenarioLoaderTest, ValidationMessagesNameFieldValueAndRule) {
  const auto p = Problems(kMinimal +
                          "sensors:\n"
                          "  odometry: {model: tank}\n"
                          "events:\n"
                          "  - {type: dropout, sensor: sonar, start: 1, end: 2}\n");
  EXPECT_TRUE(Mentions(p, "sensors.odometry.model 'tank' must be wheel, alpha or perfect")) << ::testing::PrintToString(p);
  EXPECT_TRUE(Mentions(p, "dropout sensor 'sonar'"));
}

TEST(ScenarioLoaderTest, MissingFilesAreNamed) {
  EXPECT_TRUE(Mentions(Problems("world: {map: ../maps/nowhere.yaml}\nrobot: {waypoints: [[0, 0, 0, 0]]}\n"),
                       "nowhere.yaml"));
  EXPECT_TRUE(Mentions(Problems(kMinimal + "sensors:\n  camera: {calibration: ../config/cameras/none.yaml}\n"),
                       "none.yaml"));
  EXPECT_TRUE(Mentions(Problems("robot: {waypoints: [[0, 0, 0, 0]]}\n"), "world is required"));
  try {
    LoadScenario(kScenarios + "/no_such_scenario.yaml");
    ADD_FAILURE() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
}

TEST(ScenarioLoaderTest, StationOffTheMapAndTagInsideAWallAreRefused) {
  Scenario off = ParseScenario(kMinimal, kScenarios);
  StationParams station;
  station.name = "ghost";
  station.center_x = 3.0;
  station.center_y = 0.0;
  station.length = 1.6;
  off.world.stations.push_back(station);
  try {
    Simulator sim(off);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stations 'ghost'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not occupied in the map"), std::string::npos) << e.what();
  }
  Scenario buried = ParseScenario(kMinimal, kScenarios);
  WorldTagParams tag;
  tag.id = 3;
  tag.pose_in_map = Pose3{-0.1, 0.0, 0.45, 0.0, 0.0, 0.0};  // 10 cm inside the west wall
  buried.world.tags.push_back(tag);
  try {
    Simulator sim(buried);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tag 3 lies inside an occupied cell"), std::string::npos) << e.what();
  }
}

TEST(ScenarioLoaderTest, AnglesInDegrees) {
  const Scenario s = ParseScenario(
      "world: {map: ../maps/distance_sweep.yaml}\n"
      "robot: {waypoints: [[0, 3.0, 0.0, \"90deg\"], [1, 3.0, 0.0, -1.5]]}\n",
      kScenarios);
  EXPECT_NEAR(s.waypoints[0].pose.yaw, M_PI / 2, 1e-12);
  EXPECT_NEAR(s.waypoints[1].pose.yaw, -1.5, 1e-12);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
