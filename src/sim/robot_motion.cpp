#include "tag_amcl/sim/robot_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tag_amcl {

RobotMotion::RobotMotion(RobotPath path, std::vector<KidnapEvent> kidnaps)
    : path_(std::move(path)), kidnaps_(std::move(kidnaps)) {
  std::stable_sort(kidnaps_.begin(), kidnaps_.end(),
                   [](const KidnapEvent& a, const KidnapEvent& b) { return a.t < b.t; });
  pieces_.push_back(Piece{});
  pieces_.front().t0 = -1e300;
  for (size_t k = 0; k < kidnaps_.size(); ++k) {
    const KidnapEvent& e = kidnaps_[k];
    if (!std::isfinite(e.t) || (e.to_pose && !e.pose.isFinite()) ||
        (!e.to_pose && !std::isfinite(e.path_time))) {
      throw std::invalid_argument("events: kidnap " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && e.t == kidnaps_[k - 1].t) {
      throw std::invalid_argument("events: two kidnaps at t = " + std::to_string(e.t));
    }
    const Piece& prev = pieces_.back();
    Piece p;
    p.t0 = e.t;
    if (e.to_pose) {
      p.offset = prev.offset;
      p.correction = e.pose * path_.poseAt(e.t + p.offset).inverse();
    } else {
      p.offset = e.path_time - e.t;
      p.correction = prev.correction;
    }
    pieces_.push_back(p);
  }
}

size_t RobotMotion::pieceAt(double t) const {
  size_t k = 0;
  while (k + 1 < pieces_.size() && pieces_[k + 1].t0 <= t) ++k;
  return k;
}

Pose2 RobotMotion::truthAt(double t) const {
  const Piece& p = pieces_[pieceAt(t)];
  return p.correction * path_.poseAt(t + p.offset);
}

BodyTwist RobotMotion::twistAt(double t) const {
  // A rigid correction does not change the body-frame velocity.
  return path_.twistAt(t + pieces_[pieceAt(t)].offset);
}

Pose2 RobotMotion::motionBetween(double t0, double t1) const {
  Pose2 total;
  size_t k = pieceAt(t0);
  double a = t0;
  while (true) {
    const double piece_end = k + 1 < pieces_.size() ? pieces_[k + 1].t0 : 1e300;
    const double b = std::min(t1, piece_end);
    const double off = pieces_[k].offset;
    total = total * Between(path_.poseAt(a + off), path_.poseAt(b + off));
    if (b >= t1 || k + 1 >= pieces_.size()) break;
    ++k;
    a = b;
  }
  return total;
}

}  // namespace tag_amcl
