#include "tag_amcl/features/landmark_weighting.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

// x86-64 with GCC: the arithmetic loops below also get an AVX2 version,
// chosen at load time on a CPU that has it (the build stays baseline
// x86-64). No FMA: the AVX2 version's results equal the baseline's bit for bit.
// Not under ThreadSanitizer: the clones' ifunc resolver runs during
// relocation, before the TSan runtime is up, and its instrumented entry
// crashes every program at load (scripts/sanitize.sh thread).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define TAG_AMCL_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define TAG_AMCL_AVX2_CLONES
#endif

namespace tag_amcl {
namespace {

// Wraps a - b for a, b in [-pi, pi) plus one more such angle (|x| < 3 pi).
inline double WrapSmall(double x) {
  while (x >= M_PI) x -= 2.0 * M_PI;
  while (x < -M_PI) x += 2.0 * M_PI;
  return x;
}

// min(gate, min over the candidates q of the point's quadratic form at
// e = (mx - qx[q], my - qy[q])): what pointMahalanobis2 returns, without
// the argmin. Four independent minima break the loop's dependency chain;
// a minimum does not depend on the order it is taken in, so the value is
// the sequential loop's bit for bit (a NaN form is skipped either way).
inline double MinPointForm(const double* qx, const double* qy, size_t n, double mx, double my, double r_xx,
                           double r_xy, double r_yy, double gate) {
  double m0 = gate, m1 = gate, m2 = gate, m3 = gate;
  auto form = [&](size_t q) {
    const double ex = mx - qx[q], ey = my - qy[q];
    return r_xx * ex * ex + 2.0 * r_xy * ex * ey + r_yy * ey * ey;
  };
  size_t q = 0;
  for (; q + 4 <= n; q += 4) {
    const double d0 = form(q), d1 = form(q + 1), d2 = form(q + 2), d3 = form(q + 3);
    m0 = d0 < m0 ? d0 : m0;
    m1 = d1 < m1 ? d1 : m1;
    m2 = d2 < m2 ? d2 : m2;
    m3 = d3 < m3 ? d3 : m3;
  }
  for (; q < n; ++q) {
    const double d = form(q);
    m0 = d < m0 ? d : m0;
  }
  m0 = m1 < m0 ? m1 : m0;
  m2 = m3 < m2 ? m3 : m2;
  return m2 < m0 ? m2 : m0;
}

// computeLogLikelihood works on blocks of particles: per feature, first
// where each particle of the block puts it (arithmetic only, loops the
// compiler vectorises), then its comparison with the map's candidates.
constexpr int kBlock = 256;
// Map points a block's point feature is compared with at most through the
// vectorised path (MinAtPoint); beyond, the per-particle candidate lists.
constexpr int kMaxBlockPoints = 24;

struct GridPlacement {
  double origin_x, origin_y, cos, sin, inv_cell;
};

// The measured feature at (fx, fy) in base_link, placed in the map by each
// particle k (x, y, cos, sin of yaw): its map position (mx, my) and its
// feature-grid coordinates in cells (gx, gy), operation for operation as
// LandmarkWeighting's single-pose path and FeatureMap::cellOf compute them.
TAG_AMCL_AVX2_CLONES void Place(const double* __restrict x, const double* __restrict y, const double* __restrict c,
                                const double* __restrict s, int count, double fx, double fy, GridPlacement g,
                                double* __restrict mx, double* __restrict my, double* __restrict gx,
                                double* __restrict gy) {
  const double origin_x = g.origin_x, origin_y = g.origin_y, gc = g.cos, gs = g.sin, inv_cell = g.inv_cell;
  for (int k = 0; k < count; ++k) {
    const double ax = x[k] + c[k] * fx - s[k] * fy, ay = y[k] + s[k] * fx + c[k] * fy;
    mx[k] = ax;
    my[k] = ay;
    const double dx = ax - origin_x, dy = ay - origin_y;
    gx[k] = (gc * dx + gs * dy) * inv_cell;
    gy[k] = (-gs * dx + gc * dy) * inv_cell;
  }
}

// The cells [i0, i1] x [j0, j1] holding every (gx, gy) of the block that is
// inside the grid (those outside count as on its border: a superset).
TAG_AMCL_AVX2_CLONES void CellBox(const double* __restrict gx, const double* __restrict gy, int count, int width,
                                  int height, int* i0, int* i1, int* j0, int* j1) {
  int lo_i = width, hi_i = -1, lo_j = height, hi_j = -1;
  const double last_i = width - 1.0, last_j = height - 1.0;
  for (int k = 0; k < count; ++k) {
    // Clamped without a conditional conversion (a NaN goes to 0).
    const double ax = gx[k] > 0.0 ? gx[k] : 0.0, ay = gy[k] > 0.0 ? gy[k] : 0.0;
    const int i = static_cast<int>(ax < last_i ? ax : last_i), j = static_cast<int>(ay < last_j ? ay : last_j);
    lo_i = std::min(lo_i, i);
    hi_i = std::max(hi_i, i);
    lo_j = std::min(lo_j, j);
    hi_j = std::max(hi_j, j);
  }
  *i0 = lo_i;
  *i1 = hi_i;
  *j0 = lo_j;
  *j1 = hi_j;
}

// The cell of grid coordinates (gx, gy) as FeatureMap::cellOf decides it; -1 outside.
inline int CellAt(double gx, double gy, int width, int height) {
  if (!(gx >= 0.0 && gy >= 0.0 && gx < width && gy < height)) return -1;
  return static_cast<int>(gy) * width + static_cast<int>(gx);
}

// best[k] = min(best[k], the point form of particle k at the map point
// (qx, qy)) where that point is one of the candidates of particle k's cell.
// FeatureMap lists for a cell (i, j) the points whose cell is within
// `neighbourhood` cells of it in i and in j, so for a point of cell
// (qi, qj) these are the particles with floor(gx) in [qi - r, qi + r] and
// inside the grid, i.e. lo_x <= gx < hi_x with lo_x = max(0, qi - r),
// hi_x = min(width, qi + r + 1) (and the same in y). Same form, operation
// for operation, as MinPointForm.
TAG_AMCL_AVX2_CLONES void MinAtPoint(int count, const double* __restrict mx, const double* __restrict my,
                                     const double* __restrict r_xx, const double* __restrict r_xy,
                                     const double* __restrict r_yy, const double* __restrict gx,
                                     const double* __restrict gy, double qx, double qy, double lo_x, double hi_x,
                                     double lo_y, double hi_y, double* __restrict best) {
  for (int k = 0; k < count; ++k) {
    const double ex = mx[k] - qx, ey = my[k] - qy;
    const double d2 = r_xx[k] * ex * ex + 2.0 * r_xy[k] * ex * ey + r_yy[k] * ey * ey;
    const bool candidate = (gx[k] >= lo_x) & (gx[k] < hi_x) & (gy[k] >= lo_y) & (gy[k] < hi_y);
    best[k] = candidate & (d2 < best[k]) ? d2 : best[k];
  }
}

// A point's information matrix turned by each particle's yaw (see
// pointMahalanobis2), operation for operation.
TAG_AMCL_AVX2_CLONES void TurnInformation(const double* __restrict c, const double* __restrict s, int count,
                                          double i_xx, double i_xy, double i_yy, double* __restrict r_xx,
                                          double* __restrict r_xy, double* __restrict r_yy) {
  for (int k = 0; k < count; ++k) {
    const double cc = c[k] * c[k], ss = s[k] * s[k], cs = c[k] * s[k];
    r_xx[k] = cc * i_xx - 2.0 * cs * i_xy + ss * i_yy;
    r_xy[k] = cs * (i_xx - i_yy) + (cc - ss) * i_xy;
    r_yy[k] = ss * i_xx + 2.0 * cs * i_xy + cc * i_yy;
  }
}

}  // namespace

std::vector<std::string> ValidateLandmarkWeightingParams(const LandmarkWeightingParams& p,
                                                         const std::string& prefix) {
  std::vector<std::string> errors;
  RequirePositive(prefix, "sigma_alpha", p.sigma_alpha, &errors);
  RequirePositive(prefix, "sigma_c", p.sigma_c, &errors);
  RequirePositive(prefix, "sigma_point", p.sigma_point, &errors);
  RequirePositive(prefix, "gate_chi2", p.gate_chi2, &errors);
  if (!(p.line_weight >= 0.0)) errors.push_back(prefix + "line_weight (" + FormatNumber(p.line_weight) + ") must be >= 0");
  if (!(p.point_weight >= 0.0)) {
    errors.push_back(prefix + "point_weight (" + FormatNumber(p.point_weight) + ") must be >= 0");
  }
  if (!(p.min_line_length >= 0.0)) {
    errors.push_back(prefix + "min_line_length (" + FormatNumber(p.min_line_length) + ") must be >= 0");
  }
  if (!(p.degenerate_ratio >= 0.0 && p.degenerate_ratio <= 1.0)) {
    errors.push_back(prefix + "degenerate_ratio (" + FormatNumber(p.degenerate_ratio) + ") must be in [0, 1]");
  }
  if (!(p.degenerate_line_weight >= 0.0)) {
    errors.push_back(prefix + "degenerate_line_weight (" + FormatNumber(p.degenerate_line_weight) + ") must be >= 0");
  }
  if (p.max_lines < 0) errors.push_back(prefix + "max_lines (" + FormatNumber(p.max_lines) + ") must be >= 0");
  if (p.max_points < 0) errors.push_back(prefix + "max_points (" + FormatNumber(p.max_points) + ") must be >= 0");
  return errors;
}

LandmarkWeighting::LandmarkWeighting(const LandmarkWeightingParams& params, const FeatureMap& map)
    : params_(params), map_(map) {
  const std::vector<std::string> errors = ValidateLandmarkWeightingParams(params);
  ThrowIfInvalid("", errors);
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
  direction_ratio_ = 1.0;
  degenerate_ = false;
  if (params_.line_weight > 0.0 || (params_.degenerate_ratio > 0.0 && params_.degenerate_line_weight > 0.0)) {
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
      m.log_norm = -std::log(2.0 * M_PI) - 0.5 * std::log(det);  // times the weight below
      m.weight = params_.line_weight;
      m.length = l.length();
      lines_.push_back(m);
    }
    // The lines' directions: sum of length n n^T, its eigenvalues.
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    for (const PreparedLine& m : lines_) {
      const double nx = std::cos(m.alpha), ny = std::sin(m.alpha);
      sxx += m.length * nx * nx;
      sxy += m.length * nx * ny;
      syy += m.length * ny * ny;
    }
    const double mean = 0.5 * (sxx + syy), diff = 0.5 * (sxx - syy);
    const double root = std::sqrt(diff * diff + sxy * sxy);
    const double big = mean + root, small = mean - root;
    direction_ratio_ = big > 0.0 ? std::max(0.0, small) / big : 1.0;
    degenerate_ = params_.degenerate_ratio > 0.0 && !lines_.empty() && direction_ratio_ < params_.degenerate_ratio;
    if (degenerate_) {
      // The weak direction e: eigenvector of the smaller eigenvalue.
      const double theta = 0.5 * std::atan2(2.0 * sxy, sxx - syy);  // of the larger one
      const double ex = -std::sin(theta), ey = std::cos(theta);
      for (PreparedLine& m : lines_) {
        const double along = std::cos(m.alpha) * ex + std::sin(m.alpha) * ey;
        m.weight = params_.line_weight + (params_.degenerate_line_weight - params_.line_weight) * along * along;
      }
    }
    // Lines of weight 0 are dropped (nothing to add).
    lines_.erase(std::remove_if(lines_.begin(), lines_.end(), [](const PreparedLine& m) { return !(m.weight > 0.0); }),
                 lines_.end());
    for (PreparedLine& m : lines_) m.log_norm *= m.weight;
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
  const double half_lw = 0.5, half_pw = 0.5 * params_.point_weight;
  double constant = 0.0;
  for (const PreparedLine& m : lines_) constant += m.log_norm;
  for (const PreparedPoint& m : points_) constant += m.log_norm;
  const FeatureGrid& grid = map_.grid();
  const GridPlacement g{grid.origin.x, grid.origin.y, map_.gridCos(), map_.gridSin(), map_.gridInvCell()};
  const int width = grid.width, height = grid.height, reach = grid.neighbourhood;
  const double gate = params_.gate_chi2;
  const double* cos_k = map_.lineCos();
  const double* sin_k = map_.lineSin();
  const double* c_k = map_.lineC();
  const double* alpha_k = map_.lineAlpha();
  const double* point_x = map_.pointX();
  const double* point_y = map_.pointY();
  // Per particle of the block, and per (feature, particle) scratch.
  double c[kBlock], s[kBlock], sum_line[kBlock], sum_point[kBlock];
  double mx[kBlock], my[kBlock], gx[kBlock], gy[kBlock], r_xx[kBlock], r_xy[kBlock], r_yy[kBlock], best[kBlock];
  int box[kMaxBlockPoints];
  double box_lo_x[kMaxBlockPoints], box_hi_x[kMaxBlockPoints], box_lo_y[kMaxBlockPoints], box_hi_y[kMaxBlockPoints];
  // Each particle's sums are taken feature after feature in the order of a
  // per-particle loop (lines, then points), each term with the operations
  // of lineMahalanobis2 / pointMahalanobis2: the log-likelihoods are the
  // single-pose path's bit for bit.
  for (size_t first = 0; first < n; first += kBlock) {
    const int count = static_cast<int>(std::min<size_t>(kBlock, n - first));
    const double* x = px + first;
    const double* y = py + first;
    const double* yaw = pyaw + first;
    for (int k = 0; k < count; ++k) {
      c[k] = std::cos(yaw[k]);
      s[k] = std::sin(yaw[k]);
      sum_line[k] = 0.0;
      sum_point[k] = 0.0;
    }
    for (const PreparedLine& m : lines_) {
      Place(x, y, c, s, count, m.mid_x, m.mid_y, g, mx, my, gx, gy);
      for (int k = 0; k < count; ++k) {
        double best_d2 = gate;
        const int cell = CellAt(gx[k], gy[k], width, height);
        if (cell >= 0) {
          for (const int q : map_.lineCandidates(cell)) {
            // Predicted in base_link: alpha_q - yaw, c_q - t . n_q.
            const double da = WrapSmall(m.alpha + yaw[k] - alpha_k[q]);
            if (std::fabs(da) > m.alpha_gate) continue;
            const double dc = m.c - (c_k[q] - x[k] * cos_k[q] - y[k] * sin_k[q]);
            const double d2 = m.i_aa * da * da + 2.0 * m.i_ac * da * dc + m.i_cc * dc * dc;
            best_d2 = d2 < best_d2 ? d2 : best_d2;
          }
        }
        sum_line[k] += m.weight * best_d2;
      }
    }
    for (const PreparedPoint& m : points_) {
      Place(x, y, c, s, count, m.x, m.y, g, mx, my, gx, gy);
      TurnInformation(c, s, count, m.i_xx, m.i_xy, m.i_yy, r_xx, r_xy, r_yy);
      // A tracking cloud puts the point in a few cells: the map points
      // within reach of those cells' bounding box hold every particle's
      // candidates. When they are few, each is compared with all the
      // particles at once, counted where it is one of the particle's
      // candidates (MinAtPoint): the same minimum as the lists give.
      int i0, i1, j0, j1;
      CellBox(gx, gy, count, width, height, &i0, &i1, &j0, &j1);
      int box_points = 0;
      bool few = true;
      for (int j = std::max(0, j0 - reach); few && j <= std::min(height - 1, j1 + reach); ++j) {
        for (int i = std::max(0, i0 - reach); few && i <= std::min(width - 1, i1 + reach); ++i) {
          for (const int q : map_.pointsInCell(i, j)) {
            if (box_points == kMaxBlockPoints) {
              few = false;
              break;
            }
            box[box_points] = q;
            box_lo_x[box_points] = std::max(0, i - reach);
            box_hi_x[box_points] = std::min(width, i + reach + 1);
            box_lo_y[box_points] = std::max(0, j - reach);
            box_hi_y[box_points] = std::min(height, j + reach + 1);
            ++box_points;
          }
        }
      }
      if (few) {
        for (int k = 0; k < count; ++k) best[k] = gate;
        for (int b = 0; b < box_points; ++b) {
          MinAtPoint(count, mx, my, r_xx, r_xy, r_yy, gx, gy, point_x[box[b]], point_y[box[b]], box_lo_x[b],
                     box_hi_x[b], box_lo_y[b], box_hi_y[b], best);
        }
        for (int k = 0; k < count; ++k) sum_point[k] += best[k];
        continue;
      }
      for (int k = 0; k < count; ++k) {
        double best_d2 = gate;
        const int cell = CellAt(gx[k], gy[k], width, height);
        if (cell >= 0) {
          best_d2 = MinPointForm(map_.pointCandidateX(cell), map_.pointCandidateY(cell),
                                 map_.pointCandidates(cell).size(), mx[k], my[k], r_xx[k], r_xy[k], r_yy[k], gate);
        }
        sum_point[k] += best_d2;
      }
    }
    for (int k = 0; k < count; ++k) {
      log_likelihood[first + k] = constant - half_lw * sum_line[k] - half_pw * sum_point[k];
    }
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
    a.log_likelihood = m.log_norm - 0.5 * m.weight * a.mahalanobis2;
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
