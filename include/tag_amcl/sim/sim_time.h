#pragma once
// Simulated time: integer nanoseconds since the ROS epoch, so that sensor
// stamps are exact (k / rate is rounded once, never accumulated) and the order
// of samples never depends on floating-point ties.

#include <cmath>
#include <cstdint>

namespace tag_amcl {

using SimTime = int64_t;  // ns

inline SimTime SecondsToSimTime(double seconds) {
  return static_cast<SimTime>(std::llround(seconds * 1e9));
}

inline double SimTimeToSeconds(SimTime t) { return static_cast<double>(t) * 1e-9; }

}  // namespace tag_amcl
