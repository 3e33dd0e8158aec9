#pragma once
// Runs a Scenario: the robot's motion with its kidnaps, and every sensor on
// its own clock (stamp_k = start + time_offset + k / rate, exact in
// nanoseconds), merged in stamp order into a SimulatorSink. Deterministic:
// the same scenario and seed give the same samples, bit for bit, on the same
// build. Each sensor draws from its own Rng stream derived from the seed, so
// switching a camera off does not change the laser's noise.

#include <array>
#include <memory>
#include <vector>

#include "tag_amcl/common/random.h"
#include "tag_amcl/sim/camera_renderer.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/odometry_simulator.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/robot_motion.h"
#include "tag_amcl/sim/scenario.h"
#include "tag_amcl/sim/sim_outputs.h"
#include "tag_amcl/sim/sim_time.h"
#include "tag_amcl/sim/simulator_sink.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {

class Simulator {
 public:
  // Loads the map, builds the world and the sensors. Throws
  // std::invalid_argument (validation) or std::runtime_error (files).
  explicit Simulator(const Scenario& scenario);
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  const Scenario& scenario() const { return scenario_; }
  const World& world() const { return *world_; }
  const RobotMotion& motion() const { return motion_; }

  SimTime startTime() const { return start_; }
  // Last stamp of the run (INT64_MAX when endless).
  SimTime endTime() const { return end_; }
  // Stamp of the next sample (> endTime() when finished).
  SimTime nextStamp() const;
  bool finished() const { return nextStamp() > end_; }

  // Emits every sample with stamp <= until, in order.
  void runUntil(SimTime until, SimulatorSink* sink);

  // Seconds since the start -> stamp, and back.
  SimTime stampAt(double t) const { return start_ + SecondsToSimTime(t); }
  double timeOf(SimTime stamp) const { return SimTimeToSeconds(stamp - start_); }

  // The sensor mounts (base_link -> laser, -> camera_link -> optical frame,
  // -> omnicam_link) of the enabled sensors.
  std::vector<SimStaticTransform> staticTransforms() const;
  // Calibrations of the enabled cameras (nullptr when disabled).
  const CameraCalibration* cameraCalibration() const;
  const OmniCameraCalibration* omniCalibration() const;

  // The renderers, for tools and tests that want single frames.
  CameraRenderer* cameraRenderer() { return camera_.get(); }
  OmniCameraRenderer* omniRenderer() { return omnicam_.get(); }
  const LaserSimulator* laser() const { return laser_.get(); }

  // A stream of the seed for sensor `stream` (independent of the others).
  static uint64_t StreamSeed(uint64_t seed, uint64_t stream);

 private:
  enum Stream { kOdometry = 0, kGroundTruth, kLaser, kCamera, kOmnicam, kStreamCount };
  static constexpr uint64_t kCameraTimingStream = 16;  // the camera latency's own noise stream
  struct Clock {
    bool enabled = false;
    double rate = 1.0;
    SimTime offset = 0;
    int64_t next = 0;  // index of the next tick
    SimTime delay = 0;  // the next sample's stamp is its tick + delay (camera latency)
    SimTime stampOf(int64_t k) const;
    SimTime nextSampleStamp() const { return stampOf(next) + delay; }
  };
  // The camera's latency for the frame after the one stamped `previous`
  // (in order: a USB driver delivers frames in sequence).
  SimTime drawCameraDelay(SimTime previous);
  bool droppedOut(const std::string& sensor, double t) const;
  void emit(Stream stream, SimTime stamp, SimTime exposure, SimulatorSink* sink);
  static constexpr int kRollingShutterRows = 4;  // rows read out at one time

  const Scenario scenario_;
  std::unique_ptr<World> world_;
  RobotMotion motion_;
  SimTime start_ = 0, end_ = 0;
  std::array<Clock, kStreamCount> clocks_;
  std::unique_ptr<SceneClutter> clutter_;  // the laser keeps a pointer to it
  std::unique_ptr<LaserSimulator> laser_;
  std::unique_ptr<OdometrySimulator> odometry_;
  std::unique_ptr<CameraRenderer> camera_;
  std::unique_ptr<OmniCameraRenderer> omnicam_;
  Rng laser_rng_, odometry_rng_, camera_rng_, omnicam_rng_, camera_timing_rng_;
  double last_odometry_t_ = 0.0;
  SimScan scan_;
  SimImage image_;
};

}  // namespace tag_amcl
