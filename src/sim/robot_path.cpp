#include "tag_amcl/sim/robot_path.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tag_amcl {

Pose2 IntegrateTwist(const BodyTwist& v, double dt) {
  const double th = v.wz * dt;
  if (std::fabs(th) < 1e-9) {
    // Second-order term keeps the tiny-rotation case smooth.
    return {v.vx * dt - 0.5 * th * v.vy * dt, v.vy * dt + 0.5 * th * v.vx * dt, th};
  }
  const double s = std::sin(th), c = std::cos(th);
  return {(v.vx * s - v.vy * (1.0 - c)) / v.wz, (v.vx * (1.0 - c) + v.vy * s) / v.wz,
          NormalizeAngle(th)};
}

RobotPath RobotPath::FromWaypoints(const std::vector<Waypoint>& waypoints) {
  if (waypoints.empty()) throw std::invalid_argument("path: no waypoints");
  for (size_t k = 0; k < waypoints.size(); ++k) {
    if (!waypoints[k].pose.isFinite() || !std::isfinite(waypoints[k].t)) {
      throw std::invalid_argument("path.waypoints[" + std::to_string(k) + "] is not finite");
    }
    if (k > 0 && !(waypoints[k].t > waypoints[k - 1].t)) {
      throw std::invalid_argument("path.waypoints[" + std::to_string(k) + "].t (" +
                                  std::to_string(waypoints[k].t) + ") must be > the previous (" +
                                  std::to_string(waypoints[k - 1].t) + ")");
    }
  }
  RobotPath path;
  path.start_ = waypoints.front().pose;
  if (waypoints.front().t > 0.0) {
    Segment hold;
    hold.t0 = 0.0;
    hold.t1 = waypoints.front().t;
    hold.start = hold.end = waypoints.front().pose;
    path.segments_.push_back(hold);
  }
  for (size_t k = 1; k < waypoints.size(); ++k) {
    Segment s;
    s.t0 = waypoints[k - 1].t;
    s.t1 = waypoints[k].t;
    s.start = waypoints[k - 1].pose;
    s.end = waypoints[k].pose;
    s.dyaw = AngleDiff(s.end.yaw, s.start.yaw);
    path.segments_.push_back(s);
  }
  if (path.segments_.empty()) {
    Segment s;
    s.t0 = s.t1 = waypoints.front().t;
    s.start = s.end = waypoints.front().pose;
    path.segments_.push_back(s);
  }
  return path;
}

RobotPath RobotPath::FromVelocityCommands(const Pose2& start,
                                          const std::vector<VelocityCommand>& commands) {
  if (!start.isFinite()) throw std::invalid_argument("path.start is not finite");
  RobotPath path;
  path.start_ = start;
  double t = 0.0;
  Pose2 pose = start;
  for (size_t k = 0; k < commands.size(); ++k) {
    const VelocityCommand& c = commands[k];
    if (!(c.duration >= 0.0) || !std::isfinite(c.duration) || !std::isfinite(c.vx) ||
        !std::isfinite(c.vy) || !std::isfinite(c.wz)) {
      throw std::invalid_argument("path.commands[" + std::to_string(k) +
                                  "] needs a duration >= 0 and finite velocities");
    }
    if (c.duration == 0.0) continue;
    Segment s;
    s.t0 = t;
    s.t1 = t + c.duration;
    s.linear = false;
    s.start = pose;
    s.twist = {c.vx, c.vy, c.wz};
    pose = pose * IntegrateTwist(s.twist, c.duration);
    s.end = pose;
    path.segments_.push_back(s);
    t = s.t1;
  }
  if (path.segments_.empty()) {
    Segment s;
    s.start = s.end = start;
    path.segments_.push_back(s);
  }
  return path;
}

namespace {
template <typename Segments>
size_t FindSegment(const Segments& segments, double t) {
  // Last segment whose start is <= t.
  size_t lo = 0, hi = segments.size();
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (segments[mid].t0 <= t) lo = mid; else hi = mid;
  }
  return lo;
}
}  // namespace

Pose2 RobotPath::poseAt(double t) const {
  if (segments_.empty()) return start_;
  if (t <= segments_.front().t0) return segments_.front().start;
  if (t >= segments_.back().t1) return segments_.back().end;
  const Segment& s = segments_[FindSegment(segments_, t)];
  const double dt = t - s.t0;
  if (!s.linear) return s.start * IntegrateTwist(s.twist, dt);
  const double span = s.t1 - s.t0;
  const double f = span > 0.0 ? dt / span : 1.0;
  return {s.start.x + f * (s.end.x - s.start.x), s.start.y + f * (s.end.y - s.start.y),
          NormalizeAngle(s.start.yaw + f * s.dyaw)};
}

BodyTwist RobotPath::twistAt(double t) const {
  if (segments_.empty() || t < segments_.front().t0 || t >= segments_.back().t1) return {};
  const Segment& s = segments_[FindSegment(segments_, t)];
  if (!s.linear) return s.twist;
  const double span = s.t1 - s.t0;
  if (!(span > 0.0)) return {};
  const double vx = (s.end.x - s.start.x) / span, vy = (s.end.y - s.start.y) / span;
  const double yaw = poseAt(t).yaw;
  const double c = std::cos(yaw), sn = std::sin(yaw);
  return {c * vx + sn * vy, -sn * vx + c * vy, s.dyaw / span};
}

}  // namespace tag_amcl
