#include "tag_amcl/tags/rigid_alignment_2d.h"

#include <cmath>

namespace tag_amcl {

bool AlignPoints2D(const std::vector<Eigen::Vector2d>& points_in_base,
                   const std::vector<Eigen::Vector2d>& points_in_map,
                   const std::vector<double>& weights, Pose2* base_in_map) {
  const size_t n = points_in_base.size();
  if (n < 2 || points_in_map.size() != n || weights.size() != n) return false;
  double total = 0.0;
  Eigen::Vector2d base_centroid = Eigen::Vector2d::Zero(), map_centroid = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < n; ++i) {
    if (!(weights[i] > 0.0)) return false;
    total += weights[i];
    base_centroid += weights[i] * points_in_base[i];
    map_centroid += weights[i] * points_in_map[i];
  }
  base_centroid /= total;
  map_centroid /= total;
  double cross = 0.0, dot = 0.0, spread = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p = points_in_base[i] - base_centroid;
    const Eigen::Vector2d m = points_in_map[i] - map_centroid;
    cross += weights[i] * (p.x() * m.y() - p.y() * m.x());
    dot += weights[i] * p.dot(m);
    spread += weights[i] * (p.squaredNorm() + m.squaredNorm());
  }
  if (!(spread > 1e-18) || !(std::hypot(cross, dot) > 1e-12 * spread)) return false;
  const double theta = std::atan2(cross, dot);
  const double c = std::cos(theta), s = std::sin(theta);
  base_in_map->x = map_centroid.x() - (c * base_centroid.x() - s * base_centroid.y());
  base_in_map->y = map_centroid.y() - (s * base_centroid.x() + c * base_centroid.y());
  base_in_map->yaw = NormalizeAngle(theta);
  return true;
}

double AlignmentResidual(const Pose2& base_in_map, const Eigen::Vector2d& point_in_base,
                         const Eigen::Vector2d& point_in_map) {
  double x, y;
  base_in_map.transformPoint(point_in_base.x(), point_in_base.y(), &x, &y);
  return std::hypot(x - point_in_map.x(), y - point_in_map.y());
}

}  // namespace tag_amcl
