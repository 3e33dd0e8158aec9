#pragma once
// What the map does not hold: people walking through the
// hall and past the robot, boxes and pallets parked in it, and places where
// the world has changed since the map was made (a machine moved, a door
// open in the world but closed in the map). The laser sees all of it; the
// localizer is still given the original map. The cameras render the map's
// world, except that a person between the camera and a tag hides the tag
// (blocks()).
//
// People are discs (radius 0.15-0.25 m: a person's legs and body at the scan
// height) that walk straight between random goals in free space at their own
// speed, pausing at each; `near_robot` of them take their goals next to the
// robot's path, so they cross its view and stand beside it. Their paths are
// drawn once from the seed: same scenario, same crowd.

#include <cstdint>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/map/occupancy_map.h"
#include "tag_amcl/sim/robot_path.h"

namespace tag_amcl {

struct ClutterRect {
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  // m, map frame
};

struct SceneClutterParams {
  int people = 0;                  // walkers
  int near_robot = 0;              // of them, walking to points beside the robot's path
  double radius_min = 0.15, radius_max = 0.25;  // m
  double speed_min = 0.5, speed_max = 1.2;      // m/s
  double pause_max = 4.0;          // s, standing at each goal (uniform in [0, pause_max])
  double near_distance = 1.0;      // m, how close to the path the near walkers' goals lie
  std::vector<ClutterRect> objects;  // boxes, pallets: solid in the world, not in the map
  std::vector<ClutterRect> cleared;  // solid in the map, free in the world (an open door, a machine's old place)
  std::vector<ClutterRect> filled;   // free in the map, solid in the world (a machine's new place)
  uint64_t seed = 0;                 // 0: the scenario's seed
  bool empty() const { return people == 0 && objects.empty() && cleared.empty() && filled.empty(); }
};

std::vector<std::string> ValidateSceneClutterParams(const SceneClutterParams& params);

struct ClutterDisc {
  double x = 0.0, y = 0.0, radius = 0.0;
};

class SceneClutter {
 public:
  SceneClutter() = default;
  // Draws the walkers over [0, duration] s (duration <= 0: 600 s, then they
  // stand). Throws std::invalid_argument on invalid params.
  SceneClutter(const SceneClutterParams& params, const OccupancyMap& map, const RobotPath& path,
               double duration, uint64_t scenario_seed);

  const SceneClutterParams& params() const { return params_; }
  // The people at time t (s since the start).
  void discsAt(double t, std::vector<ClutterDisc>* discs) const;
  // Range from (x, y) along the unit direction (dx, dy) to the nearest disc,
  // or +inf.
  static double RangeToDiscs(const std::vector<ClutterDisc>& discs, double x, double y, double dx, double dy);
  // Whether a person at time t stands between (x0, y0) and (x1, y1) (the
  // camera and a tag below a person's height): the tag is hidden.
  bool blocks(double t, double x0, double y0, double x1, double y1) const;
  // Applies objects, cleared and filled to row-major solid labels of `map`'s grid.
  void applyStatic(const OccupancyMap& map, std::vector<uint8_t>* solid) const;

 private:
  struct Leg {
    double t0, t1;         // walking from (x0, y0) at t0 to (x1, y1) at t1, then standing until the next leg
    double x0, y0, x1, y1;
  };
  struct Walker {
    double radius;
    std::vector<Leg> legs;
  };
  SceneClutterParams params_;
  std::vector<Walker> walkers_;
};

}  // namespace tag_amcl
