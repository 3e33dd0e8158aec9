#pragma once
// The points a line extractor works on, with what it needs to know about
// each: where it is, from which side it was seen (a unit vector pointing from
// the free side into the obstacle: the beam direction for a laser point, the
// occupied side of a cell face for a map point) and the spacing of its
// neighbouring samples (which decides how large a gap splits a wall).

#include <vector>

#include "tag_amcl/filter/laser_scan.h"

namespace tag_amcl {

struct LinePointSet {
  std::vector<double> x, y;             // m
  std::vector<double> facing_x, facing_y;  // unit vector, free side -> obstacle
  std::vector<double> spacing;          // m, distance to the next sample across the surface (at normal incidence)

  size_t size() const { return x.size(); }
  void clear() {
    x.clear();
    y.clear();
    facing_x.clear();
    facing_y.clear();
    spacing.clear();
  }
  void add(double px, double py, double fx, double fy, double s) {
    x.push_back(px);
    y.push_back(py);
    facing_x.push_back(fx);
    facing_y.push_back(fy);
    spacing.push_back(s);
  }
};

struct ScanPointParams {
  double min_range = -1.0;  // m; <= 0 uses the scan's range_min
  double max_range = 10.0;  // m; far walls are too sparse and noisy for lines; <= 0 uses range_max
};

// The scan's valid returns as points in the base frame (laser mount applied;
// NaN, inf, out-of-range and range_max "no return" readings dropped), each
// facing along its beam, spacing r * |angle_increment|. Writes into `out`
// (cleared first) so a caller can reuse its storage.
void ScanToLinePoints(const LaserScan& scan, const ScanPointParams& params, LinePointSet* out);

}  // namespace tag_amcl
