#include "tag_amcl/features/feature_map_recorder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {

std::vector<std::string> ValidateFeatureMapRecorderParams(const FeatureMapRecorderParams& p,
                                                          const std::string& prefix) {
  std::vector<std::string> errors;
  if (!(p.point_cell > 0.0 && p.point_cell <= 0.5)) {
    errors.push_back(prefix + "point_cell (" + FormatNumber(p.point_cell) + ") must be in (0, 0.5] m");
  }
  if (!(p.landmark_merge_distance > 0.0)) {
    errors.push_back(prefix + "landmark_merge_distance (" + FormatNumber(p.landmark_merge_distance) +
                     ") must be > 0");
  }
  if (p.landmark_min_observations < 1) {
    errors.push_back(prefix + "landmark_min_observations (" + FormatNumber(p.landmark_min_observations) +
                     ") must be >= 1");
  }
  return errors;
}

FeatureMapRecorder::FeatureMapRecorder(const FeatureMapRecorderParams& params) : params_(params) {
  const std::vector<std::string> errors = ValidateFeatureMapRecorderParams(params);
  ThrowIfInvalid("", errors);
}

void FeatureMapRecorder::add(const Pose2& base_in_map, const LinePointSet& points_in_base,
                             const std::vector<PointLandmark>& landmarks_in_base) {
  ++updates_;
  const double co = std::cos(base_in_map.yaw), so = std::sin(base_in_map.yaw);
  const double inv_cell = 1.0 / params_.point_cell;
  for (size_t k = 0; k < points_in_base.size(); ++k) {
    double x, y;
    base_in_map.transformPoint(points_in_base.x[k], points_in_base.y[k], &x, &y);
    const double fx = co * points_in_base.facing_x[k] - so * points_in_base.facing_y[k];
    const double fy = so * points_in_base.facing_x[k] + co * points_in_base.facing_y[k];
    Cell& cell = cells_[{static_cast<int>(std::floor(x * inv_cell)), static_cast<int>(std::floor(y * inv_cell))}];
    Face* face = &cell.faces[0];
    if (face->n > 0 && face->facing_x * fx + face->facing_y * fy < 0.0) face = &cell.faces[1];
    face->x += x;
    face->y += y;
    face->facing_x += fx;
    face->facing_y += fy;
    ++face->n;
  }
  for (const PointLandmark& l : landmarks_in_base) {
    Eigen::Vector2d p;
    base_in_map.transformPoint(l.position.x(), l.position.y(), &p.x(), &p.y());
    ++landmark_observations_;
    Cluster* best = nullptr;
    double best_d = params_.landmark_merge_distance;
    for (Cluster& c : clusters_) {
      const double d = (c.mean() - p).norm();
      if (d <= best_d) {
        best_d = d;
        best = &c;
      }
    }
    if (!best) {
      clusters_.emplace_back();
      best = &clusters_.back();
    }
    best->sum += p;
    ++best->n;
  }
}

size_t FeatureMapRecorder::surfacePoints() const {
  size_t n = 0;
  for (const auto& [key, cell] : cells_) n += (cell.faces[0].n > 0) + (cell.faces[1].n > 0);
  return n;
}

std::vector<Eigen::Vector2d> FeatureMapRecorder::landmarks() const {
  std::vector<Eigen::Vector2d> out;
  for (const Cluster& c : clusters_) {
    if (c.n >= params_.landmark_min_observations) out.push_back(c.mean());
  }
  return out;
}

FeatureMap FeatureMapRecorder::build(const FeatureMapBuildParams& params) const {
  if (cells_.empty()) {
    throw std::invalid_argument("feature map recorder: nothing recorded (no scan points in " +
                                std::to_string(updates_) + " updates): cannot build a feature map");
  }
  // Each face's mean point, facing its mean direction; one per cell along a wall.
  LinePointSet surface;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const auto& [key, cell] : cells_) {
    for (const Face& f : cell.faces) {
      if (f.n == 0) continue;
      const double norm = std::hypot(f.facing_x, f.facing_y);
      if (!(norm > 0.0)) continue;  // seen from opposite sides in equal measure: no facing
      const double x = f.x / f.n, y = f.y / f.n;
      surface.add(x, y, f.facing_x / norm, f.facing_y / norm, params_.point_cell);
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  }
  const std::vector<Eigen::Vector2d> edges = landmarks();
  for (const Eigen::Vector2d& e : edges) {
    x0 = std::min(x0, e.x());
    y0 = std::min(y0, e.y());
    x1 = std::max(x1, e.x());
    y1 = std::max(y1, e.y());
  }
  // Covers what was recorded with a cell to spare; origin on a multiple of
  // the cell size, so records of the same place share their grid.
  FeatureGrid grid;
  const double cell = params.cell_size > 0.0 ? params.cell_size : 0.5;  // a bad one is refused below
  grid.cell_size = cell;
  grid.origin = Pose2(cell * (std::floor(x0 / cell) - 1.0), cell * (std::floor(y0 / cell) - 1.0), 0.0);
  grid.width = static_cast<int>(std::ceil((x1 - grid.origin.x) / cell)) + 1;
  grid.height = static_cast<int>(std::ceil((y1 - grid.origin.y) / cell)) + 1;
  return BuildFeatureMapFromPoints(surface, params_.point_cell, grid, params, edges);
}

}  // namespace tag_amcl
