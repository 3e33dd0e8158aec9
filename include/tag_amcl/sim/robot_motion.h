#pragma once
// The robot's true motion with kidnaps: the path, cut into pieces at each
// kidnap. A kidnap teleports the robot at time t, with no trace in the
// odometry (the wheels did not turn):
//   - `to_pose`: it lands at `pose` and carries on with the rest of the path
//     moved rigidly with it (a velocity script carries on unchanged);
//   - otherwise it jumps to where the path is at `path_time` and follows the
//     path from there (a jump along a waypoint path, e.g. to a station on
//     the other side of the hall).
// truth(t) = K_k * path(t + offset_k) on piece k, and the body motion between
// two times is the path's own motion inside each piece, teleports left out.

#include <vector>

#include "tag_amcl/sim/robot_path.h"

namespace tag_amcl {

struct KidnapEvent {
  double t = 0.0;        // s since the start
  bool to_pose = true;
  Pose2 pose;            // to_pose: base_link in map right after the kidnap
  double path_time = 0.0;  // !to_pose: the path's time to jump to
};

class RobotMotion {
 public:
  RobotMotion() = default;
  // Kidnaps are sorted by time; throws std::invalid_argument for two at the
  // same time or a non-finite one.
  RobotMotion(RobotPath path, std::vector<KidnapEvent> kidnaps);

  // base_link in map at time t (s since the start).
  Pose2 truthAt(double t) const;
  BodyTwist twistAt(double t) const;
  // How base_link moved from t0 to t1 (t0 <= t1), in base_link at t0, without
  // the teleports in between: what perfect odometry would report.
  Pose2 motionBetween(double t0, double t1) const;

  const RobotPath& path() const { return path_; }
  const std::vector<KidnapEvent>& kidnaps() const { return kidnaps_; }

 private:
  struct Piece {
    double t0 = 0.0;        // start (s)
    double offset = 0.0;    // path time = t + offset
    Pose2 correction;       // K: truth = K * path
  };
  size_t pieceAt(double t) const;

  RobotPath path_;
  std::vector<KidnapEvent> kidnaps_;
  std::vector<Piece> pieces_;
};

}  // namespace tag_amcl
