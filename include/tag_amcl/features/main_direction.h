#pragma once
// Heading from the walls' main directions (Siemiątkowska §4, Fig. 7-8): the
// offset (rad) to add to the estimate's yaw, valid only with enough wall
// length and a clear correlation peak, searched within +-max_offset. The map
// must outlive the estimator; estimate() keeps scratch storage (one per thread).
//
// A histogram of the orientations of the scan's lines, put into the map frame
// with the current heading estimate, is cross-correlated with the histogram
// of the map's lines around the estimated position; the shift of the
// correlation's maximum is the error of the heading estimate. The filter can
// then draw the particles' yaw around the corrected heading with a small
// spread (the paper: odometry heading errors > 20 deg cut to <= 3 deg).
//
// Orientations are folded modulo `period`, pi/2 by default rather than pi:
// indoors most walls meet at right angles, so folding by pi/2 stacks the
// perpendicular walls onto the parallel ones and doubles the evidence in a
// corridor's view, where the end wall or a door recess alone fixes little.
// The price, an ambiguity of 90 deg instead of 180, costs nothing because
// the offset is searched only within +-max_offset, which must stay below
// half a period (45 deg): 30 deg by default, against heading errors of a few
// degrees between updates (the paper's worst, > 20 deg, still fits). Buildings with walls at other angles (45 deg
// wings) keep them: 45 mod 90 is still 45. Set period = pi to keep
// perpendicular walls apart.
//
// Each line adds a Gaussian bump (smoothing_sigma) weighted by its length,
// so the histograms are smooth at any bin size and the peak is refined to a
// fraction of a bin by a parabola through the three best shifts.

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/features/feature_map.h"
#include "tag_amcl/features/line_segment.h"

namespace tag_amcl {

struct MainDirectionParams {
  double period = M_PI / 2;                     // rad, orientations folded modulo this
  double bin_size = 0.25 * M_PI / 180.0;        // rad
  double smoothing_sigma = 1.0 * M_PI / 180.0;  // rad, each line's bump
  double max_offset = 30.0 * M_PI / 180.0;      // rad, searched heading error, < period / 2
  double map_radius = 10.0;   // m, map lines within this of the position form the map's histogram
  double min_line_length = 0.5;  // m, shorter lines (scan or map) are not counted
  // Valid only with a normalised correlation peak >= this and at least this
  // much wall length in the scan.
  double min_confidence = 0.6;
  double min_scan_length = 2.0;  // m
};

std::vector<std::string> ValidateMainDirectionParams(const MainDirectionParams& params,
                                                     const std::string& prefix = "main_direction.");

struct HeadingCorrection {
  bool valid = false;
  double offset = 0.0;      // rad: the heading is estimate.yaw + offset
  double confidence = 0.0;  // normalised cross-correlation at the peak, [0, 1]
  double scan_length = 0.0; // m of scan lines in the histogram
  // Ambiguity of the peak: the highest other local maximum of the
  // correlation within the search window, at least 4 smoothing sigmas from
  // the best, as a fraction of the best (0: none). Near 1 the scan fits the
  // map as well turned by that other shift (clutter lines, walls not at
  // right angles).
  double second_peak = 0.0;
  // How clear the map's main direction is near the position: the fraction
  // of the map histogram's mass within +-3 smoothing sigmas of its peak
  // (1: every map line near the estimate at one orientation mod period).
  double map_clarity = 0.0;
  double map_length = 0.0;  // m of map lines in the map's histogram
};

class MainDirectionEstimator {
 public:
  // `map` must outlive the object. Throws std::invalid_argument on bad parameters.
  MainDirectionEstimator(const MainDirectionParams& params, const FeatureMap& map);

  // `lines` in base_link; `base_in_map` the heading (and position) estimate.
  HeadingCorrection estimate(const std::vector<LineSegment>& lines, const Pose2& base_in_map);

  // Histogram of line orientations (normals) turned by `rotation`, folded by
  // the period, weighted by length. Exposed for tests and plots.
  void histogram(const std::vector<LineSegment>& lines, double rotation, std::vector<double>* out) const;
  int bins() const { return n_bins_; }

 private:
  void addBump(double angle, double weight, std::vector<double>* h) const;

  const MainDirectionParams params_;
  const FeatureMap& map_;
  int n_bins_ = 0;
  std::vector<double> scan_hist_, map_hist_, correlation_;
  std::vector<int> scan_nonzero_;  // bins of scan_hist_ that are not 0
  std::vector<LineSegment> near_;
};

}  // namespace tag_amcl
