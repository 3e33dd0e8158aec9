#pragma once
// Where the simulated Robotino is at every time: a holonomic path given either
// as timed waypoints (x, y, yaw linearly interpolated between consecutive
// waypoints, so the robot can strafe and turn at once, or turn on the spot
// when two waypoints share x, y) or as a velocity script (body-frame vx, vy,
// wz held for a duration each, integrated exactly from a start pose). Before
// the first and after the last time the robot stands still.
//
// Times are seconds since the start of the run.

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct Waypoint {
  double t = 0.0;  // s
  Pose2 pose;      // base_link in map
};

struct VelocityCommand {
  double duration = 0.0;  // s
  double vx = 0.0;        // m/s, base_link x (forward)
  double vy = 0.0;        // m/s, base_link y (left): strafing
  double wz = 0.0;        // rad/s
};

// Velocity of base_link expressed in base_link.
struct BodyTwist {
  double vx = 0.0, vy = 0.0, wz = 0.0;
};

class RobotPath {
 public:
  RobotPath() = default;  // standing at the origin

  // Throws std::invalid_argument when empty, times do not increase strictly,
  // or a pose is not finite. The yaw between two waypoints turns the short way.
  static RobotPath FromWaypoints(const std::vector<Waypoint>& waypoints);
  // Throws std::invalid_argument on a negative duration or non-finite value.
  static RobotPath FromVelocityCommands(const Pose2& start, const std::vector<VelocityCommand>& commands);

  Pose2 poseAt(double t) const;
  BodyTwist twistAt(double t) const;
  double endTime() const { return segments_.empty() ? 0.0 : segments_.back().t1; }

 private:
  // Linear segments interpolate start -> end in the map frame; twist
  // segments hold a body twist from start.
  struct Segment {
    double t0 = 0.0, t1 = 0.0;
    bool linear = true;
    Pose2 start, end;
    double dyaw = 0.0;  // linear: signed yaw change
    BodyTwist twist;    // twist segments
  };
  Pose2 start_;
  std::vector<Segment> segments_;
};

// exp of a constant body twist held for `dt`: the motion in the start frame.
Pose2 IntegrateTwist(const BodyTwist& twist, double dt);

}  // namespace tag_amcl
