// The simulator as a whole: sensor clocks and their order, kidnaps that move
// the ground truth but not the odometry, dropouts, and determinism.

#include "tag_amcl/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim_recorder.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "testing/pose_matchers.h"

namespace tag_amcl {
namespace {

using testing::PoseNear;
using testing::SimRecorder;

const std::string kScenarios = std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios";

// The distance_sweep room (two tags on its west wall) with a short path,
// the sensors at the shipped settings but the cameras slowed down.
std::string ScenarioText(const std::string& extra_events = "", const std::string& odometry_model = "wheel",
                         bool camera = true, int seed = 5) {
  return "name: test\nseed: " + std::to_string(seed) +
         "\nstart_time: 500.0\nduration: 10.0\n"
         "world:\n  map: ../maps/distance_sweep.yaml\n  wall_height: 2.6\n"
         "  tags:\n"
         "    - {id: 0, size: 0.16, position: [0.0, 0.3, 0.45], rpy: [0, 0, 0]}\n"
         "    - {id: 1, size: 0.16, position: [0.0, -0.3, 0.45], rpy: [0, 0, 0]}\n"
         "robot:\n  waypoints:\n"
         "    - [0.0, 3.0, 0.0, \"180deg\"]\n"
         "    - [4.0, 2.0, 0.5, \"150deg\"]\n"
         "    - [8.0, 2.0, -0.5, \"-150deg\"]\n"
         "    - [10.0, 2.5, -0.5, \"180deg\"]\n" +
         (extra_events.empty() ? "" : "events:\n" + extra_events) +
         "sensors:\n"
         "  odometry: {model: " + odometry_model + ", rate: 50.0}\n"
         "  camera: {enabled: " + (camera ? "true" : "false") +
         ", calibration: ../config/cameras/c920_1280x720.yaml, rate: 5.0, time_offset: 0.013}\n"
         "  omnicam: {enabled: true, calibration: ../config/cameras/omnicam.yaml, rate: 5.0, time_offset: 0.027}\n";
}

SimRecorder RunScenario(const Scenario& scenario, double until = 1e9) {
  Simulator sim(scenario);
  SimRecorder rec;
  sim.runUntil(std::min(sim.endTime(), sim.stampAt(until)), &rec);
  return rec;
}

TEST(SimulatorTest, SensorClocksRatesAndOrder) {
  const Scenario s = ParseScenario(ScenarioText(), kScenarios);
  const SimRecorder rec = RunScenario(s);
  // [0, 10] s inclusive: 50 Hz odometry, 12.5 Hz scans and ground truth, 5 Hz cameras.
  EXPECT_EQ(rec.odometry.size(), 501u);
  EXPECT_EQ(rec.scans.size(), 126u);
  EXPECT_EQ(rec.truth.size(), rec.scans.size());
  EXPECT_EQ(rec.camera.size(), 50u);  // the last frame would be at 10.013 s
  EXPECT_EQ(rec.omni.size(), 50u);
  for (size_t k = 0; k < rec.scans.size(); ++k) {
    EXPECT_EQ(rec.scans[k].stamp, rec.truth[k].stamp);  // ground truth with every scan
    EXPECT_EQ(rec.scans[k].stamp, SecondsToSimTime(500.0) + static_cast<SimTime>(k) * 80000000);
    EXPECT_EQ(rec.scans[k].ranges.size(), 541u);
    EXPECT_EQ(rec.scans[k].frame_id, "laser");
  }
  EXPECT_EQ(rec.camera.front().stamp, SecondsToSimTime(500.013));
  EXPECT_EQ(rec.camera.front().frame_id, "camera_optical_frame");
  EXPECT_EQ(rec.omni.front().frame_id, "omnicam_link");
  // Stamp order; at a shared stamp the odometry comes first.
  for (size_t k = 1; k < rec.order.size(); ++k) {
    ASSERT_LE(rec.order[k - 1].stamp, rec.order[k].stamp);
    if (rec.order[k - 1].stamp == rec.order[k].stamp) {
      EXPECT_NE(rec.order[k].kind, 'o');
    }
  }
}

TEST(SimulatorTest, RunUntilInPiecesEqualsOneRun) {
  const Scenario s = ParseScenario(ScenarioText(), kScenarios);
  Simulator sim(s);
  SimRecorder pieces;
  for (double t = 0.37; t < 11.0; t += 0.37) sim.runUntil(sim.stampAt(t), &pieces);
  EXPECT_TRUE(sim.finished());
  const SimRecorder whole = RunScenario(s);
  ASSERT_EQ(pieces.order.size(), whole.order.size());
  EXPECT_EQ(pieces.scans.back().ranges, whole.scans.back().ranges);
  EXPECT_EQ(pieces.camera.back().hash, whole.camera.back().hash);
}

TEST(SimulatorTest, KidnapMovesTheGroundTruthButNotTheOdometry) {
  const std::string kidnap = "  - {type: kidnap, t: 5.04, pose: [5.5, 1.2, \"-90deg\"]}\n";
  for (const std::string model : {"perfect", "wheel"}) {
    const Scenario s = ParseScenario(ScenarioText(kidnap, model), kScenarios);
    const SimRecorder rec = RunScenario(s);
    // Ground truth: the scan at exactly t = 5.04 s (scan 63) is the landing pose.
    const SimTime kidnap_stamp = SecondsToSimTime(505.04);
    size_t at = 0;
    while (rec.truth[at].stamp < kidnap_stamp) ++at;
    ASSERT_EQ(rec.truth[at].stamp, kidnap_stamp);
    EXPECT_TRUE(PoseNear(rec.truth[at].pose, Pose2(5.5, 1.2, -M_PI / 2), 1e-9, 1e-9));
    const Pose2 truth_step = Between(rec.truth[at - 1].pose, rec.truth[at].pose);
    EXPECT_GT(std::hypot(truth_step.x, truth_step.y), 2.0) << model;
    // Odometry: no step across the kidnap larger than the motion of 20 ms.
    double largest = 0.0;
    for (size_t k = 1; k < rec.odometry.size(); ++k) {
      const Pose2 d = Between(rec.odometry[k - 1].pose, rec.odometry[k].pose);
      largest = std::max(largest, std::hypot(d.x, d.y));
    }
    EXPECT_LT(largest, 0.02) << model;  // the path is driven at <= 0.35 m/s
    if (model == "perfect") {
      // Perfect odometry is the path's own motion, teleport left out.
      Simulator sim(s);
      EXPECT_TRUE(PoseNear(rec.odometry.back().pose, sim.motion().motionBetween(0.0, 10.0), 1e-9, 1e-9));
      const Pose2 without_kidnap =
          Between(sim.motion().path().poseAt(0.0), sim.motion().path().poseAt(10.0));
      EXPECT_TRUE(PoseNear(rec.odometry.back().pose, without_kidnap, 1e-9, 1e-9));
    }
  }
}

TEST(SimulatorTest, DropoutsSilenceOneSensor) {
  const std::string events =
      "  - {type: dropout, sensor: laser, start: 2.0, end: 3.0}\n"
      "  - {type: dropout, sensor: camera, start: 4.0, end: 6.0}\n"
      "  - {type: dropout, sensor: odometry, start: 7.0, end: 7.5}\n";
  const Scenario s = ParseScenario(ScenarioText(events, "perfect"), kScenarios);
  const SimRecorder rec = RunScenario(s);
  auto t_of = [](SimTime stamp) { return SimTimeToSeconds(stamp) - 500.0; };
  EXPECT_EQ(rec.scans.size(), 126u - 13u);  // 2.0 .. 2.96
  for (const SimScan& scan : rec.scans) EXPECT_FALSE(t_of(scan.stamp) >= 2.0 && t_of(scan.stamp) < 3.0);
  EXPECT_EQ(rec.truth.size(), 126u);  // the truth does not drop out
  EXPECT_EQ(rec.camera.size(), 40u);
  for (const auto& f : rec.camera) EXPECT_FALSE(t_of(f.stamp) >= 4.0 && t_of(f.stamp) < 6.0);
  EXPECT_EQ(rec.odometry.size(), 501u - 25u);
  // The wheels kept counting: odometry after the gap is where the motion is.
  Simulator sim(s);
  EXPECT_TRUE(PoseNear(rec.odometry.back().pose, sim.motion().motionBetween(0.0, 10.0), 1e-9, 1e-9));
}

TEST(SimulatorTest, SameSeedSameSamplesOtherSeedOtherNoise) {
  const SimRecorder a = RunScenario(ParseScenario(ScenarioText("", "wheel", true, 5), kScenarios), 3.0);
  const SimRecorder b = RunScenario(ParseScenario(ScenarioText("", "wheel", true, 5), kScenarios), 3.0);
  const SimRecorder c = RunScenario(ParseScenario(ScenarioText("", "wheel", true, 6), kScenarios), 3.0);
  ASSERT_EQ(a.scans.size(), c.scans.size());
  for (size_t k = 0; k < a.scans.size(); ++k) {
    EXPECT_EQ(a.scans[k].ranges, b.scans[k].ranges);
    EXPECT_NE(a.scans[k].ranges, c.scans[k].ranges);
    EXPECT_TRUE(PoseNear(a.truth[k].pose, c.truth[k].pose, 0.0, 0.0));  // the truth is not noise
  }
  for (size_t k = 0; k < a.camera.size(); ++k) {
    EXPECT_EQ(a.camera[k].hash, b.camera[k].hash);
    EXPECT_NE(a.camera[k].hash, c.camera[k].hash);
    EXPECT_EQ(a.omni[k].hash, b.omni[k].hash);
    EXPECT_NE(a.omni[k].hash, c.omni[k].hash);
  }
  EXPECT_TRUE(PoseNear(a.odometry.back().pose, b.odometry.back().pose, 0.0, 0.0));
  EXPECT_FALSE(PoseNear(a.odometry.back().pose, c.odometry.back().pose, 1e-6, 1e-6));
}

TEST(SimulatorTest, SwitchingACameraOffKeepsTheLaserNoise) {
  const SimRecorder with = RunScenario(ParseScenario(ScenarioText("", "wheel", true), kScenarios), 2.0);
  const SimRecorder without = RunScenario(ParseScenario(ScenarioText("", "wheel", false), kScenarios), 2.0);
  ASSERT_EQ(with.scans.size(), without.scans.size());
  for (size_t k = 0; k < with.scans.size(); ++k) EXPECT_EQ(with.scans[k].ranges, without.scans[k].ranges);
  EXPECT_TRUE(without.camera.empty());
}

TEST(SimulatorTest, StaticTransformsAreTheMounts) {
  Simulator sim(ParseScenario(ScenarioText(), kScenarios));
  const auto mounts = sim.staticTransforms();
  ASSERT_EQ(mounts.size(), 4u);
  EXPECT_EQ(mounts[0].parent, "base_link");
  EXPECT_EQ(mounts[0].child, "laser");
  EXPECT_EQ(mounts[1].child, "camera_link");
  EXPECT_EQ(mounts[2].parent, "camera_link");
  EXPECT_EQ(mounts[2].child, "camera_optical_frame");
  EXPECT_EQ(mounts[3].child, "omnicam_link");
  // Optical frame: z forward (base x), x right (base -y), y down (base -z).
  const Eigen::Matrix3d r = mounts[2].transform.linear();
  EXPECT_TRUE(r.col(2).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(r.col(0).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(r.col(1).isApprox(-Eigen::Vector3d::UnitZ()));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
