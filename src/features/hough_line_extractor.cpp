#include "tag_amcl/features/hough_line_extractor.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/features/line_fit.h"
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

// A Hough cell that yielded nothing: never a peak again, whatever is voted.
constexpr int kSuppressed = INT_MIN / 2;

// The rho bins of the thetas of one run (cos_k, sin_k from its first theta).
TAG_AMCL_AVX2_CLONES void RhoBins(const double* __restrict cos_k, const double* __restrict sin_k, int run, double cx,
                                  double cy, double offset, int* __restrict bins) {
  for (int t = 0; t < run; ++t) bins[t] = static_cast<int>(cx * cos_k[t] + cy * sin_k[t] + offset);
}

}  // namespace

std::vector<std::string> ValidateHoughLineExtractorParams(const HoughLineExtractorParams& p,
                                                          const std::string& prefix) {
  std::vector<std::string> errors;
  RequirePositive(prefix, "angle_resolution", p.angle_resolution, &errors);
  RequirePositive(prefix, "rho_resolution", p.rho_resolution, &errors);
  RequirePositive(prefix, "inlier_distance", p.inlier_distance, &errors);
  RequirePositive(prefix, "split_gap_min", p.split_gap_min, &errors);
  RequirePositive(prefix, "split_gap_samples", p.split_gap_samples, &errors);
  if (!(p.angle_resolution <= 0.2)) {
    errors.push_back(prefix + "angle_resolution (" + FormatNumber(p.angle_resolution) + ") must be <= 0.2 rad");
  }
  if (!(p.min_facing_cos >= 0.0 && p.min_facing_cos < 1.0)) {
    errors.push_back(prefix + "min_facing_cos (" + FormatNumber(p.min_facing_cos) + ") must be in [0, 1)");
  }
  if (p.min_votes < 2) errors.push_back(prefix + "min_votes (" + FormatNumber(p.min_votes) + ") must be >= 2");
  if (p.min_points < 2) errors.push_back(prefix + "min_points (" + FormatNumber(p.min_points) + ") must be >= 2");
  if (!(p.min_length >= 0.0)) errors.push_back(prefix + "min_length (" + FormatNumber(p.min_length) + ") must be >= 0");
  if (!(p.sigma_floor >= 0.0)) errors.push_back(prefix + "sigma_floor (" + FormatNumber(p.sigma_floor) + ") must be >= 0");
  if (p.max_lines < 1) errors.push_back(prefix + "max_lines (" + FormatNumber(p.max_lines) + ") must be >= 1");
  return errors;
}

HoughLineExtractor::HoughLineExtractor(const HoughLineExtractorParams& params) : params_(params) {
  const std::vector<std::string> errors = ValidateHoughLineExtractorParams(params);
  ThrowIfInvalid("", errors);
  n_theta_ = static_cast<int>(std::ceil(2.0 * M_PI / params_.angle_resolution));
  half_facing_ = std::acos(params_.min_facing_cos);
  cos_.resize(n_theta_);
  sin_.resize(n_theta_);
  bins_.resize(n_theta_);
  for (int k = 0; k < n_theta_; ++k) {
    const double theta = k * 2.0 * M_PI / n_theta_;
    cos_[k] = std::cos(theta);
    sin_[k] = std::sin(theta);
  }
}

void HoughLineExtractor::vote(int i, int sign) {
  const LinePointSet& p = *points_;
  const double px = p.x[i] - origin_x_, py = p.y[i] - origin_y_;
  // Normals the point faces: within half_facing_ of its facing (computed
  // once per call of extract, for the vote and the vote taken back).
  if (facing_k0_[i] == INT_MIN) {
    const double step = 2.0 * M_PI / n_theta_;
    const double facing = std::atan2(p.facing_y[i], p.facing_x[i]);
    facing_k0_[i] = static_cast<int>(std::ceil((facing - half_facing_) / step));
    facing_k1_[i] = static_cast<int>(std::floor((facing + half_facing_) / step));
  }
  const int k0 = facing_k0_[i], k1 = facing_k1_[i];
  const double inv_res = 1.0 / params_.rho_resolution;
  const double offset = -rho_min_ * inv_res;
  const double cx = px * inv_res, cy = py * inv_res;
  // The theta range as at most two runs without wrap-around; the bins of a
  // run are computed in one loop the compiler vectorises, then scattered.
  // Locals, not members, in the loops: the accumulator's stores could
  // alias an int member, which the compiler would then reload every vote.
  const int n_rho = n_rho_;
  const double* cos_k = cos_.data();
  const double* sin_k = sin_.data();
  int* bins = bins_.data();
  int* const accumulator = accumulator_.data();
  int first = ((k0 % n_theta_) + n_theta_) % n_theta_;
  int remaining = k1 - k0 + 1;
  while (remaining > 0) {
    const int run = std::min(remaining, n_theta_ - first);
    RhoBins(cos_k + first, sin_k + first, run, cx, cy, offset, bins);
    int* row = accumulator + static_cast<size_t>(first) * n_rho;
    for (int t = 0; t < run; ++t, row += n_rho) {
      const int b = bins[t];
      if (static_cast<unsigned>(b) < static_cast<unsigned>(n_rho)) row[b] += sign;
    }
    remaining -= run;
    first = 0;
  }
}

void HoughLineExtractor::gather(double nx, double ny, double c, double distance,
                                std::vector<int>* out) const {
  out->clear();
  const LinePointSet& p = *points_;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!active_[i]) continue;
    if (p.facing_x[i] * nx + p.facing_y[i] * ny <= params_.min_facing_cos) continue;
    if (std::fabs(p.x[i] * nx + p.y[i] * ny - c) <= distance) out->push_back(static_cast<int>(i));
  }
}

void HoughLineExtractor::extract(const LinePointSet& points, std::vector<LineSegment>* lines,
                                 std::vector<std::vector<int>>* inliers) {
  lines->clear();
  if (inliers) inliers->clear();
  const size_t n = points.size();
  if (n < static_cast<size_t>(params_.min_points)) return;
  points_ = &points;

  // Accumulator centred on the points' bounding box.
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    x0 = std::min(x0, points.x[i]);
    x1 = std::max(x1, points.x[i]);
    y0 = std::min(y0, points.y[i]);
    y1 = std::max(y1, points.y[i]);
  }
  origin_x_ = 0.5 * (x0 + x1);
  origin_y_ = 0.5 * (y0 + y1);
  const double radius = 0.5 * std::hypot(x1 - x0, y1 - y0) + params_.rho_resolution;
  rho_min_ = -radius;
  n_rho_ = static_cast<int>(std::ceil(2.0 * radius / params_.rho_resolution)) + 1;
  accumulator_.assign(static_cast<size_t>(n_theta_) * n_rho_, 0);
  active_.assign(n, 1);
  facing_k0_.assign(n, INT_MIN);
  facing_k1_.resize(n);
  size_t active_count = n;
  for (size_t i = 0; i < n; ++i) vote(static_cast<int>(i), +1);
  suppressed_.clear();

  // The cells that can still be a peak. After the vote a cell's count only
  // goes down (inliers taken out, peaks suppressed), so a cell below
  // min_votes now never reaches it: the search below reads only the cells
  // at or above it, in index order, and finds the cell the whole
  // accumulator's max + first-of-max would.
  strong_.clear();
  {
    const int* acc = accumulator_.data();
    const int min_votes = params_.min_votes;
    const size_t cells = accumulator_.size();
    size_t q = 0;
#if defined(__SSE2__)
    // Four cells per compare; most groups have none (a few % of the cells qualify).
    const __m128i below = _mm_set1_epi32(min_votes - 1);
    for (; q + 4 <= cells; q += 4) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(acc + q));
      int mask = _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(v, below)));
      while (mask) {
        strong_.push_back(static_cast<int>(q) + __builtin_ctz(mask));
        mask &= mask - 1;
      }
    }
#endif
    for (; q < cells; ++q) {
      if (acc[q] >= min_votes) strong_.push_back(static_cast<int>(q));
    }
  }

  while (static_cast<int>(lines->size()) < params_.max_lines) {
    // A point gives at most one vote to a cell: fewer active points than
    // min_votes and no cell can have them.
    if (active_count < static_cast<size_t>(params_.min_votes)) break;
    int best = INT_MIN;
    size_t peak = 0;
    for (const int q : strong_) {
      if (accumulator_[q] > best) {
        best = accumulator_[q];
        peak = static_cast<size_t>(q);
      }
    }
    if (best < params_.min_votes) break;
    const int k = static_cast<int>(peak / n_rho_);
    const int b = static_cast<int>(peak % n_rho_);
    const double rho = rho_min_ + (b + 0.5) * params_.rho_resolution;
    double nx = cos_[k], ny = sin_[k];
    double c = rho + origin_x_ * nx + origin_y_ * ny;

    // Refine: regression on the points near the candidate, twice.
    gather(nx, ny, c, params_.rho_resolution + params_.inlier_distance, &candidates_);
    LineSegment fit;
    bool ok = FitLine(points, candidates_.data(), static_cast<int>(candidates_.size()),
                      params_.sigma_floor, &fit);
    for (int pass = 0; ok && pass < 2; ++pass) {
      nx = std::cos(fit.alpha);
      ny = std::sin(fit.alpha);
      c = fit.c;
      gather(nx, ny, c, params_.inlier_distance, &refined_);
      ok = FitLine(points, refined_.data(), static_cast<int>(refined_.size()), params_.sigma_floor, &fit);
    }
    if (!ok || refined_.empty()) {
      suppress(peak);
      continue;
    }

    // Split along the line where the gap is larger than the sampling explains.
    const double dx = -ny, dy = nx;
    along_.clear();
    for (int i : refined_) along_.emplace_back(points.x[i] * dx + points.y[i] * dy, i);
    std::sort(along_.begin(), along_.end());
    auto allowed_gap = [&](int i) {
      const double incidence = std::max(std::fabs(points.facing_x[i] * nx + points.facing_y[i] * ny), 0.2);
      return std::max(params_.split_gap_min, params_.split_gap_samples * points.spacing[i] / incidence);
    };
    size_t first = 0;
    for (size_t q = 1; q <= along_.size(); ++q) {
      const bool end_here =
          q == along_.size() ||
          along_[q].first - along_[q - 1].first >
              std::max(allowed_gap(along_[q].second), allowed_gap(along_[q - 1].second));
      if (!end_here) continue;
      const int count = static_cast<int>(q - first);
      if (count >= params_.min_points && static_cast<int>(lines->size()) < params_.max_lines) {
        segment_.clear();
        for (size_t s = first; s < q; ++s) segment_.push_back(along_[s].second);
        LineSegment piece;
        const bool fitted = FitLine(points, segment_.data(), count, params_.sigma_floor, &piece);
        if (fitted && params_.extend_ends) {
          const Eigen::Vector2d d = piece.direction();
          auto half_spacing = [&](int i) {
            const double incidence =
                std::max(std::fabs(points.facing_x[i] * piece.normal().x() + points.facing_y[i] * piece.normal().y()), 0.2);
            return 0.5 * points.spacing[i] / incidence;
          };
          piece.start -= half_spacing(along_[first].second) * d;
          piece.end += half_spacing(along_[q - 1].second) * d;
        }
        if (fitted && piece.length() >= params_.min_length) {
          lines->push_back(piece);
          if (inliers) inliers->push_back(segment_);
        }
      }
      first = q;
    }
    // The inliers (kept or not) are explained by this line: out of the
    // vote. Their votes are taken back, or, when fewer points remain than
    // leave, the accumulator is voted again by the remaining ones (the same
    // counts; suppressed cells suppressed again).
    for (int i : refined_) active_[i] = 0;
    active_count -= refined_.size();
    if (refined_.size() <= active_count) {
      for (int i : refined_) vote(i, -1);
    } else {
      std::fill(accumulator_.begin(), accumulator_.end(), 0);
      for (size_t i = 0; i < n; ++i) {
        if (active_[i]) vote(static_cast<int>(i), +1);
      }
      for (const size_t q : suppressed_) accumulator_[q] = kSuppressed;
    }
    // A peak its own fit did not explain (scattered votes) is not tried again.
    if (accumulator_[peak] >= best) suppress(peak);
  }
  points_ = nullptr;
}

void HoughLineExtractor::suppress(size_t cell) {
  accumulator_[cell] = kSuppressed;
  suppressed_.push_back(cell);
}

}  // namespace tag_amcl
