#pragma once
// Walls as line segments from a set of points (a laser scan, or the faces of
// a map's occupied cells): the second paper's "Hough transform and
// regression method" (Siemiątkowska §3, eq. 2). The segments are oriented
// (line_segment.h), in the points' frame, strongest first, each with the
// covariance of its (alpha, c). Keeps scratch storage between calls: one
// extractor per thread.
//
// 1. Every point votes in an (theta, rho) accumulator for the lines through
//    it whose normal it faces (oriented lines, see line_segment.h: a point
//    seen along direction f votes only for normals with f . n > 0), so the
//    two faces of a thin wall are two lines, never one.
// 2. The strongest cell gives a candidate line; the points near it are
//    refitted by orthogonal regression (line_fit.h) twice, each time taking
//    the points within inlier_distance of the fit.
// 3. The inliers, sorted along the line, are split where the gap is larger
//    than the sampling explains (collinear walls across a doorway are two
//    segments); each piece long and dense enough is refitted and kept.
// 4. The inliers' votes are taken back out of the accumulator, and the next
//    strongest cell is examined, until no cell has min_votes.
//
// Written here rather than taken from PCL (not a dependency of the project):
// the Hough part is a few dozen lines, and the regression gives the
// parameters' covariance that the weighting (eq. 3) needs.

#include <cmath>
#include <string>
#include <vector>

#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/features/line_segment.h"

namespace tag_amcl {

struct HoughLineExtractorParams {
  double angle_resolution = M_PI / 180.0;  // rad, accumulator step of theta (over 2 pi)
  double rho_resolution = 0.05;            // m, accumulator step of rho
  int min_votes = 8;            // a Hough cell with fewer votes ends the search
  double inlier_distance = 0.04;  // m, |perpendicular distance| of an inlier to the fitted line
  double min_facing_cos = 0.05;   // an inlier faces the line: facing . normal > this (not grazing)
  int min_points = 8;             // inliers of a kept segment
  double min_length = 0.3;        // m, length of a kept segment
  // A segment is split where consecutive inliers are further apart than
  // max(split_gap_min, split_gap_samples * spacing / cos(incidence)): the
  // samples' own spacing grows with range and with the grazing angle.
  double split_gap_min = 0.15;    // m
  double split_gap_samples = 4.0;
  double sigma_floor = 0.005;     // m, lower bound of the point noise in the covariance
  // Move each end outwards by half its sample's spacing (at the incidence):
  // a sample then stands for the surface up to halfway to its neighbours.
  // Exact for a map's cell faces (the builder sets it); for a laser the
  // true end lies anywhere within the next beam's spacing, so scans keep
  // the last point.
  bool extend_ends = false;
  int max_lines = 40;             // segments per call
};

std::vector<std::string> ValidateHoughLineExtractorParams(const HoughLineExtractorParams& params,
                                                          const std::string& prefix = "lines.");

class HoughLineExtractor {
 public:
  // Throws std::invalid_argument with the validation messages.
  explicit HoughLineExtractor(const HoughLineExtractorParams& params);

  // Segments found in `points`, strongest first, in the points' frame.
  // `inliers` (optional) receives each segment's point indices. Scratch
  // storage is kept between calls: after the first call of a given size,
  // extract allocates only for the output.
  void extract(const LinePointSet& points, std::vector<LineSegment>* lines,
               std::vector<std::vector<int>>* inliers = nullptr);

  const HoughLineExtractorParams& params() const { return params_; }

 private:
  void vote(int point, int sign);
  void suppress(size_t cell);  // never a peak again
  // Points near the line (nx, ny, c) within `distance`, facing it.
  void gather(double nx, double ny, double c, double distance, std::vector<int>* out) const;

  const HoughLineExtractorParams params_;
  int n_theta_ = 0;
  double half_facing_ = 0.0;  // rad, acos(min_facing_cos)
  std::vector<double> cos_, sin_;
  std::vector<int> bins_;  // scratch of vote(): rho bin per theta of a run
  // Per call.
  const LinePointSet* points_ = nullptr;
  double origin_x_ = 0.0, origin_y_ = 0.0, rho_min_ = 0.0;
  int n_rho_ = 0;
  std::vector<int> accumulator_;  // n_theta_ x n_rho_
  std::vector<int> strong_;       // cells with min_votes after the vote, ascending
  std::vector<size_t> suppressed_;
  std::vector<unsigned char> active_;
  std::vector<int> facing_k0_, facing_k1_;  // per point: the theta range it votes in (INT_MIN: not yet)
  std::vector<int> candidates_, refined_, segment_;
  std::vector<std::pair<double, int>> along_;
};

}  // namespace tag_amcl
