#pragma once
// Everything one simulated run needs, as read from a scenario YAML
// (scenarios/*.yaml, format in docs/simulator.md): the world, the robot's
// path and events, every sensor with its mount, rate and noise, the seed.

#include <cstdint>
#include <string>
#include <vector>

#include "tag_amcl/camera/camera_calibration.h"
#include "tag_amcl/sim/camera_renderer.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/odometry_simulator.h"
#include "tag_amcl/camera/omni_camera_model.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/sim/robot_motion.h"
#include "tag_amcl/sim/robot_path.h"
#include "tag_amcl/sim/scene_clutter.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {

struct CameraSimParams {
  bool enabled = true;
  double rate = 30.0;          // Hz (C920: 30 fps at 720p and 1080p)
  double time_offset = 0.013;  // s, first frame after the start (not in step with the laser)
  std::string calibration_file;  // ROS camera_info YAML (resolved path)
  CameraCalibration calibration;
  std::string frame_id = "camera_link";                  // REP-103 body frame of the camera
  std::string optical_frame_id = "camera_optical_frame";  // the images' frame
  // camera_link in base_link: on a mast at the Robotino's front, level.
  Pose3 camera_in_base{0.10, 0.0, 0.45, 0.0, 0.0, 0.0};
  CameraRenderParams render;
  // Timing of a USB camera: a frame is exposed at its
  // tick (the centre row; rolling shutter spreads the rows around it) and
  // stamped and published when it arrives, latency + jitter later (a
  // driver such as usb_cam stamps on arrival). All 0: an ideal camera.
  double latency = 0.0;          // s, mean of exposure -> stamp
  double latency_jitter = 0.0;   // s, standard deviation (Gaussian, truncated at latency 0)
  double rolling_shutter = 0.0;  // s, readout of the first to the last row (C920: ~0.03)
};

struct OmniCameraSimParams {
  bool enabled = true;
  double rate = 10.0;
  double time_offset = 0.027;
  std::string calibration_file;
  OmniCameraCalibration calibration;
  std::string frame_id = "omnicam_link";  // the mirror's focus; the images' frame
  Pose3 omnicam_in_base{0.0, 0.0, 0.60, 0.0, 0.0, 0.0};
  OmniCameraRenderParams render;
};

struct GroundTruthParams {
  std::string frame_id = "map";
  std::string child_frame_id = "base_link";
  double rate = 0.0;  // Hz; <= 0: with every laser scan, same stamps
};

// A sensor switched off for [start, end) (s since the start): no messages.
struct DropoutEvent {
  std::string sensor;  // laser | camera | omnicam | odometry
  double start = 0.0;
  double end = 0.0;
};

struct Scenario {
  std::string name;
  std::string source_file;   // the YAML it came from ("" when built in code)
  uint64_t seed = 0;
  double start_time = 1000.0;  // s, ROS time of the run's start (t = 0)
  double duration = 60.0;      // s; <= 0: endless (the robot stays at the path's end)

  WorldParams world;  // world.map_yaml resolved against the scenario's directory

  // Path: waypoints, or a velocity script from a start pose.
  bool path_is_velocity_script = false;
  std::vector<Waypoint> waypoints;
  Pose2 velocity_start;
  std::vector<VelocityCommand> velocity_commands;

  std::vector<KidnapEvent> kidnaps;
  std::vector<DropoutEvent> dropouts;
  SceneClutterParams clutter;  // people, objects and changes the map does not hold

  bool laser_enabled = true;
  LaserSimParams laser;
  OdometrySimParams odometry;
  CameraSimParams camera;
  OmniCameraSimParams omnicam;
  GroundTruthParams ground_truth;

  // Throws std::invalid_argument as RobotPath does.
  RobotPath makePath() const;
};

// Every problem, one message each, naming the field ("sensors.camera.rate
// (0) must be > 0"). Does not read files.
std::vector<std::string> ValidateScenario(const Scenario& scenario);

}  // namespace tag_amcl
