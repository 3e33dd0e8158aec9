#pragma once
// A planar laser scan as the core sees it: ranges in metres, beam angles in the
// laser's own frame, and the laser's mount in the robot's base frame. The ROS
// shell folds 3D mounts (rotated, upside-down lasers) into `laser_in_base`
// and the sign of `angle_increment` before handing the scan over.

#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct LaserScan {
  double stamp = 0.0;            // s, time of the scan (the kidnap monitor's clock)
  std::vector<float> ranges;     // m; NaN/inf/out-of-range allowed, filtered later
  double angle_min = 0.0;        // rad, bearing of ranges[0]
  double angle_increment = 0.0;  // rad between consecutive beams (may be < 0)
  double range_min = 0.0;        // m, sensor limits from the message
  double range_max = 0.0;        // m
  Pose2 laser_in_base;           // mount of the laser in base_link
};

// The beams a sensor model scores: endpoints and bearings in the base frame.
struct SelectedBeams {
  std::vector<float> range;        // m
  std::vector<float> bearing;      // rad, in the base frame
  std::vector<float> end_x;        // beam endpoint in the base frame, m
  std::vector<float> end_y;
  std::vector<unsigned char> is_max_range;  // reading at range_max (no return)
  Pose2 laser_in_base;
  double range_max = 0.0;          // effective maximum range used for scoring
  size_t size() const { return range.size(); }
  void clear() {
    range.clear();
    bearing.clear();
    end_x.clear();
    end_y.clear();
    is_max_range.clear();
  }
};

struct BeamSelectionParams {
  int max_beams = 30;        // amcl: laser_max_beams
  double min_range = -1.0;   // amcl: laser_min_range; <= 0 uses the scan's range_min
  double max_range = -1.0;   // amcl: laser_max_range; <= 0 uses the scan's range_max
  bool keep_max_range = false;  // keep readings at range_max (the beam model scores them)
};

// Picks at most `max_beams` beams spread evenly over the *valid* ranges: NaN,
// inf and readings outside [min, max] are dropped first, so a scan with many
// invalid readings still yields max_beams usable beams. Readings at exactly
// range_max count as "no return" and are kept only with keep_max_range.
// Returns the number of valid readings before decimation.
int SelectBeams(const LaserScan& scan, const BeamSelectionParams& params, SelectedBeams* out);

}  // namespace tag_amcl
