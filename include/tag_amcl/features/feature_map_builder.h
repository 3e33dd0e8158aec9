#pragma once
// Builds the feature map (feature_map.h) of a known occupancy map at start-up:
// the walls by the same Hough + regression extractor the scans go through,
// run on the faces between occupied and free cells (what a laser hits), and
// the landmark points at the walls' corners and free ends, plus any vertical
// edges known from elsewhere (the simulated world's World::verticalEdges(),
// a surveyed list).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tag_amcl/features/feature_map.h"
#include "tag_amcl/features/hough_line_extractor.h"
#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

struct FeatureMapBuildParams {
  double cell_size = 0.5;  // m, of the feature grid (rounded to a whole number of map cells)
  int neighbourhood = 1;   // cells around a cell searched by association
  // Extractor settings for map faces; fields <= 0 marked "map" are derived
  // from the map's resolution r: rho_resolution = r, inlier_distance =
  // 0.75 r (a 45-degree wall is a staircase), split_gap_min = 2.5 r,
  // sigma_floor = r / sqrt(12) (the rasterisation's own noise).
  HoughLineExtractorParams lines = DefaultMapLineParams();
  // Corners: two segment ends closer than this, of lines at least
  // corner_min_angle apart, meet at the lines' intersection.
  double corner_join_distance = 0.25;  // m
  double corner_min_angle = 30.0 * M_PI / 180.0;  // rad
  bool line_end_points = true;  // a segment end that is no corner is a point too (a wall's end)
  double point_merge_distance = 0.08;  // m, given vertical edges this close to a point are the same point
  // Where a wall is taken to be within its boundary cell, as a fraction of
  // the cell from its centre towards the free neighbour: 0.5 is the face
  // (maps whose walls lie on cell boundaries, as the simulator ray-casts
  // them); 0 is the centre (maps rasterised from laser hits, as SLAM makes
  // them: a hit lies anywhere in its cell, on average at the centre; see
  // docs/features.md for the measured offset on the Intel and ACES maps).
  double face_offset = 0.5;

  static HoughLineExtractorParams DefaultMapLineParams() {
    HoughLineExtractorParams p;
    p.rho_resolution = -1.0;   // map
    p.inlier_distance = -1.0;  // map
    p.split_gap_min = -1.0;    // map
    p.sigma_floor = -1.0;      // map
    p.split_gap_samples = 1.5;
    p.min_votes = 6;
    p.min_points = 6;
    p.min_length = 0.3;
    p.max_lines = 100000;
    p.extend_ends = true;  // a face point stands for a whole cell face
    return p;
  }
};

std::vector<std::string> ValidateFeatureMapBuildParams(const FeatureMapBuildParams& params,
                                                       const std::string& prefix = "feature_map.");

// One point per face between an occupied cell and a free 4-neighbour, in the
// map frame, `face_offset` cells from the occupied cell's centre towards the
// free one (0.5: the face's midpoint), facing into the occupied cell;
// spacing = resolution.
void MapFacePoints(const OccupancyMap& map, LinePointSet* points, double face_offset = 0.5);

// Throws std::invalid_argument for bad parameters or an empty map.
FeatureMap BuildFeatureMap(const OccupancyMap& map, const FeatureMapBuildParams& params,
                           const std::vector<Eigen::Vector2d>& vertical_edges = {});

// The builder's steps after the points, for points of any source (the map's
// faces above, or scans accumulated by FeatureMapRecorder): lines by the
// extractor, with the "map" fields resolved for points `resolution` apart;
// corners, line ends and the given vertical edges as points; all on `grid`
// (its neighbourhood is params.neighbourhood). Throws
// std::invalid_argument for bad parameters or grid.
FeatureMap BuildFeatureMapFromPoints(const LinePointSet& points, double resolution, FeatureGrid grid,
                                     const FeatureMapBuildParams& params,
                                     const std::vector<Eigen::Vector2d>& vertical_edges = {});

}  // namespace tag_amcl
