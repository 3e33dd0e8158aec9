#include "tag_amcl/features/point_landmark.h"

#include <algorithm>
#include <cmath>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {
std::vector<std::string> ValidatePointLandmarkParams(const PointLandmarkParams& p, const std::string& prefix) {
  std::vector<std::string> errors;
  if (!(p.bearing_sigma > 0.0)) errors.push_back(prefix + "bearing_sigma (" + FormatNumber(p.bearing_sigma) + ") must be > 0");
  if (!(p.segment_margin >= 0.0)) {
    errors.push_back(prefix + "segment_margin (" + FormatNumber(p.segment_margin) + ") must be >= 0");
  }
  if (!(p.segment_margin_angle >= 0.0)) {
    errors.push_back(prefix + "segment_margin_angle (" + FormatNumber(p.segment_margin_angle) + ") must be >= 0");
  }
  if (!(p.occlusion_angle >= 0.0)) {
    errors.push_back(prefix + "occlusion_angle (" + FormatNumber(p.occlusion_angle) + ") must be >= 0");
  }
  if (!(p.occlusion_margin >= 0.0)) {
    errors.push_back(prefix + "occlusion_margin (" + FormatNumber(p.occlusion_margin) + ") must be >= 0");
  }
  if (!(p.occlusion_fraction >= 0.0 && p.occlusion_fraction < 1.0)) {
    errors.push_back(prefix + "occlusion_fraction (" + FormatNumber(p.occlusion_fraction) + ") must be in [0, 1)");
  }
  if (!(p.on_line_distance >= 0.0)) {
    errors.push_back(prefix + "on_line_distance (" + FormatNumber(p.on_line_distance) + ") must be >= 0");
  }
  if (!(p.min_incidence_cos > 0.0 && p.min_incidence_cos <= 1.0)) {
    errors.push_back(prefix + "min_incidence_cos (" + FormatNumber(p.min_incidence_cos) + ") must be in (0, 1]");
  }
  if (!(p.max_range > 0.0)) errors.push_back(prefix + "max_range (" + FormatNumber(p.max_range) + ") must be > 0");
  return errors;
}

void IntersectEdgesWithLines(const std::vector<VerticalEdgeBearing>& edges, double camera_x, double camera_y,
                             const std::vector<LineSegment>& lines, const PointLandmarkParams& params,
                             std::vector<PointLandmark>* points, const LinePointSet* scan_points) {
  points->clear();
  const Eigen::Vector2d p0(camera_x, camera_y);
  for (size_t e = 0; e < edges.size(); ++e) {
    const double a = edges[e].azimuth;
    const Eigen::Vector2d u(std::cos(a), std::sin(a)), u_perp(-std::sin(a), std::cos(a));
    int best = -1;
    double best_t = params.max_range;
    for (size_t l = 0; l < lines.size(); ++l) {
      const LineSegment& line = lines[l];
      const Eigen::Vector2d n = line.normal();
      const double nu = n.dot(u);
      if (nu < params.min_incidence_cos) continue;  // behind, or grazing
      const double t = (line.c - n.dot(p0)) / nu;
      if (!(t > 0.0) || t >= best_t) continue;
      // Within the segment (plus the margin) along the line.
      const Eigen::Vector2d d = line.direction();
      const double s = (p0 + t * u).dot(d);
      const double s0 = std::min(line.start.dot(d), line.end.dot(d));
      const double s1 = std::max(line.start.dot(d), line.end.dot(d));
      const double margin = std::max(params.segment_margin, t * params.segment_margin_angle / nu);
      if (s < s0 - margin || s > s1 + margin) continue;
      best = static_cast<int>(l);
      best_t = t;
    }
    if (best < 0) continue;
    if (scan_points) {
      // Something the laser sees in front of the point, along the ray.
      const LineSegment& hit = lines[best];
      const double cos_window = std::cos(params.occlusion_angle);
      const double in_front = best_t - params.occlusion_margin - params.occlusion_fraction * best_t;
      // Two cheap tests first, each true only where the exact test below
      // would skip the point too: behind the camera (dot < 0 <= the cosine
      // bound), or beyond in_front by more than hypot's and the square's
      // rounding (1e-10 relative, far above a few ulps).
      const bool behind_skips = cos_window >= 0.0;
      const double far2 = in_front > 0.0 ? in_front * in_front * (1.0 + 1e-10) : 0.0;
      bool occluded = false;
      for (size_t i = 0; i < scan_points->size() && !occluded && in_front > 0.0; ++i) {
        const double qx = scan_points->x[i] - p0.x(), qy = scan_points->y[i] - p0.y();
        if (behind_skips && qx * u.x() + qy * u.y() < 0.0) continue;
        if (qx * qx + qy * qy > far2) continue;
        const double range = std::hypot(qx, qy);
        if (range >= in_front || range <= 0.0) continue;
        if ((qx * u.x() + qy * u.y()) < cos_window * range) continue;
        occluded = std::fabs(hit.signedDistance({scan_points->x[i], scan_points->y[i]})) > params.on_line_distance;
      }
      if (occluded) continue;
    }
    const LineSegment& line = lines[best];
    const Eigen::Vector2d n = line.normal(), n_perp = line.direction();
    const double nu = n.dot(u), t = best_t;
    // point = p0 + t u, t = (c - n . p0) / (n . u): first-order propagation
    // of the bearing a and of the line's (alpha, c).
    Eigen::Matrix<double, 2, 3> jac;  // columns: a, alpha, c
    jac.col(0) = t * u_perp + u * (-t * n.dot(u_perp) / nu);
    jac.col(1) = u * ((-n_perp.dot(p0) - t * n_perp.dot(u)) / nu);
    jac.col(2) = u / nu;
    Eigen::Matrix3d input = Eigen::Matrix3d::Zero();
    input(0, 0) = params.bearing_sigma * params.bearing_sigma;
    input(1, 1) = line.var_alpha;
    input(2, 2) = line.var_c;
    input(1, 2) = input(2, 1) = line.cov_alpha_c;
    PointLandmark point;
    point.position = p0 + t * u;
    point.covariance = jac * input * jac.transpose();
    point.edge_index = static_cast<int>(e);
    point.line_index = best;
    point.confidence = edges[e].confidence;
    points->push_back(point);
  }
}

}  // namespace tag_amcl
