#include "tag_amcl/experiments/simulated_run.h"

#include <chrono>
#include <deque>
#include <stdexcept>

#include "tag_amcl/features/feature_map_io.h"
#include "tag_amcl/features/feature_map_recording.h"
#include "tag_amcl/filter/scan_driver.h"
#include "tag_amcl/sim/simulator.h"
#include "tag_amcl/sim/simulator_sink.h"

namespace tag_amcl {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// s: a seed's speed and yaw rate come from the odometry over this window up
// to its exposure (as the node; nothing waits for later odometry).
constexpr double kSeedMotionWindow = 0.04;

// Odometry between two 50 Hz samples, as tf interpolates it.
Pose2 Interpolate(const Pose2& a, const Pose2& b, double f) {
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), NormalizeAngle(a.yaw + f * AngleDiff(b.yaw, a.yaw))};
}

}  // namespace

struct SimulatedRun::Impl : public SimulatorSink {
  Scenario scenario;
  SimulatedRunOptions options;
  Simulator simulator;
  std::shared_ptr<const OccupancyMap> map;
  Localizer localizer;
  std::unique_ptr<TagFrameLocalizer> tags;
  std::shared_ptr<LandmarkReweighter> landmarks;
  std::unique_ptr<FeatureMapRecording> recording;
  ScanDriver driver{ScanDriverParams{}};
  cv::Mat pending_omni;
  double pending_omni_t = 0.0;
  Eigen::Isometry3d camera_optical_in_base = Eigen::Isometry3d::Identity();
  std::deque<std::pair<double, Pose2>> odometry;  // (t, odom pose), the last second
  bool started = false;
  RunCounts counts;
  cv::Mat pending_frame;
  double pending_frame_t = 0.0;
  double pending_frame_exposure_t = 0.0;
  const std::function<void(const RunRow&)>* on_row = nullptr;

  Impl(Scenario s, const LocalizerParams& params, TagMap tag_map, const SimulatedRunOptions& o)
      : scenario(std::move(s)),
        options(o),
        simulator(scenario),
        map(std::make_shared<OccupancyMap>(simulator.world().map())),
        localizer(params, map) {
    if (options.use_tags && scenario.camera.enabled && simulator.cameraCalibration()) {
      tags = std::make_unique<TagFrameLocalizer>(std::move(tag_map), options.tags,
                                                 *simulator.cameraCalibration());
      camera_optical_in_base = CameraOpticalInBase();
    }
    if (options.use_landmarks) addLandmarks();
    if (!options.record_feature_map.empty()) {
      if (!options.use_landmarks) throw std::invalid_argument("record_feature_map needs use_landmarks");
      recording = std::make_unique<FeatureMapRecording>(options.recorder, options.landmarks.extractor.scan);
    }
  }

  void saveRecording() {
    const FeatureMapRecorder& r = recording->recorder();
    counts.recorded_updates = r.updates();
    counts.recorded_landmark_sightings = r.landmarkObservations();
    counts.recorded_surface_points = r.surfacePoints();
    counts.recorded_landmark_clusters = r.landmarkClusters();
    const FeatureMap recorded = r.build(options.feature_map);
    counts.recorded_lines = recorded.lines().size();
    counts.recorded_points = recorded.points().size();
    for (const MapPoint& p : recorded.points()) counts.recorded_edge_points += p.kind == MapPointKind::kVerticalEdge;
    SaveFeatureMap(recorded, options.record_feature_map);
  }

  void addLandmarks() {
    std::shared_ptr<FeatureMap> features;
    if (!options.feature_map_file.empty()) {
      features = std::make_shared<FeatureMap>(LoadFeatureMap(options.feature_map_file));
    } else {
      std::vector<Eigen::Vector2d> edges;
      for (const VerticalEdge& e : simulator.world().verticalEdges()) edges.emplace_back(e.x, e.y);
      features = std::make_shared<FeatureMap>(BuildFeatureMap(*map, options.feature_map, edges));
    }
    if (!options.save_feature_map.empty()) SaveFeatureMap(*features, options.save_feature_map);
    counts.feature_map_lines = features->lines().size();
    counts.feature_map_points = features->points().size();
    landmarks = std::make_shared<LandmarkReweighter>(options.landmarks, features, "landmarks");
    if (options.landmarks.use_omnicam && scenario.omnicam.enabled && simulator.omniCalibration()) {
      const Pose3& m = scenario.omnicam.omnicam_in_base;
      landmarks->setOmniCamera(*simulator.omniCalibration(), Pose2(m.x, m.y, m.yaw));
    }
    localizer.addReweighter(landmarks);
  }

  // base_link -> camera_link -> optical frame from the simulator's mounts.
  Eigen::Isometry3d CameraOpticalInBase() const {
    const std::vector<SimStaticTransform> mounts = simulator.staticTransforms();
    const std::string& optical = scenario.camera.optical_frame_id;
    Eigen::Isometry3d chain = Eigen::Isometry3d::Identity();
    std::string frame = optical;
    for (int depth = 0; depth < 8 && frame != scenario.odometry.child_frame_id; ++depth) {
      bool found = false;
      for (const SimStaticTransform& m : mounts) {
        if (m.child == frame) {
          chain = m.transform * chain;
          frame = m.parent;
          found = true;
          break;
        }
      }
      if (!found) throw std::invalid_argument("no mount chain from base to " + optical);
    }
    return chain;
  }

  bool odometryAt(double t, Pose2* pose) const {
    if (odometry.empty() || t < odometry.front().first - 1e-9) return false;
    for (size_t k = 1; k < odometry.size(); ++k) {
      if (odometry[k].first >= t) {
        const auto& [t0, p0] = odometry[k - 1];
        const auto& [t1, p1] = odometry[k];
        *pose = Interpolate(p0, p1, t1 > t0 ? (t - t0) / (t1 - t0) : 1.0);
        return true;
      }
    }
    if (t - odometry.back().first > 1e-6) return false;
    *pose = odometry.back().second;
    return true;
  }

  void onOdometry(const SimOdometry& o) override {
    odometry.emplace_back(simulator.timeOf(o.stamp), o.pose);
    while (odometry.size() > 60) odometry.pop_front();
    processPendingFrame();
  }

  bool wantsCameraPixels() const override { return tags != nullptr; }
  bool wantsOmniPixels() const override { return landmarks && landmarks->hasOmniCamera(); }

  // A frame waits for the odometry sample after its stamp (tf would too).
  void onCameraImage(const SimImage& image) override {
    if (!tags || image.image.empty()) return;
    ++counts.camera_frames;
    pending_frame = image.image.clone();
    pending_frame_t = simulator.timeOf(image.stamp);
    pending_frame_exposure_t = simulator.timeOf(image.exposure_stamp);
    processPendingFrame();
  }

  // An omnicamera frame waits for the odometry after its stamp too.
  void onOmniImage(const SimImage& image) override {
    if (!landmarks || !landmarks->hasOmniCamera() || image.image.empty()) return;
    image.image.copyTo(pending_omni);
    pending_omni_t = simulator.timeOf(image.stamp);
    processPendingFrame();
  }

  void processPendingFrame() {
    if (!pending_omni.empty()) {
      Pose2 odom;
      if (odometryAt(pending_omni_t, &odom)) {
        landmarks->setOmniFrame(pending_omni, pending_omni_t, &odom);
        ++counts.omni_frames;
        counts.omni_frame_seconds += 1e-3 * landmarks->lastUpdate().frame_ms;
        pending_omni.release();
      }
    }
    if (pending_frame.empty()) return;
    TagSeed seed;
    // As the node: odometry at image stamp + camera_time_offset (or its estimate).
    seed.applied_time_offset = localizer.cameraTimeOffset();
    const double exposure = pending_frame_t + seed.applied_time_offset;
    if (!odometryAt(exposure, &seed.odom_at_stamp)) return;
    // The motion over the window before the exposure (as the node).
    Pose2 before;
    if (odometryAt(exposure - kSeedMotionWindow, &before)) {
      SetSeedMotion(before, seed.odom_at_stamp, kSeedMotionWindow, &seed);
    }
    const Clock::time_point start = Clock::now();
    const TagFrameResult result = tags->process(pending_frame, camera_optical_in_base);
    counts.tag_processing_seconds += SecondsSince(start);
    pending_frame.release();
    if (!result.tags.empty()) ++counts.frames_with_tags;
    if (!result.solution.ok) return;
    ++counts.seeds;
    counts.seed_exposure_offset_sum += pending_frame_exposure_t - pending_frame_t;
    seed.base_in_map = result.solution.base_in_map;
    seed.covariance = result.solution.covariance;
    localizer.submitTagSeed(seed);
  }

  void onScan(const SimScan& s) override {
    const double t = simulator.timeOf(s.stamp);
    LaserScan scan;
    scan.stamp = t;
    scan.ranges = s.ranges;
    scan.angle_min = s.angle_min;
    scan.angle_increment = s.angle_increment;
    scan.range_min = s.range_min;
    scan.range_max = s.range_max;
    scan.laser_in_base = simulator.laser()->laserInBase();
    const DrivenScan driven = driver.process(
        &localizer, scan,
        [&](double offset, Pose2* odom, std::string*) { return odometryAt(t + offset, odom); },
        [&](const Pose2&) {
          if (started) return;
          started = true;
          if (options.start == StartMode::kGlobal) {
            localizer.globalLocalization();
          } else if (options.start == StartMode::kTruth) {
            localizer.setPose(simulator.motion().truthAt(t), Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
          }
        });
    if (!driven.processed()) return;
    const Pose2& odom = driven.odom_pose;
    const ScanUpdate& update = driven.update;
    ++counts.scans;
    counts.filter_seconds += driven.filter_seconds;
    if (update.filter_updated) {
      ++counts.filter_updates;
      counts.filter_update_seconds += driven.filter_seconds;
    }

    RunRow row;
    row.t = t;
    row.truth = simulator.motion().truthAt(t);
    row.has_estimate = localizer.hasEstimate();
    if (row.has_estimate) row.estimate = localizer.poseAt(odom);
    row.state = localizer.state();
    row.particles = localizer.particles().size();
    if (row.particles > 0) row.spread = localizer.spread();
    row.filter_updated = update.filter_updated;
    row.seed_applied = update.seed_applied;
    row.seed_outcome = update.seed_outcome;
    row.scan_fit = update.scan_fit;
    row.scan_conflict = update.consistency.conflict();
    row.scan_support = update.consistency.support();
    row.kidnap_declared = update.kidnap_declared;
    row.fell_back_to_global = update.fell_back_to_global;
    row.recovered = update.recovered;
    row.kidnap_cleared = update.kidnap_cleared;
    row.expanded = update.expanded;
    row.reason = localizer.transitionReason();
    row.seed_mahalanobis2 = update.seed_applied ? update.seed_mahalanobis2 : 0.0;
    const CameraTimeOffsetEstimator& offset = localizer.cameraTimeOffsetEstimator();
    row.camera_time_offset = localizer.cameraTimeOffset();
    row.offset_estimated = offset.reporting();
    row.offset_estimate = offset.reporting() ? offset.offset() : 0.0;
    row.offset_sigma = offset.reporting() ? offset.offsetSigma() : -1.0;
    row.offset_samples = offset.samples();
    if (landmarks && update.filter_updated) {
      const LandmarkUpdateStats& l = landmarks->lastUpdate();
      if (l.stamp == t) {
        row.landmark_lines = l.lines;
        row.landmark_points = l.points;
        row.landmark_reweighted = l.reweighted;
        row.heading_offset = l.heading_valid ? l.heading_offset : 0.0;
        counts.landmark_seconds += 1e-3 * (l.extract_ms + l.weight_ms + l.heading_ms);
      }
      row.heading_hint = update.heading_hint_applied;
      if (update.reweighted > 0) ++counts.landmark_reweighted;
      if (update.heading_hint_applied) ++counts.heading_hints;
      // With the landmarks measured at this scan.
      if (recording && l.stamp == t) recording->add(localizer, update, odom, scan, landmarks->lastObservation().points);
    }
    if (on_row && *on_row) (*on_row)(row);
  }
};

SimulatedRun::SimulatedRun(Scenario scenario, const LocalizerParams& localizer, TagMap tag_map,
                           const SimulatedRunOptions& options)
    : impl_(std::make_unique<Impl>(std::move(scenario), localizer, std::move(tag_map), options)) {
  if (!impl_->simulator.laser()) throw std::invalid_argument("the scenario has no laser");
}

SimulatedRun::~SimulatedRun() = default;

void SimulatedRun::run(const std::function<void(const RunRow&)>& on_row) {
  impl_->on_row = &on_row;
  impl_->simulator.runUntil(impl_->simulator.endTime(), impl_.get());
  impl_->on_row = nullptr;
  if (impl_->recording) impl_->saveRecording();
}

const Scenario& SimulatedRun::scenario() const { return impl_->scenario; }
const RunCounts& SimulatedRun::counts() const { return impl_->counts; }

}  // namespace tag_amcl
