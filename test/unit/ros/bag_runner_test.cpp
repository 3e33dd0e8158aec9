// RunLocalizerOnBag on a bag written by the simulator's bag writer: the bag
// runner and the simulated run both feed the Localizer through ScanDriver,
// so on the same scenario, seed and start they estimate the same trajectory:
// the only difference is odometry interpolated by tf2 from the bag's /tf
// instead of by the simulated run itself, nanosecond stamps and float ranges.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "tag_amcl/experiments/simulated_run.h"
#include "tag_amcl/ros/bag_localization.h"
#include "tag_amcl/ros/localizer_node_params.h"
#include "tag_amcl/ros/param_reader.h"
#include "tag_amcl/ros/sim_bag_writer.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

Scenario LaserOnlyFactory() {
  Scenario s = LoadScenario(std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios/factory.yaml");
  s.seed = 3;
  s.duration = 25.0;
  s.camera.enabled = false;  // the bag runner reads scans and tf only
  s.omnicam.enabled = false;
  return s;
}

LocalizerNodeParams RobotinoParams() {
  YamlParamReader reader(std::string(TAG_AMCL_SOURCE_DIR) + "/config/robotino.yaml");
  std::vector<std::string> errors;
  LocalizerNodeParams params = LoadLocalizerNodeParams(&reader, &errors);
  EXPECT_TRUE(errors.empty()) << errors.front();
  params.localizer.random_seed = 11;
  return params;
}

TEST(BagRunnerTest, ASimulatorBagGivesTheSimulatedRunsTrajectory) {
  const Scenario scenario = LaserOnlyFactory();
  const LocalizerNodeParams params = RobotinoParams();

  // The simulated run, started at the truth.
  SimulatedRunOptions options;
  options.start = StartMode::kTruth;
  options.use_tags = false;
  SimulatedRun run(scenario, params.localizer, TagMap(), options);
  std::map<long, RunRow> rows;  // by ms since the start
  run.run([&](const RunRow& r) { rows[std::lround(r.t * 1000.0)] = r; });
  ASSERT_GT(rows.size(), 100u);
  const RunRow& first = rows.begin()->second;

  // The same run written to a bag and replayed, started where the simulated run started.
  testing::TempDir dir;
  const std::string bag = dir.file("factory.bag");
  {
    Simulator simulator(scenario);
    SimBagWriter writer(bag, simulator, SimBagOptions{});
    simulator.runUntil(simulator.endTime(), &writer);
    writer.close();
  }
  Localizer localizer(params.localizer, std::make_shared<const OccupancyMap>(Simulator(scenario).world().map()));
  localizer.setPose(first.truth, Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
  BagRunOptions bag_options;
  bag_options.bag_path = bag;
  int compared = 0, estimates = 0;
  double sum_difference = 0.0, max_difference = 0.0, final_error = 0.0;
  const BagRunSummary summary = RunLocalizerOnBag(bag_options, params, &localizer, [&](const ScanRecord& r) {
    const auto row = rows.find(std::lround((r.stamp - scenario.start_time) * 1000.0));
    if (row == rows.end() || !row->second.has_estimate || !localizer.hasEstimate()) return;
    const double d = std::hypot(r.pose_in_map.x - row->second.estimate.x, r.pose_in_map.y - row->second.estimate.y);
    sum_difference += d;
    max_difference = std::max(max_difference, d);
    ++compared;
    estimates += r.update.filter_updated;
    final_error = std::hypot(r.pose_in_map.x - row->second.truth.x, r.pose_in_map.y - row->second.truth.y);
  });

  std::printf(
      "bag vs simulated run: %d scans compared, %d updates, difference mean %.4f m, max %.4f m; "
      "final error %.3f m\n",
      compared, estimates, sum_difference / std::max(compared, 1), max_difference,
      final_error);
  EXPECT_EQ(summary.scans_malformed, 0);
  EXPECT_EQ(summary.scans_stale, 0);
  EXPECT_LE(summary.scans_without_odometry, 1);  // a first scan before the first odometry
  EXPECT_GE(summary.scans_processed, static_cast<int>(rows.size()) - 1);
  EXPECT_GE(compared, static_cast<int>(rows.size()) - 2) << "scans of the bag not in the simulated run";
  EXPECT_GT(estimates, 20);
  // tf2's interpolation and the run's own differ in rounding only: the same
  // particles, resampled alike, to the millimetre.
  EXPECT_LT(max_difference, 0.001);
  EXPECT_LT(final_error, 0.15);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
