// End to end on the corridor (scenarios/corridor.yaml, as tag_amcl_sim_run
// --method tracking --landmarks default --record-feature-map runs it): a
// feature map recorded from the localizer's estimate, saved and loaded back,
// localizes a second run (another seed) about as well as the map built from
// the world.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tag_amcl/experiments/simulated_run.h"
#include "tag_amcl/features/feature_map_io.h"
#include "tag_amcl/ros/localizer_node_params.h"
#include "tag_amcl/ros/param_reader.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

struct RunError {
  double final_error = 0.0;  // m, |estimate - truth| at the last scan
  double max_along = 0.0;    // m, worst |x error| (along the corridor) while tracking
  RunCounts counts;
};

RunError RunCorridor(uint64_t seed, const SimulatedRunOptions& options) {
  Scenario scenario = LoadScenario(std::string(TAG_AMCL_SOURCE_DIR) + "/scenarios/corridor.yaml");
  scenario.seed = seed;
  YamlParamReader reader(std::string(TAG_AMCL_SOURCE_DIR) + "/config/robotino.yaml");
  reader.set("kidnap_detection", "false");  // as tools/corridor_experiment.py runs it
  std::vector<std::string> errors;
  LocalizerNodeParams node = LoadLocalizerNodeParams(&reader, &errors);
  EXPECT_TRUE(errors.empty()) << errors.front();
  node.localizer.random_seed = seed;
  SimulatedRun run(scenario, node.localizer, TagMap(), options);
  RunError out;
  RunRow last;
  run.run([&](const RunRow& r) {
    last = r;
    if (r.has_estimate && r.state == LocalizationState::kTracking) {
      out.max_along = std::max(out.max_along, std::fabs(r.estimate.x - r.truth.x));
    }
  });
  EXPECT_TRUE(last.has_estimate);
  out.final_error = std::hypot(last.estimate.x - last.truth.x, last.estimate.y - last.truth.y);
  out.counts = run.counts();
  return out;
}

SimulatedRunOptions Landmarks() {
  SimulatedRunOptions o;
  o.start = StartMode::kTruth;
  o.use_tags = false;
  o.use_landmarks = true;
  return o;
}

TEST(FeatureMapRecordingTest, RecordedMapLocalizesLikeTheBuiltOne) {
  testing::TempDir dir;
  const std::string recorded = dir.file("recorded.yaml");

  // Seed 1 on the built map, recording from its estimate.
  SimulatedRunOptions record = Landmarks();
  record.record_feature_map = recorded;
  const RunError a = RunCorridor(1, record);
  const RunCounts& c = a.counts;
  std::printf("recording run (built map, seed 1): final error %.3f m, worst along %.3f m; recorded %d of %d "
              "updates: %zu surface points, %d sightings in %zu clusters -> %zu lines, %zu points (%zu edges)\n",
              a.final_error, a.max_along, c.recorded_updates, c.filter_updates, c.recorded_surface_points,
              c.recorded_landmark_sightings, c.recorded_landmark_clusters, c.recorded_lines, c.recorded_points,
              c.recorded_edge_points);
  EXPECT_GT(c.recorded_updates, c.filter_updates / 2);
  EXPECT_GE(c.recorded_edge_points, 10u);

  // The file is a feature map.
  const FeatureMap loaded = LoadFeatureMap(recorded);
  EXPECT_EQ(loaded.lines().size(), c.recorded_lines);
  EXPECT_EQ(loaded.points().size(), c.recorded_points);

  // Seed 2 on the built map and on the recorded one.
  const RunError built = RunCorridor(2, Landmarks());
  SimulatedRunOptions replay = Landmarks();
  replay.feature_map_file = recorded;
  const RunError again = RunCorridor(2, replay);
  std::printf("seed 2: built map final error %.3f m, worst along %.3f m; recorded map final error %.3f m, worst "
              "along %.3f m (%d of %d updates reweighted)\n",
              built.final_error, built.max_along, again.final_error, again.max_along,
              again.counts.landmark_reweighted, again.counts.filter_updates);
  EXPECT_EQ(again.counts.feature_map_lines, c.recorded_lines);
  // Generous: the recorded map is as good as the estimate it came from (a few cm).
  EXPECT_LT(again.final_error, std::max(0.10, 2.0 * built.final_error));
  EXPECT_LT(again.max_along, std::max(0.15, 2.0 * built.max_along));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
