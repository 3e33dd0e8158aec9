#include "tag_amcl/features/feature_map_builder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {
namespace {

// The extractor's settings with the map-derived fields filled in.
HoughLineExtractorParams ResolveLineParams(const HoughLineExtractorParams& p, double resolution) {
  HoughLineExtractorParams out = p;
  if (out.rho_resolution <= 0.0) out.rho_resolution = resolution;
  if (out.inlier_distance <= 0.0) out.inlier_distance = 0.75 * resolution;
  if (out.split_gap_min <= 0.0) out.split_gap_min = 2.5 * resolution;
  if (out.sigma_floor < 0.0) out.sigma_floor = resolution / std::sqrt(12.0);
  return out;
}

// Intersection of two lines in normal form; false when nearly parallel.
bool Intersect(const LineSegment& a, const LineSegment& b, Eigen::Vector2d* p) {
  const double det = std::cos(a.alpha) * std::sin(b.alpha) - std::sin(a.alpha) * std::cos(b.alpha);
  if (std::fabs(det) < 1e-6) return false;
  p->x() = (a.c * std::sin(b.alpha) - b.c * std::sin(a.alpha)) / det;
  p->y() = (b.c * std::cos(a.alpha) - a.c * std::cos(b.alpha)) / det;
  return true;
}

}  // namespace

std::vector<std::string> ValidateFeatureMapBuildParams(const FeatureMapBuildParams& p, const std::string& prefix) {
  std::vector<std::string> errors;
  if (!(p.cell_size > 0.0)) errors.push_back(prefix + "cell_size (" + FormatNumber(p.cell_size) + ") must be > 0");
  if (p.neighbourhood < 0 || p.neighbourhood > 5) {
    errors.push_back(prefix + "neighbourhood (" + FormatNumber(p.neighbourhood) + ") must be in [0, 5]");
  }
  if (!(p.corner_join_distance >= 0.0)) {
    errors.push_back(prefix + "corner_join_distance (" + FormatNumber(p.corner_join_distance) + ") must be >= 0");
  }
  if (!(p.corner_min_angle > 0.0 && p.corner_min_angle <= M_PI / 2)) {
    errors.push_back(prefix + "corner_min_angle (" + FormatNumber(p.corner_min_angle) + ") must be in (0, pi/2]");
  }
  if (!(p.face_offset >= 0.0 && p.face_offset <= 0.5)) {
    errors.push_back(prefix + "face_offset (" + FormatNumber(p.face_offset) + ") must be in [0, 0.5]");
  }
  if (!(p.point_merge_distance >= 0.0)) {
    errors.push_back(prefix + "point_merge_distance (" + FormatNumber(p.point_merge_distance) + ") must be >= 0");
  }
  // The map-derived fields are checked once resolved, with a stand-in resolution.
  for (const std::string& e : ValidateHoughLineExtractorParams(ResolveLineParams(p.lines, 0.05), prefix + "lines.")) {
    errors.push_back(e);
  }
  return errors;
}

void MapFacePoints(const OccupancyMap& map, LinePointSet* points, double face_offset) {
  points->clear();
  const double res = map.resolution();
  const Pose2& o = map.origin();
  const double co = std::cos(o.yaw), so = std::sin(o.yaw);
  static const int kDi[4] = {1, -1, 0, 0}, kDj[4] = {0, 0, 1, -1};
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (!map.isOccupied(i, j)) continue;
      double cx, cy;
      map.cellCenter(i, j, &cx, &cy);
      for (int k = 0; k < 4; ++k) {
        const int ni = i + kDi[k], nj = j + kDj[k];
        if (!map.inBounds(ni, nj) || !map.isFree(ni, nj)) continue;
        // Grid direction towards the free neighbour, in the map frame.
        const double gx = kDi[k], gy = kDj[k];
        const double fx = co * gx - so * gy, fy = so * gx + co * gy;
        points->add(cx + face_offset * res * fx, cy + face_offset * res * fy, -fx, -fy, res);
      }
    }
  }
}

FeatureMap BuildFeatureMap(const OccupancyMap& map, const FeatureMapBuildParams& params,
                           const std::vector<Eigen::Vector2d>& vertical_edges) {
  std::vector<std::string> errors = ValidateFeatureMapBuildParams(params);
  if (map.empty()) errors.push_back("feature_map: the occupancy map is empty");
  ThrowIfInvalid("", errors);
  const double res = map.resolution();
  LinePointSet faces;
  MapFacePoints(map, &faces, params.face_offset);
  // The feature grid: the occupancy map's origin, whole map cells per cell.
  FeatureGrid grid;
  grid.origin = map.origin();
  const int block = std::max(1, static_cast<int>(std::lround(params.cell_size / res)));
  grid.cell_size = block * res;
  grid.width = (map.width() + block - 1) / block;
  grid.height = (map.height() + block - 1) / block;
  return BuildFeatureMapFromPoints(faces, res, grid, params, vertical_edges);
}

FeatureMap BuildFeatureMapFromPoints(const LinePointSet& surface, double resolution, FeatureGrid grid,
                                     const FeatureMapBuildParams& params,
                                     const std::vector<Eigen::Vector2d>& vertical_edges) {
  std::vector<std::string> errors = ValidateFeatureMapBuildParams(params);
  if (!(resolution > 0.0)) errors.push_back("feature_map: resolution (" + FormatNumber(resolution) + ") must be > 0");
  ThrowIfInvalid("", errors);
  HoughLineExtractor extractor(ResolveLineParams(params.lines, resolution));
  std::vector<LineSegment> lines;
  extractor.extract(surface, &lines);

  // Corners where two segment ends meet; the other ends are wall ends.
  std::vector<MapPoint> points;
  const size_t n_ends = 2 * lines.size();
  std::vector<unsigned char> end_used(n_ends, 0);
  auto end_of = [&](size_t e) -> const Eigen::Vector2d& { return e % 2 ? lines[e / 2].end : lines[e / 2].start; };
  const double min_sin = std::sin(params.corner_min_angle);
  for (size_t a = 0; a < n_ends; ++a) {
    for (size_t b = a + 1; b < n_ends; ++b) {
      if (a / 2 == b / 2) continue;
      if ((end_of(a) - end_of(b)).norm() > params.corner_join_distance) continue;
      const LineSegment& la = lines[a / 2];
      const LineSegment& lb = lines[b / 2];
      if (std::fabs(std::sin(la.alpha - lb.alpha)) < min_sin) continue;
      Eigen::Vector2d x;
      if (!Intersect(la, lb, &x)) continue;
      if ((x - end_of(a)).norm() > params.corner_join_distance ||
          (x - end_of(b)).norm() > params.corner_join_distance) {
        continue;
      }
      end_used[a] = end_used[b] = 1;
      bool known = false;
      for (const MapPoint& p : points) known |= (p.position - x).norm() <= params.point_merge_distance;
      if (!known) points.push_back({x, MapPointKind::kCorner});
    }
  }
  if (params.line_end_points) {
    for (size_t e = 0; e < n_ends; ++e) {
      if (!end_used[e]) points.push_back({end_of(e), MapPointKind::kLineEnd});
    }
  }
  for (const Eigen::Vector2d& v : vertical_edges) {
    bool known = false;
    for (const MapPoint& p : points) known |= (p.position - v).norm() <= params.point_merge_distance;
    if (!known) points.push_back({v, MapPointKind::kVerticalEdge});
  }

  grid.neighbourhood = params.neighbourhood;
  return FeatureMap(grid, std::move(lines), std::move(points));
}

}  // namespace tag_amcl
