#pragma once
// Angle helpers. All angles in radians.

#include <cmath>
#include <string>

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

// An angle as a configuration file writes it: radians ("1.5708") or degrees
// with the suffix "deg" ("90deg", "-45.5 deg"), the whole text being the
// number (spaces before and after it aside); degrees become
// degrees * M_PI / 180.0. False, *radians untouched, for anything else.
// "inf" and "nan" are read as numbers: each caller refuses a non-finite
// angle in its own words.
bool ParseAngle(const std::string& text, double* radians);

// The same for degrees only: false unless `text` ends with "deg".
bool ParseDegrees(const std::string& text, double* radians);

}  // namespace tag_amcl
