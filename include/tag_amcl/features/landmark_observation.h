#pragma once
// What one (laser scan, omnicamera image) pair yields, in base_link: the
// paper's feature set {(alpha_1, c_1) ... (alpha_n, c_n), (x_1, y_1) ...
// (x_k, y_k)} (Siemiątkowska §3), with each feature's covariance.

#include <vector>

#include "tag_amcl/features/line_segment.h"
#include "tag_amcl/features/point_landmark.h"
#include "tag_amcl/features/vertical_edge_detector.h"

namespace tag_amcl {

struct LandmarkObservation {
  std::vector<LineSegment> lines;           // walls, base_link
  std::vector<VerticalEdgeBearing> edges;   // omnicamera bearings, base_link axes (empty without an image)
  std::vector<PointLandmark> points;        // edges met with walls, base_link

  void clear() {
    lines.clear();
    edges.clear();
    points.clear();
  }
};

}  // namespace tag_amcl
