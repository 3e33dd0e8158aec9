#pragma once
// Simulated SICK S300 (first paper, Table 1: 270 degree scan, 0.5 degree
// angular resolution, 30 m distance measuring range): exact ranges from the
// grid (GridRayCaster, cells whose obstacle reaches above the scan plane),
// then Gaussian range noise, random short readings (dust, legs, clutter), and
// dropouts, quantised to the sensor's resolution.

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/sim/grid_ray_caster.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/sim/scene_clutter.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {

struct LaserSimParams {
  std::string frame_id = "laser";
  // Mount: the S300 on the Robotino's front, scan plane 0.2 m above the floor.
  // Only yaw and an upside-down mount (roll = pi) are allowed: the scan stays
  // horizontal.
  Pose3 laser_in_base{0.12, 0.0, 0.20, 0.0, 0.0, 0.0};
  double rate = 12.5;          // Hz
  double time_offset = 0.0;    // s, stamp of the first scan after the start
  double angle_min = -0.75 * M_PI;        // rad (-135 degrees)
  double angle_increment = M_PI / 360.0;  // rad (0.5 degrees)
  int beams = 541;                        // 270 degrees / 0.5 + 1
  double range_min = 0.05;   // m
  double range_max = 30.0;   // m (S300 distance measuring range)
  double range_sigma = 0.01;      // m, Gaussian range noise (1 sigma)
  double range_resolution = 0.01; // m, readings come in whole centimetres (0: off)
  double clutter_probability = 0.002;  // per beam: a short reading, uniform in [range_min, true range)
  double dropout_probability = 0.001;  // per beam: no return
  // What a beam without a return reads: "inf" (REP 117), "max" (range_max,
  // what amcl calls a max-range reading) or "nan".
  std::string no_return = "inf";
};

std::vector<std::string> ValidateLaserSimParams(const LaserSimParams& params);

class LaserSimulator {
 public:
  // Throws std::invalid_argument with the validation messages. `clutter`
  // (may be null; must outlive the simulator) adds what the map does not
  // hold: its objects and changes to the grid, its people at scan time.
  LaserSimulator(const LaserSimParams& params, const World& world, const SceneClutter* clutter = nullptr);

  // Ranges of one scan with base_link at `base_in_map` at time t (s since
  // the start: where the clutter's people are), noise from `rng` (nullptr:
  // exact ranges, no random short readings or dropouts, not quantised).
  void scan(const Pose2& base_in_map, double t, Rng* rng, std::vector<float>* ranges) const;
  void scan(const Pose2& base_in_map, Rng* rng, std::vector<float>* ranges) const {
    scan(base_in_map, 0.0, rng, ranges);
  }

  // The laser's planar pose in base_link (yaw of the mount; an upside-down
  // mount mirrors the beam angles, which scan() accounts for).
  Pose2 laserInBase() const { return laser_in_base_; }
  bool upsideDown() const { return upside_down_; }
  const LaserSimParams& params() const { return params_; }
  double angleMax() const { return params_.angle_min + (params_.beams - 1) * params_.angle_increment; }

 private:
  const LaserSimParams params_;
  Pose2 laser_in_base_;
  bool upside_down_ = false;
  float no_return_value_ = 0.0f;
  GridRayCaster caster_;
  const SceneClutter* clutter_ = nullptr;
  mutable std::vector<ClutterDisc> discs_;
};

}  // namespace tag_amcl
