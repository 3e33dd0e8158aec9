#pragma once
// The second paper's natural landmarks (Siemiątkowska §3, Fig. 5): where a
// vertical edge seen by the omnicamera meets a wall seen by the laser (a
// corner, a door frame). The edge gives a bearing from the camera, the laser
// line the depth: the point is the ray's intersection with the line.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/features/line_segment.h"
#include "tag_amcl/features/vertical_edge_detector.h"

namespace tag_amcl {

struct PointLandmark {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, in the lines' frame (base_link)
  // From the bearing's and the line's uncertainties (first-order).
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  int edge_index = -1;  // into the edges given
  int line_index = -1;  // into the lines given
  double confidence = 0.0;  // the edge's
};

struct PointLandmarkParams {
  double bearing_sigma = 0.3 * M_PI / 180.0;  // rad, 1 sigma of an edge azimuth
  // The ray may meet a line somewhat beyond its segment's ends: the edge of
  // a corner sits exactly at the end, where the laser's last point on the
  // wall is up to a beam spacing short of it. Allowed: the larger of
  // segment_margin and what segment_margin_angle (as seen from the camera)
  // covers along the wall at the ray's incidence.
  double segment_margin = 0.03;                     // m
  double segment_margin_angle = 1.5 * M_PI / 180.0;  // rad
  double min_incidence_cos = 0.2;  // rays grazing a wall give no point (cos of ray vs normal)
  double max_range = 8.0;          // m from the camera
  // With the scan's points given: a point the laser sees in front of the
  // intersection along the ray (within occlusion_angle as seen from the
  // camera, at least one beam spacing; closer by more than occlusion_margin
  // + occlusion_fraction * range; not on the wall hit) means the edge is on
  // something nearer that gave no line (a narrow pillar face): no point.
  // The relative part keeps the other wall of a concave corner, whose
  // points near the corner are a little closer when it is seen grazing.
  double occlusion_angle = 0.6 * M_PI / 180.0;  // rad
  double occlusion_margin = 0.05;               // m
  double occlusion_fraction = 0.1;
  double on_line_distance = 0.05;  // m, scan points this close to the hit wall are the wall
};

std::vector<std::string> ValidatePointLandmarkParams(const PointLandmarkParams& params,
                                                     const std::string& prefix = "points.");

// One point per edge whose bearing, cast from (camera_x, camera_y), meets a
// line segment: the nearest such meeting. Edges meeting no line give none.
// `scan_points` (optional, the points the lines came from, same frame)
// enables the occlusion check.
void IntersectEdgesWithLines(const std::vector<VerticalEdgeBearing>& edges, double camera_x, double camera_y,
                             const std::vector<LineSegment>& lines, const PointLandmarkParams& params,
                             std::vector<PointLandmark>* points, const LinePointSet* scan_points = nullptr);

}  // namespace tag_amcl
