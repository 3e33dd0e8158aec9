#pragma once
// Angle helpers. All angles in radians.

#include <cmath>

namespace tag_amcl {

// Wraps an angle into [-pi, pi).
inline double NormalizeAngle(double a) {
  if (a >= -M_PI && a < M_PI) return a;
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0.0) a += 2.0 * M_PI;
  // fmod of a value just below 0 plus 2π can round up to 2π itself.
  if (a >= 2.0 * M_PI) a = 0.0;
  return a - M_PI;
}

// Smallest signed difference a - b, in [-pi, pi).
inline double AngleDiff(double a, double b) { return NormalizeAngle(a - b); }

}  // namespace tag_amcl
