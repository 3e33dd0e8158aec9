#include "tag_amcl/experiments/simulated_run.h"

#include <chrono>
#include <deque>
#include <stdexcept>

#include "tag_amcl/sim/simulator.h"
#include "tag_amcl/sim/simulator_sink.h"

namespace tag_amcl {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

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
  Eigen::Isometry3d camera_optical_in_base = Eigen::Isometry3d::Identity();
  std::deque<std::pair<double, Pose2>> odometry;  // (t, odom pose), the last second
  bool started = false;
  RunCounts counts;
  cv::Mat pending_frame;
  double pending_frame_t = 0.0;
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
  bool wantsOmniPixels() const override { return false; }

  // A frame waits for the odometry sample after its stamp (tf would too).
  void onCameraImage(const SimImage& image) override {
    if (!tags || image.image.empty()) return;
    ++counts.camera_frames;
    pending_frame = image.image.clone();
    pending_frame_t = simulator.timeOf(image.stamp);
    processPendingFrame();
  }

  void processPendingFrame() {
    if (pending_frame.empty()) return;
    TagSeed seed;
    if (!odometryAt(pending_frame_t, &seed.odom_at_stamp)) return;
    const Clock::time_point start = Clock::now();
    const TagFrameResult result = tags->process(pending_frame, camera_optical_in_base);
    counts.tag_processing_seconds += SecondsSince(start);
    pending_frame.release();
    if (!result.tags.empty()) ++counts.frames_with_tags;
    if (!result.solution.ok) return;
    ++counts.seeds;
    seed.base_in_map = result.solution.base_in_map;
    seed.covariance = result.solution.covariance;
    localizer.submitTagSeed(seed);
  }

  void onScan(const SimScan& s) override {
    const double t = simulator.timeOf(s.stamp);
    Pose2 odom;
    if (!odometryAt(t, &odom)) return;
    if (!started) {
      started = true;
      if (options.start == StartMode::kGlobal) {
        localizer.globalLocalization();
      } else if (options.start == StartMode::kTruth) {
        localizer.setPose(simulator.motion().truthAt(t), Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal());
      }
    }
    LaserScan scan;
    scan.stamp = t;
    scan.ranges = s.ranges;
    scan.angle_min = s.angle_min;
    scan.angle_increment = s.angle_increment;
    scan.range_min = s.range_min;
    scan.range_max = s.range_max;
    scan.laser_in_base = simulator.laser()->laserInBase();
    ++counts.scans;
    const Clock::time_point start = Clock::now();
    const ScanUpdate update = localizer.processScan(odom, scan);
    counts.filter_seconds += SecondsSince(start);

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
    row.kidnap_declared = update.kidnap_declared;
    row.fell_back_to_global = update.fell_back_to_global;
    row.reason = localizer.transitionReason();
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
}

const Scenario& SimulatedRun::scenario() const { return impl_->scenario; }
const RunCounts& SimulatedRun::counts() const { return impl_->counts; }

}  // namespace tag_amcl
