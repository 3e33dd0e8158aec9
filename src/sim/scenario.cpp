#include "tag_amcl/sim/scenario.h"

#include <cmath>
#include <sstream>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {
namespace {

// What the camera and the omnicamera (sensors.<name>) must both have, in
// this order: a rate in (0, 120] Hz, a finite mount and a valid calibration
// (its messages under sensors.<name>.calibration).
void ValidateCameraBasics(const std::string& name, double rate, const Pose3& mount,
                          const std::vector<std::string>& calibration_errors, std::vector<std::string>* errors) {
  const std::string key = "sensors." + name;
  if (!(rate > 0.0) || rate > 120.0) {
    errors->push_back(key + ".rate (" + FormatNumber(rate) + ") must be in (0, 120] Hz");
  }
  if (!mount.isFinite()) errors->push_back(key + ".mount must be finite numbers");
  for (const std::string& e : calibration_errors) errors->push_back(key + ".calibration: " + e);
}

}  // namespace

RobotPath Scenario::makePath() const {
  if (path_is_velocity_script) return RobotPath::FromVelocityCommands(velocity_start, velocity_commands);
  return RobotPath::FromWaypoints(waypoints);
}

std::vector<std::string> ValidateScenario(const Scenario& s) {
  std::vector<std::string> errors;
  auto append = [&](const std::vector<std::string>& more) {
    errors.insert(errors.end(), more.begin(), more.end());
  };
  if (!std::isfinite(s.start_time) || s.start_time <= 0.0) {
    errors.push_back("start_time (" + FormatNumber(s.start_time) + ") must be > 0 (ROS time 0 means 'no time')");
  }
  if (!std::isfinite(s.duration)) errors.push_back("duration must be a number");
  append(ValidateWorldParams(s.world));
  try {
    s.makePath();
  } catch (const std::exception& e) {
    errors.push_back(std::string("robot: ") + e.what());
  }
  for (auto& e : ValidateSceneClutterParams(s.clutter)) errors.push_back(e);
  for (size_t k = 0; k < s.kidnaps.size(); ++k) {
    const KidnapEvent& e = s.kidnaps[k];
    if (!(e.t > 0.0)) errors.push_back("events: kidnap at t = " + FormatNumber(e.t) + " must be after the start (t > 0)");
  }
  for (const DropoutEvent& d : s.dropouts) {
    if (d.sensor != "laser" && d.sensor != "camera" && d.sensor != "omnicam" && d.sensor != "odometry") {
      errors.push_back("events: dropout sensor '" + d.sensor + "' must be laser, camera, omnicam or odometry");
    }
    if (!(d.end > d.start)) {
      errors.push_back("events: dropout of " + d.sensor + " needs start (" + FormatNumber(d.start) + ") < end (" +
                       FormatNumber(d.end) + ")");
    }
  }
  if (s.laser_enabled) append(ValidateLaserSimParams(s.laser));
  append(ValidateOdometrySimParams(s.odometry));
  if (s.camera.enabled) {
    ValidateCameraBasics("camera", s.camera.rate, s.camera.camera_in_base,
                         ValidateCameraCalibration(s.camera.calibration), &errors);
    append(ValidateCameraRenderParams(s.camera.render));
    const CameraSimParams& c = s.camera;
    if (!(c.latency >= 0.0 && c.latency <= 1.0)) {
      errors.push_back("sensors.camera.latency (" + FormatNumber(c.latency) + ") must be in [0, 1] s");
    }
    if (!(c.latency_jitter >= 0.0 && c.latency_jitter <= 0.5)) {
      errors.push_back("sensors.camera.latency_jitter (" + FormatNumber(c.latency_jitter) +
                       ") must be in [0, 0.5] s");
    }
    if (!(c.rolling_shutter >= 0.0 && c.rolling_shutter < 1.0 / c.rate)) {
      errors.push_back("sensors.camera.rolling_shutter (" + FormatNumber(c.rolling_shutter) +
                       ") must be >= 0 s and shorter than a frame period (1 / rate)");
    }
    if (c.rolling_shutter > 0.0 && c.render.motion_blur_exposure > 0.0) {
      errors.push_back("sensors.camera.rolling_shutter and motion_blur cannot be combined");
    }
    if (s.camera.frame_id.empty() || s.camera.optical_frame_id.empty()) {
      errors.push_back("sensors.camera frame ids must not be empty");
    }
  }
  if (s.omnicam.enabled) {
    ValidateCameraBasics("omnicam", s.omnicam.rate, s.omnicam.omnicam_in_base,
                         ValidateOmniCameraCalibration(s.omnicam.calibration), &errors);
    append(ValidateOmniCameraRenderParams(s.omnicam.render));
    if (s.omnicam.omnicam_in_base.z >= s.world.wall_height) {
      errors.push_back("sensors.omnicam.mount z (" + FormatNumber(s.omnicam.omnicam_in_base.z) +
                       ") must be below world.wall_height");
    }
  }
  if (s.camera.enabled && s.camera.camera_in_base.z >= s.world.wall_height) {
    errors.push_back("sensors.camera.mount z (" + FormatNumber(s.camera.camera_in_base.z) + ") must be below world.wall_height");
  }
  if (!std::isfinite(s.ground_truth.rate)) errors.push_back("sensors.ground_truth.rate must be a number");
  if (s.ground_truth.rate <= 0.0 && !s.laser_enabled) {
    errors.push_back("sensors.ground_truth.rate must be > 0 when the laser is disabled");
  }
  // Frame ids must be distinct: one tf tree.
  std::vector<std::string> frames = {s.odometry.frame_id, s.odometry.child_frame_id};
  if (s.laser_enabled) frames.push_back(s.laser.frame_id);
  if (s.camera.enabled) {
    frames.push_back(s.camera.frame_id);
    frames.push_back(s.camera.optical_frame_id);
  }
  if (s.omnicam.enabled) frames.push_back(s.omnicam.frame_id);
  for (size_t a = 0; a < frames.size(); ++a) {
    for (size_t b = a + 1; b < frames.size(); ++b) {
      if (frames[a] == frames[b]) errors.push_back("frame id '" + frames[a] + "' is used by two frames");
    }
  }
  if (s.ground_truth.frame_id == s.odometry.frame_id) {
    errors.push_back("sensors.ground_truth.frame_id must differ from the odometry frame ('" +
                     s.odometry.frame_id + "')");
  }
  return errors;
}

}  // namespace tag_amcl
