#include "tag_amcl/sim/simulator.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {

namespace {
constexpr double kPersonHeight = 1.8;  // m: a person hides the tags below
}  // namespace

uint64_t Simulator::StreamSeed(uint64_t seed, uint64_t stream) {
  // splitmix64 of (seed, stream): neighbouring seeds and streams decorrelate.
  uint64_t z = seed * 0x9e3779b97f4a7c15ULL + (stream + 1) * 0xd1b54a32d192ed03ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

SimTime Simulator::Clock::stampOf(int64_t k) const {
  return offset + static_cast<SimTime>(std::llround(static_cast<double>(k) * 1e9 / rate));
}

Simulator::Simulator(const Scenario& scenario) : scenario_(scenario) {
  const std::vector<std::string> errors = ValidateScenario(scenario_);
  ThrowIfInvalid("", errors);
  world_ = std::make_unique<World>(scenario_.world, LoadMapFromYaml(scenario_.world.map_yaml));
  motion_ = RobotMotion(scenario_.makePath(), scenario_.kidnaps);
  start_ = SecondsToSimTime(scenario_.start_time);
  end_ = scenario_.duration > 0.0 ? start_ + SecondsToSimTime(scenario_.duration)
                                  : std::numeric_limits<SimTime>::max();

  const uint64_t seed = scenario_.seed;
  odometry_rng_.reseed(StreamSeed(seed, kOdometry));
  laser_rng_.reseed(StreamSeed(seed, kLaser));
  camera_rng_.reseed(StreamSeed(seed, kCamera));
  omnicam_rng_.reseed(StreamSeed(seed, kOmnicam));

  odometry_ = std::make_unique<OdometrySimulator>(scenario_.odometry);
  clocks_[kOdometry] = {true, scenario_.odometry.rate,
                        start_ + SecondsToSimTime(scenario_.odometry.time_offset), 0};
  clutter_ = std::make_unique<SceneClutter>(scenario_.clutter, world_->map(), scenario_.makePath(),
                                            scenario_.duration, seed);
  if (scenario_.laser_enabled) {
    laser_ = std::make_unique<LaserSimulator>(scenario_.laser, *world_, clutter_.get());
    clocks_[kLaser] = {true, scenario_.laser.rate, start_ + SecondsToSimTime(scenario_.laser.time_offset), 0};
  }
  // Ground truth with every scan by default (same stamps), else its own rate.
  if (scenario_.ground_truth.rate > 0.0) {
    clocks_[kGroundTruth] = {true, scenario_.ground_truth.rate, start_, 0};
  } else {
    clocks_[kGroundTruth] = clocks_[kLaser];
  }
  if (scenario_.camera.enabled) {
    const Eigen::Isometry3d optical_in_base =
        scenario_.camera.camera_in_base.toIsometry() * OpticalFrameInBodyFrame();
    camera_ = std::make_unique<CameraRenderer>(scenario_.camera.render, scenario_.camera.calibration,
                                               optical_in_base, *world_);
    clocks_[kCamera] = {true, scenario_.camera.rate, start_ + SecondsToSimTime(scenario_.camera.time_offset), 0};
    camera_timing_rng_.reseed(StreamSeed(seed, kCameraTimingStream));
    clocks_[kCamera].delay = drawCameraDelay(std::numeric_limits<SimTime>::min());
  }
  if (scenario_.omnicam.enabled) {
    omnicam_ = std::make_unique<OmniCameraRenderer>(scenario_.omnicam.render, scenario_.omnicam.calibration,
                                                    scenario_.omnicam.omnicam_in_base.toIsometry(), *world_);
    clocks_[kOmnicam] = {true, scenario_.omnicam.rate,
                         start_ + SecondsToSimTime(scenario_.omnicam.time_offset), 0};
  }
}

SimTime Simulator::nextStamp() const {
  SimTime best = std::numeric_limits<SimTime>::max();
  for (const Clock& c : clocks_) {
    if (c.enabled) best = std::min(best, c.nextSampleStamp());
  }
  return best;
}

SimTime Simulator::drawCameraDelay(SimTime previous) {
  const CameraSimParams& p = scenario_.camera;
  if (p.latency <= 0.0 && p.latency_jitter <= 0.0) return 0;
  double latency = p.latency;
  if (p.latency_jitter > 0.0) latency = std::max(0.0, latency + p.latency_jitter * camera_timing_rng_.gaussian());
  const Clock& c = clocks_[kCamera];
  SimTime delay = SecondsToSimTime(latency);
  // Never before the frame in front of it.
  if (previous != std::numeric_limits<SimTime>::min()) delay = std::max(delay, previous + 1 - c.stampOf(c.next));
  return delay;
}

bool Simulator::droppedOut(const std::string& sensor, double t) const {
  for (const DropoutEvent& d : scenario_.dropouts) {
    if (d.sensor == sensor && t >= d.start && t < d.end) return true;
  }
  return false;
}

void Simulator::runUntil(SimTime until, SimulatorSink* sink) {
  const SimTime limit = std::min(until, end_);
  while (true) {
    int best = -1;
    SimTime best_stamp = std::numeric_limits<SimTime>::max();
    for (int k = 0; k < kStreamCount; ++k) {
      const Clock& c = clocks_[k];
      if (!c.enabled) continue;
      const SimTime s = c.nextSampleStamp();
      if (s < best_stamp) {  // strict: ties go to the lower stream (odometry first)
        best_stamp = s;
        best = k;
      }
    }
    if (best < 0 || best_stamp > limit) return;
    const SimTime exposure = best_stamp - clocks_[best].delay;
    ++clocks_[best].next;
    if (best == kCamera) clocks_[best].delay = drawCameraDelay(best_stamp);
    emit(static_cast<Stream>(best), best_stamp, exposure, sink);
  }
}

void Simulator::emit(Stream stream, SimTime stamp, SimTime exposure, SimulatorSink* sink) {
  const double t = timeOf(stamp);
  switch (stream) {
    case kOdometry: {
      // The encoders count through a message dropout; only messages are lost.
      const Pose2 truth_motion = motion_.motionBetween(last_odometry_t_, t);
      odometry_->update(truth_motion, t - last_odometry_t_, &odometry_rng_);
      last_odometry_t_ = t;
      if (droppedOut("odometry", t)) return;
      const OdometrySimParams& p = scenario_.odometry;
      SimOdometry o;
      o.stamp = stamp;
      o.frame_id = p.frame_id;
      o.child_frame_id = p.child_frame_id;
      o.pose = odometry_->pose();
      o.twist = odometry_->twist();
      o.pose_variance_xy = p.pose_variance_xy;
      o.pose_variance_yaw = p.pose_variance_yaw;
      o.twist_variance_xy = p.twist_variance_xy;
      o.twist_variance_yaw = p.twist_variance_yaw;
      sink->onOdometry(o);
      return;
    }
    case kGroundTruth: {
      SimGroundTruth g;
      g.stamp = stamp;
      g.frame_id = scenario_.ground_truth.frame_id;
      g.child_frame_id = scenario_.ground_truth.child_frame_id;
      g.pose = motion_.truthAt(t);
      g.twist = motion_.twistAt(t);
      sink->onGroundTruth(g);
      return;
    }
    case kLaser: {
      // Draw the noise even when dropped out, so a dropout does not shift
      // the noise of every later scan.
      const LaserSimParams& p = scenario_.laser;
      laser_->scan(motion_.truthAt(t), t, &laser_rng_, &scan_.ranges);
      if (droppedOut("laser", t)) return;
      scan_.stamp = stamp;
      scan_.frame_id = p.frame_id;
      scan_.angle_min = static_cast<float>(p.angle_min);
      scan_.angle_max = static_cast<float>(laser_->angleMax());
      scan_.angle_increment = static_cast<float>(p.angle_increment);
      scan_.time_increment = 0.0f;  // the sweep is simulated as a snapshot
      scan_.scan_time = static_cast<float>(1.0 / p.rate);
      scan_.range_min = static_cast<float>(p.range_min);
      scan_.range_max = static_cast<float>(p.range_max);
      sink->onScan(scan_);
      return;
    }
    case kCamera: {
      // The scene as it was at the exposure (the centre row), stamped on arrival.
      const double te = timeOf(exposure);
      if (droppedOut("camera", te)) return;
      const CameraRenderParams& r = scenario_.camera.render;
      const double rolling = scenario_.camera.rolling_shutter;
      std::vector<Pose2> poses;
      if (rolling > 0.0) {
        // Row bands of kRollingShutterRows rows, each at its own time.
        const int rows = camera_->model().height();
        const int bands = std::max(1, (rows + kRollingShutterRows - 1) / kRollingShutterRows);
        for (int b = 0; b < bands; ++b) {
          poses.push_back(motion_.truthAt(te + rolling * ((b + 0.5) / bands - 0.5)));
        }
      } else if (r.motion_blur_exposure > 0.0 && r.motion_blur_samples > 1) {
        for (int k = 0; k < r.motion_blur_samples; ++k) {
          poses.push_back(motion_.truthAt(te - r.motion_blur_exposure +
                                          r.motion_blur_exposure * (k + 0.5) / r.motion_blur_samples));
        }
      } else {
        poses.push_back(motion_.truthAt(te));
      }
      // People between the camera and a tag hide it (below their height).
      std::vector<int> hidden;
      const Eigen::Vector3d camera = (ToIsometry3(poses[poses.size() / 2]) *
                                      scenario_.camera.camera_in_base.toIsometry()).translation();
      for (const WorldTag& tag : world_->tags()) {
        const Eigen::Vector3d p = tag.tag_in_map.translation();
        if (p.z() < kPersonHeight && clutter_->blocks(te, camera.x(), camera.y(), p.x(), p.y())) {
          hidden.push_back(tag.id);
        }
      }
      camera_->setHiddenTags(std::move(hidden));
      // Per frame seed: the noise of frame k depends only on (seed, stamp).
      camera_rng_.reseed(StreamSeed(scenario_.seed ^ static_cast<uint64_t>(stamp), kCamera));
      if (!sink->wantsCameraPixels()) image_.image.release();
      else if (rolling > 0.0) camera_->renderRollingShutter(poses, &camera_rng_, &image_.image);
      else camera_->render(poses, &camera_rng_, &image_.image);
      image_.stamp = stamp;
      image_.exposure_stamp = exposure;
      image_.frame_id = scenario_.camera.optical_frame_id;
      image_.encoding = r.encoding;
      sink->onCameraImage(image_);
      return;
    }
    case kOmnicam: {
      if (droppedOut("omnicam", t)) return;
      omnicam_rng_.reseed(StreamSeed(scenario_.seed ^ static_cast<uint64_t>(stamp), kOmnicam));
      if (sink->wantsOmniPixels()) omnicam_->render(motion_.truthAt(t), &omnicam_rng_, &image_.image);
      else image_.image.release();
      image_.stamp = stamp;
      image_.exposure_stamp = stamp;
      image_.frame_id = scenario_.omnicam.frame_id;
      image_.encoding = scenario_.omnicam.render.encoding;
      sink->onOmniImage(image_);
      return;
    }
    default:
      return;
  }
}

std::vector<SimStaticTransform> Simulator::staticTransforms() const {
  std::vector<SimStaticTransform> out;
  const std::string& base = scenario_.odometry.child_frame_id;
  if (scenario_.laser_enabled) {
    out.push_back({base, scenario_.laser.frame_id, scenario_.laser.laser_in_base.toIsometry()});
  }
  if (scenario_.camera.enabled) {
    out.push_back({base, scenario_.camera.frame_id, scenario_.camera.camera_in_base.toIsometry()});
    out.push_back({scenario_.camera.frame_id, scenario_.camera.optical_frame_id, OpticalFrameInBodyFrame()});
  }
  if (scenario_.omnicam.enabled) {
    out.push_back({base, scenario_.omnicam.frame_id, scenario_.omnicam.omnicam_in_base.toIsometry()});
  }
  return out;
}

const CameraCalibration* Simulator::cameraCalibration() const {
  return camera_ ? &scenario_.camera.calibration : nullptr;
}

const OmniCameraCalibration* Simulator::omniCalibration() const {
  return omnicam_ ? &scenario_.omnicam.calibration : nullptr;
}

}  // namespace tag_amcl
