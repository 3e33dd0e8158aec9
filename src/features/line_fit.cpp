#include "tag_amcl/features/line_fit.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

bool FitLine(const LinePointSet& points, const int* indices, int count, double sigma_floor,
             LineSegment* line) {
  if (count < 2) return false;
  double mx = 0.0, my = 0.0, fx = 0.0, fy = 0.0;
  for (int k = 0; k < count; ++k) {
    const int i = indices[k];
    mx += points.x[i];
    my += points.y[i];
    fx += points.facing_x[i];
    fy += points.facing_y[i];
  }
  mx /= count;
  my /= count;
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (int k = 0; k < count; ++k) {
    const int i = indices[k];
    const double dx = points.x[i] - mx, dy = points.y[i] - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  if (sxx + syy <= 0.0) return false;
  // Principal direction of the scatter; the normal is perpendicular to it.
  const double phi = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  double nx = -std::sin(phi), ny = std::cos(phi);
  if (nx * fx + ny * fy < 0.0) {
    nx = -nx;
    ny = -ny;
  }
  const double dx = -ny, dy = nx;  // along the line
  const double c = mx * nx + my * ny;
  const double t_mean = mx * dx + my * dy;
  double sum_r2 = 0.0, s_tt = 0.0, t_min = INFINITY, t_max = -INFINITY;
  for (int k = 0; k < count; ++k) {
    const int i = indices[k];
    const double r = points.x[i] * nx + points.y[i] * ny - c;
    const double t = points.x[i] * dx + points.y[i] * dy;
    sum_r2 += r * r;
    s_tt += (t - t_mean) * (t - t_mean);
    t_min = std::min(t_min, t);
    t_max = std::max(t_max, t);
  }
  if (s_tt <= 0.0) return false;
  // Covariance (line_fit.h): d alpha = -sum (t_i - t_mean) e_i / S_tt, the
  // centroid's offset d o = sum e_i / n, each e_i^2 from its residual.
  double v_aa = 0.0, v_oa = 0.0, v_oo = 0.0;
  for (int k = 0; k < count; ++k) {
    const int i = indices[k];
    const double r = points.x[i] * nx + points.y[i] * ny - c;
    const double t = points.x[i] * dx + points.y[i] * dy - t_mean;
    v_aa += t * t * r * r;
    v_oa -= t * r * r;
    v_oo += r * r;
  }
  const double dof = count > 2 ? static_cast<double>(count) / (count - 2) : 1.0;
  v_aa *= dof / (s_tt * s_tt);
  v_oa *= dof / (count * s_tt);
  v_oo *= dof / (static_cast<double>(count) * count);
  // Never more confident than points of noise sigma_floor would allow.
  const double sigma2 = count > 2 ? sum_r2 / (count - 2) : 0.0;
  const double floor2 = sigma_floor * sigma_floor;
  if (sigma2 < floor2) {
    v_aa = floor2 / s_tt;
    v_oa = 0.0;
    v_oo = floor2 / count;
  }
  line->alpha = NormalizeAngle(std::atan2(ny, nx));
  line->c = c;
  line->start = Eigen::Vector2d(c * nx + t_min * dx, c * ny + t_min * dy);
  line->end = Eigen::Vector2d(c * nx + t_max * dx, c * ny + t_max * dy);
  line->inlier_count = count;
  line->rms_residual = std::sqrt(sum_r2 / count);
  // c = centroid . n(alpha): d c = d o + t_mean d alpha.
  line->var_alpha = v_aa;
  line->var_c = v_oo + 2.0 * t_mean * v_oa + t_mean * t_mean * v_aa;
  line->cov_alpha_c = v_oa + t_mean * v_aa;
  return true;
}

}  // namespace tag_amcl
