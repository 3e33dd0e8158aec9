#pragma once
// Records a feature map (feature_map.h) by driving: fed at each filter update
// the robot's pose in the map (the localizer's estimate while it tracks:
// the caller decides when it is trusted) and what the landmark extraction
// measured in base_link (the scan's points, the point landmarks), it
//   - accumulates the scan points in the map frame, averaged per small cell
//     and face (one point per cell and side of a wall: memory stays bounded
//     by the area seen, not the time driven, and the average lowers the
//     range noise);
//   - clusters the point landmarks (a landmark joins the nearest cluster
//     within landmark_merge_distance; position = the cluster's mean);
// and build() runs the builder's own steps (BuildFeatureMapFromPoints:
// Hough + regression lines, corners, line ends) on the accumulated points,
// with the clusters seen at least landmark_min_observations times as
// MapPointKind::kVerticalEdge points. The map is as good as the poses it is
// given: a pose offset by d moves every recorded feature by d.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/features/feature_map.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/features/point_landmark.h"

namespace tag_amcl {

struct FeatureMapRecorderParams {
  // m, side of the cells the scan points are averaged in; also the
  // "resolution" the builder's map-derived line fields follow (as a map's
  // cell size does for BuildFeatureMap).
  double point_cell = 0.05;
  // m, a landmark this close to a cluster's mean is that landmark; below the
  // spacing of distinct edges (a door's frame and leaf: 0.1 m on the corridor).
  double landmark_merge_distance = 0.05;
  int landmark_min_observations = 5;      // fewer sightings: a spurious edge, dropped
};

// One message per bad field, e.g. "recorder.point_cell (0) must be > 0".
std::vector<std::string> ValidateFeatureMapRecorderParams(const FeatureMapRecorderParams& params,
                                                          const std::string& prefix = "recorder.");

class FeatureMapRecorder {
 public:
  // Throws std::invalid_argument with every validation message.
  explicit FeatureMapRecorder(const FeatureMapRecorderParams& params);

  // One update: `points_in_base` (ScanToLinePoints of the scan, or a line's
  // inliers) and `landmarks_in_base` (LandmarkObservation::points), placed
  // in the map by `base_in_map`.
  void add(const Pose2& base_in_map, const LinePointSet& points_in_base,
           const std::vector<PointLandmark>& landmarks_in_base);

  // The feature map of what was recorded, on a grid of params.cell_size
  // covering it (origin on a multiple of the cell size, yaw 0). Throws
  // std::invalid_argument for bad parameters or when no scan point was
  // recorded.
  FeatureMap build(const FeatureMapBuildParams& params) const;

  const FeatureMapRecorderParams& params() const { return params_; }
  int updates() const { return updates_; }
  size_t surfacePoints() const;  // averaged points (cells x faces)
  int landmarkObservations() const { return landmark_observations_; }
  size_t landmarkClusters() const { return clusters_.size(); }
  // Clusters seen at least landmark_min_observations times: their means, map frame.
  std::vector<Eigen::Vector2d> landmarks() const;

 private:
  // Sums of the points of one side of a wall within a cell.
  struct Face {
    double x = 0.0, y = 0.0, facing_x = 0.0, facing_y = 0.0;
    int n = 0;
  };
  // Both sides of a thin wall can fall in one cell: a point joins the face
  // whose mean facing it agrees with, so the two are never averaged.
  struct Cell {
    Face faces[2];
  };
  struct Cluster {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    Eigen::Vector2d mean() const { return sum / n; }
  };

  const FeatureMapRecorderParams params_;
  std::map<std::pair<int, int>, Cell> cells_;  // ordered: build() is deterministic
  std::vector<Cluster> clusters_;
  int updates_ = 0;
  int landmark_observations_ = 0;
};

}  // namespace tag_amcl
