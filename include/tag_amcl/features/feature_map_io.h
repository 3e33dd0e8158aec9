#pragma once
// The feature map as a YAML file, so that a map built at start-up can be
// inspected, edited, or replaced by one recorded by driving:
//
//   format: tag_amcl_feature_map
//   version: 1
//   grid: {origin: [x, y, yaw], cell_size: 0.5, width: 80, height: 60, neighbourhood: 1}
//   lines:    # oriented normal form x cos(alpha) + y sin(alpha) = c, map frame
//     - {alpha: 1.5708, c: 2.0, start: [0.0, 2.0], end: [10.0, 2.0],
//        inliers: 200, var_alpha: 1e-6, var_c: 1e-5, cov_alpha_c: 0.0}
//   points:
//     - {x: 3.0, y: 2.0, kind: vertical_edge}   # corner | line_end | vertical_edge
//
// inliers and the variances are optional (0). The cells' contents are not
// stored: they follow from the features and the grid.

#include <stdexcept>
#include <string>

#include "tag_amcl/features/feature_map.h"

namespace tag_amcl {

// One line naming the file and the offending entry and field.
class FeatureMapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws FeatureMapError when the file cannot be written.
void SaveFeatureMap(const FeatureMap& map, const std::string& yaml_path);

// Throws FeatureMapError for a missing or unreadable file, invalid YAML, a
// missing or mistyped field, an unknown point kind, a line whose endpoints
// are not on its line (> 0.01 m off), or a bad grid.
FeatureMap LoadFeatureMap(const std::string& yaml_path);

}  // namespace tag_amcl
