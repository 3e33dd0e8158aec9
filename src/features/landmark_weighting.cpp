#include "tag_amcl/features/landmark_weighting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {
namespace {

// Wraps a - b for a, b in [-pi, pi) plus one more such angle (|x| < 3 pi).
inline double WrapSmall(double x) {
  while (x >= M_PI) x -= 2.0 * M_PI;
  while (x < -M_PI) x += 2.0 * M_PI;
  return x;
}

}  // namespace

std::vector<std::string> ValidateLandmarkWeightingParams(const LandmarkWeightingParams& p,
                                                         const std::string& prefix) {
  std::vector<std::string> errors;
  auto positive = [&](const char* name, double v) {
    if (!(v > 0.0)) errors.push_back(prefix + name + " (" + FormatNumber(v) + ") must be > 0");
  };
  positive("sigma_alpha", p.sigma_alpha);
  positive("sigma_c", p.sigma_c);
  positive("sigma_point", p.sigma_point);
  positive("gate_chi2", p.gate_chi2);
  if (!(p.line_weight >= 0.0)) errors.push_back(prefix + "line_weight (" + FormatNumber(p.line_weight) + ") must be >= 0");
  if (!(p.point_weight >= 0.0)) {
    errors.push_back(prefix + "point_weight (" + FormatNumber(p.point_weight) + ") must be >= 0");
  }
  if (!(p.min_line_length >= 0.0)) {
    errors.push_back(prefix + "min_line_length (" + FormatNumber(p.min_line_length) + ") must be >= 0");
  }
  if (p.max_lines < 0) errors.push_back(prefix + "max_lines (" + FormatNumber(p.max_lines) + ") must be >= 0");
  if (p.max_points < 0) errors.push_back(prefix + "max_points (" + FormatNumber(p.max_points) + ") must be >= 0");
  return errors;
}

LandmarkWeighting::LandmarkWeighting(const LandmarkWeightingParams& params, const FeatureMap& map)
    : params_(params), map_(map) {
  const std::vector<std::string> errors = ValidateLandmarkWeightingParams(params);
  if (!errors.empty()) {
    std::string all;
    for (const std::string& e : errors) all += (all.empty() ? "" : "; ") + e;
    throw std::invalid_argument(all);
  }
}

int LandmarkWeighting::prepare(const LandmarkObservation& observation) {
  lines_.clear();
  points_.clear();
  // The longest lines, the most confident points.
  order_.clear();
  for (size_t k = 0; k < observation.lines.size(); ++k) {
    if (observation.lines[k].length() >= params_.min_line_length) order_.push_back(static_cast<int>(k));
  }
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return observation.lines[a].length() > observation.lines[b].length();
  });
  if (params_.line_weight > 0.0) {
    for (size_t q = 0; q < order_.size() && static_cast<int>(q) < params_.max_lines; ++q) {
      const LineSegment& l = observation.lines[order_[q]];
      const double saa = l.var_alpha + params_.sigma_alpha * params_.sigma_alpha;
      const double scc = l.var_c + params_.sigma_c * params_.sigma_c;
      const double sac = l.cov_alpha_c;
      const double det = saa * scc - sac * sac;
      if (!(det > 0.0)) continue;
      PreparedLine m;
      m.index = order_[q];
      m.alpha = l.alpha;
      m.c = l.c;
      const Eigen::Vector2d mid = l.midpoint();
      m.mid_x = mid.x();
      m.mid_y = mid.y();
      m.i_aa = scc / det;
      m.i_ac = -sac / det;
      m.i_cc = saa / det;
      m.alpha_gate = std::sqrt(params_.gate_chi2 * saa);
      m.log_norm = params_.line_weight * (-std::log(2.0 * M_PI) - 0.5 * std::log(det));
      lines_.push_back(m);
    }
  }
  order_.clear();
  for (size_t k = 0; k < observation.points.size(); ++k) order_.push_back(static_cast<int>(k));
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return observation.points[a].confidence > observation.points[b].confidence;
  });
  if (params_.point_weight > 0.0) {
    for (size_t q = 0; q < order_.size() && static_cast<int>(q) < params_.max_points; ++q) {
      const PointLandmark& p = observation.points[order_[q]];
      const double s2 = params_.sigma_point * params_.sigma_point;
      const double sxx = p.covariance(0, 0) + s2, syy = p.covariance(1, 1) + s2, sxy = p.covariance(0, 1);
      const double det = sxx * syy - sxy * sxy;
      if (!(det > 0.0)) continue;
      PreparedPoint m;
      m.index = order_[q];
      m.x = p.position.x();
      m.y = p.position.y();
      m.i_xx = syy / det;
      m.i_xy = -sxy / det;
      m.i_yy = sxx / det;
      m.log_norm = params_.point_weight * (-std::log(2.0 * M_PI) - 0.5 * std::log(det));
      points_.push_back(m);
    }
  }
  return static_cast<int>(lines_.size() + points_.size());
}

double LandmarkWeighting::lineMahalanobis2(const PreparedLine& m, double x, double y, double c, double s,
                                           double yaw, int* best) const {
  *best = -1;
  double best_d2 = params_.gate_chi2;
  int i, j;
  if (!map_.cellOf(x + c * m.mid_x - s * m.mid_y, y + s * m.mid_x + c * m.mid_y, &i, &j)) return best_d2;
  const double* cos_k = map_.lineCos();
  const double* sin_k = map_.lineSin();
  const double* c_k = map_.lineC();
  const double* alpha_k = map_.lineAlpha();
  for (const int k : map_.lineCandidates(map_.cellIndex(i, j))) {
    // Predicted in base_link: alpha_k - yaw, c_k - t . n_k.
    const double da = WrapSmall(m.alpha + yaw - alpha_k[k]);
    if (std::fabs(da) > m.alpha_gate) continue;
    const double dc = m.c - (c_k[k] - x * cos_k[k] - y * sin_k[k]);
    const double d2 = m.i_aa * da * da + 2.0 * m.i_ac * da * dc + m.i_cc * dc * dc;
    if (d2 < best_d2) {
      best_d2 = d2;
      *best = k;
    }
  }
  return best_d2;
}

double LandmarkWeighting::pointMahalanobis2(const PreparedPoint& m, double x, double y, double c, double s,
                                            int* best) const {
  *best = -1;
  double best_d2 = params_.gate_chi2;
  // The measured point in the map, M = R m + t. The residual in base_link,
  // R^T (M - q), has the quadratic form e^T (R I R^T) e with e = M - q: the
  // information matrix is turned once here instead of every candidate.
  const double mx = x + c * m.x - s * m.y, my = y + s * m.x + c * m.y;
  int i, j;
  if (!map_.cellOf(mx, my, &i, &j)) return best_d2;
  const double cc = c * c, ss = s * s, cs = c * s;
  const double r_xx = cc * m.i_xx - 2.0 * cs * m.i_xy + ss * m.i_yy;
  const double r_xy = cs * (m.i_xx - m.i_yy) + (cc - ss) * m.i_xy;
  const double r_yy = ss * m.i_xx + 2.0 * cs * m.i_xy + cc * m.i_yy;
  const int cell = map_.cellIndex(i, j);
  const FeatureIndexRange ids = map_.pointCandidates(cell);
  const double* qx = map_.pointCandidateX(cell);
  const double* qy = map_.pointCandidateY(cell);
  const size_t n = ids.size();
  size_t best_q = n;
  for (size_t q = 0; q < n; ++q) {
    const double ex = mx - qx[q], ey = my - qy[q];
    const double d2 = r_xx * ex * ex + 2.0 * r_xy * ex * ey + r_yy * ey * ey;
    if (d2 < best_d2) {
      best_d2 = d2;
      best_q = q;
    }
  }
  if (best_q < n) *best = ids.begin()[best_q];
  return best_d2;
}

void LandmarkWeighting::computeLogLikelihood(const ParticleSet& particles, double* log_likelihood) const {
  const size_t n = particles.size();
  const double* px = particles.x();
  const double* py = particles.y();
  const double* pyaw = particles.yaw();
  const double half_lw = 0.5 * params_.line_weight, half_pw = 0.5 * params_.point_weight;
  double constant = 0.0;
  for (const PreparedLine& m : lines_) constant += m.log_norm;
  for (const PreparedPoint& m : points_) constant += m.log_norm;
  for (size_t i = 0; i < n; ++i) {
    const double x = px[i], y = py[i], yaw = pyaw[i];
    const double c = std::cos(yaw), s = std::sin(yaw);
    double sum_line = 0.0, sum_point = 0.0;
    int best;
    for (const PreparedLine& m : lines_) sum_line += lineMahalanobis2(m, x, y, c, s, yaw, &best);
    for (const PreparedPoint& m : points_) sum_point += pointMahalanobis2(m, x, y, c, s, &best);
    log_likelihood[i] = constant - half_lw * sum_line - half_pw * sum_point;
  }
}

double LandmarkWeighting::logLikelihood(const Pose2& pose, std::vector<FeatureAssociation>* associations) const {
  if (associations) associations->clear();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  double total = 0.0;
  for (const PreparedLine& m : lines_) {
    FeatureAssociation a;
    a.is_line = true;
    a.measured = m.index;
    a.mahalanobis2 = lineMahalanobis2(m, pose.x, pose.y, c, s, pose.yaw, &a.map_feature);
    a.log_likelihood = m.log_norm - 0.5 * params_.line_weight * a.mahalanobis2;
    total += a.log_likelihood;
    if (associations) associations->push_back(a);
  }
  for (const PreparedPoint& m : points_) {
    FeatureAssociation a;
    a.is_line = false;
    a.measured = m.index;
    a.mahalanobis2 = pointMahalanobis2(m, pose.x, pose.y, c, s, &a.map_feature);
    a.log_likelihood = m.log_norm - 0.5 * params_.point_weight * a.mahalanobis2;
    total += a.log_likelihood;
    if (associations) associations->push_back(a);
  }
  return total;
}

bool LandmarkWeighting::reweight(const LandmarkObservation& observation, ParticleSet* particles,
                                 int* features_used) {
  const size_t n = particles->size();
  const int used = n == 0 ? 0 : static_cast<int>(prepare(observation));
  if (features_used) *features_used = used;
  if (used == 0) return false;
  if (scratch_.size() < n) scratch_.resize(n);
  double* ll = scratch_.data();
  computeLogLikelihood(*particles, ll);
  double max_ll = -INFINITY;
  for (size_t i = 0; i < n; ++i) max_ll = std::max(max_ll, ll[i]);
  if (!std::isfinite(max_ll)) return false;
  double* w = particles->weight();
  for (size_t i = 0; i < n; ++i) w[i] *= std::exp(ll[i] - max_ll);
  particles->normalizeWeights();
  return true;
}

}  // namespace tag_amcl
