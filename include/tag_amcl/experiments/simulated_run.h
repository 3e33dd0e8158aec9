#pragma once
// A scenario run in one process, faster than real time and deterministic:
// the simulator's odometry, scans and camera frames go straight into a
// Localizer and a TagFrameLocalizer, with no ROS in between, the way
// tag_amcl_node and tag_localizer_node are wired (a frame's tag seed holds at
// its image stamp and is applied with the next scan). One row per scan
// records the truth, the estimate and the filter's state: the experiments
// (tools/run_experiments.py) and `make demo` are built on it.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/localizer.h"
#include "tag_amcl/sim/scenario.h"
#include "tag_amcl/tags/tag_frame_localizer.h"
#include "tag_amcl/tags/tag_map.h"

namespace tag_amcl {

enum class StartMode {
  kUninitialized,  // wait for a tag seed (the proposed method)
  kGlobal,         // uniform global localization at the first scan (classic)
  kTruth,          // the true start pose with a small covariance (tracking only)
};

struct SimulatedRunOptions {
  StartMode start = StartMode::kUninitialized;
  bool use_tags = true;  // run the tag localizer on the camera frames
  TagFrameLocalizerParams tags;
};

struct RunRow {
  double t = 0.0;  // s since the scenario's start (scan stamp)
  Pose2 truth;
  bool has_estimate = false;
  Pose2 estimate;  // base_link in map at the scan's time (map -> odom * odom)
  LocalizationState state = LocalizationState::kUninitialized;
  size_t particles = 0;
  ParticleSpread spread;
  bool filter_updated = false;
  bool seed_applied = false;
  SeedOutcome seed_outcome = SeedOutcome::kIgnored;
  double scan_fit = 0.0;
  bool kidnap_declared = false;
  bool fell_back_to_global = false;
  std::string reason;  // the localizer's transition reason
};

struct RunCounts {
  int scans = 0, camera_frames = 0, frames_with_tags = 0, seeds = 0;
  double tag_processing_seconds = 0.0;  // wall time in the tag localizer
  double filter_seconds = 0.0;          // wall time in Localizer::processScan
};

class SimulatedRun {
 public:
  // Throws std::invalid_argument on invalid parameters (as the nodes refuse
  // to start). The map is the scenario world's.
  SimulatedRun(Scenario scenario, const LocalizerParams& localizer, TagMap tag_map,
               const SimulatedRunOptions& options);
  ~SimulatedRun();

  // Runs the whole scenario; `on_row` is called after every scan.
  void run(const std::function<void(const RunRow&)>& on_row);

  const Scenario& scenario() const;
  const RunCounts& counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tag_amcl
