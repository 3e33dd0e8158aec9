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
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/feature_map_recorder.h"
#include "tag_amcl/features/landmark_reweighter.h"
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
  // The landmark plugin's core (features/landmark_reweighter.h) added to the
  // localizer, fed the omnicamera frames (with the odometry at their stamps)
  // when the scenario's omnicamera is enabled and landmarks.use_omnicam.
  bool use_landmarks = false;
  LandmarkReweighterParams landmarks;
  // The feature map: loaded from feature_map_file, or built from the
  // world's map with the world's vertical edges (door frames painted on
  // walls, which the occupancy map cannot show); saved when save_feature_map is set.
  FeatureMapBuildParams feature_map;
  std::string feature_map_file;
  std::string save_feature_map;
  // With use_landmarks: a feature map recorded by driving (FeatureMapRecorder)
  // from the localizer's estimate at each filter update while it is
  // TRACKING, built with `feature_map` and saved here when the run ends.
  std::string record_feature_map;
  FeatureMapRecorderParams recorder;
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
  double scan_conflict = 0.0;  // ScanConsistency at the estimate (filter updates only)
  double scan_support = 0.0;
  bool kidnap_declared = false;
  bool fell_back_to_global = false;
  bool recovered = false;      // a recovery hypothesis took over (KIDNAPPED -> TRACKING)
  bool kidnap_cleared = false; // the tracked pose fits again (KIDNAPPED -> TRACKING)
  bool expanded = false;       // the local expansion replaced a drifted set (TRACKING)
  std::string reason;  // the localizer's transition reason
  // With use_landmarks, of this scan's filter update (zeros without one).
  int landmark_lines = 0, landmark_points = 0;
  bool landmark_reweighted = false;
  bool heading_hint = false;      // the particles' yaw was drawn around the main-direction heading
  double heading_offset = 0.0;    // rad, measured heading - the estimate's (when valid)
  // Camera timing (issue 12, item 4).
  double seed_mahalanobis2 = 0.0;  // of the seed applied on this scan (0 when seeded or none)
  double camera_time_offset = 0.0; // s, what the next seed's odometry is looked up with
  bool offset_estimated = false;   // the estimator reports
  double offset_estimate = 0.0;    // s (0 until it reports)
  double offset_sigma = -1.0;      // s (-1 until it reports)
  int offset_samples = 0;
};

struct RunCounts {
  int scans = 0, camera_frames = 0, frames_with_tags = 0, seeds = 0;
  // Sum over the seeds of (exposure - stamp) of their frames: the true camera time offset.
  double seed_exposure_offset_sum = 0.0;
  double tag_processing_seconds = 0.0;  // wall time in the tag localizer
  double filter_seconds = 0.0;          // wall time in Localizer::processScan
  int filter_updates = 0;
  double filter_update_seconds = 0.0;   // wall time in the processScan calls that updated
  // use_landmarks:
  int omni_frames = 0;                  // handed to the landmark reweighter
  int landmark_reweighted = 0, heading_hints = 0;
  double landmark_seconds = 0.0;        // wall time in the reweighter per update (extraction, weighting, heading)
  double omni_frame_seconds = 0.0;      // wall time detecting the frames' edges (when each arrives)
  size_t feature_map_lines = 0, feature_map_points = 0;
  // record_feature_map: updates recorded, what they gave, the map built.
  int recorded_updates = 0, recorded_landmark_sightings = 0;
  size_t recorded_surface_points = 0, recorded_landmark_clusters = 0;
  size_t recorded_lines = 0, recorded_points = 0, recorded_edge_points = 0;
};

class SimulatedRun {
 public:
  // Throws std::invalid_argument on invalid parameters (as the nodes refuse
  // to start). The map is the scenario world's.
  SimulatedRun(Scenario scenario, const LocalizerParams& localizer, TagMap tag_map,
               const SimulatedRunOptions& options);
  ~SimulatedRun();

  // Runs the whole scenario; `on_row` is called after every scan. With
  // record_feature_map, saves the recorded map at the end (throws
  // std::invalid_argument when nothing was recorded, FeatureMapError when
  // the file cannot be written).
  void run(const std::function<void(const RunRow&)>& on_row);

  const Scenario& scenario() const;
  const RunCounts& counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tag_amcl
