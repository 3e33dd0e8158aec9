#pragma once
// Scenes for the feature tests: walls as exact segments (any orientation),
// an S300-like laser that ray-casts them analytically, and the walls' true
// lines as seen from a pose, so that extracted lines can be compared with
// the truth without a grid in between.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/features/line_segment.h"
#include "tag_amcl/filter/laser_scan.h"
#include "testing/scan_simulator.h"

namespace tag_amcl {
namespace testing {

struct Wall {
  Eigen::Vector2d a, b;  // m, world frame
};

// SICK S300 (first paper, Table 1): 270 deg in 0.5 deg steps, 541 beams,
// mounted 0.12 m ahead of base_link, 1 cm range noise.
struct S300 {
  double angle_min = -0.75 * M_PI;
  double angle_increment = M_PI / 360.0;
  int beams = 541;
  double range_min = 0.05;
  double range_max = 30.0;
  double range_sigma = 0.01;
  Pose2 laser_in_base{0.12, 0.0, 0.0};
};

// Distance along the ray (origin o, unit direction d) to segment w; inf if missed.
inline double RayHit(const Eigen::Vector2d& o, const Eigen::Vector2d& d, const Wall& w) {
  const Eigen::Vector2d e = w.b - w.a;
  const double den = d.x() * e.y() - d.y() * e.x();
  if (std::fabs(den) < 1e-12) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d q = w.a - o;
  const double t = (q.x() * e.y() - q.y() * e.x()) / den;
  const double s = (q.x() * d.y() - q.y() * d.x()) / den;
  if (t <= 0.0 || s < 0.0 || s > 1.0) return std::numeric_limits<double>::infinity();
  return t;
}

// The scan of `walls` with base_link at `base_in_world`; rng == nullptr: exact.
inline LaserScan ScanWalls(const std::vector<Wall>& walls, const Pose2& base_in_world, const S300& s,
                           Rng* rng) {
  LaserScan scan = EmptyScanOf(s);
  const Pose2 laser = base_in_world * s.laser_in_base;
  const Eigen::Vector2d o(laser.x, laser.y);
  for (int k = 0; k < s.beams; ++k) {
    const double a = laser.yaw + s.angle_min + k * s.angle_increment;
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    double r = std::numeric_limits<double>::infinity();
    for (const Wall& w : walls) r = std::min(r, RayHit(o, d, w));
    if (r > s.range_max) {
      scan.ranges.push_back(std::numeric_limits<float>::infinity());
      continue;
    }
    if (rng) r += rng->gaussian(s.range_sigma);
    scan.ranges.push_back(static_cast<float>(r));
  }
  return scan;
}

// The wall's oriented line (normal away from `viewer`) in the frame of `frame_in_world`.
inline LineSegment TrueLine(const Wall& w, const Pose2& frame_in_world) {
  const Pose2 inv = frame_in_world.inverse();
  Eigen::Vector2d a, b;
  inv.transformPoint(w.a.x(), w.a.y(), &a.x(), &a.y());
  inv.transformPoint(w.b.x(), w.b.y(), &b.x(), &b.y());
  const Eigen::Vector2d d = (b - a).normalized();
  Eigen::Vector2d n(d.y(), -d.x());
  if (n.dot(a) < 0.0) n = -n;  // the frame's origin on the free side
  LineSegment l;
  l.alpha = std::atan2(n.y(), n.x());
  l.c = n.dot(a);
  l.start = a;
  l.end = b;
  return l;
}

inline double Deg(double rad) { return rad * 180.0 / M_PI; }

// A 9 m x 6 m room turned by 17 degrees, with a 2.5 m wall stub at 60 degrees to it.
inline std::vector<Wall> TiltedRoom() {
  const Pose2 room(1.0, -2.0, 17.0 * M_PI / 180.0);
  auto at = [&](double x, double y) {
    Eigen::Vector2d p;
    room.transformPoint(x, y, &p.x(), &p.y());
    return p;
  };
  return {{at(0, 0), at(9, 0)}, {at(9, 0), at(9, 6)}, {at(9, 6), at(0, 6)}, {at(0, 6), at(0, 0)},
          {at(6.5, 6), at(6.5 + 2.5 * std::cos(-M_PI / 3), 6 + 2.5 * std::sin(-M_PI / 3))}};
}

}  // namespace testing
}  // namespace tag_amcl
