#include "tag_amcl/features/main_direction.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {
namespace {

// Distance from p to the segment [a, b].
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

std::vector<std::string> ValidateMainDirectionParams(const MainDirectionParams& p, const std::string& prefix) {
  std::vector<std::string> errors;
  RequirePositive(prefix, "period", p.period, &errors);
  RequirePositive(prefix, "bin_size", p.bin_size, &errors);
  RequirePositive(prefix, "smoothing_sigma", p.smoothing_sigma, &errors);
  RequirePositive(prefix, "max_offset", p.max_offset, &errors);
  if (p.period > 0.0 && !(p.period <= 2.0 * M_PI)) {
    errors.push_back(prefix + "period (" + FormatNumber(p.period) + ") must be <= 2 pi");
  }
  if (p.period > 0.0 && p.max_offset > 0.0 && !(p.max_offset < 0.5 * p.period)) {
    errors.push_back(prefix + "max_offset (" + FormatNumber(p.max_offset) + ") must be < period / 2 (" +
                     FormatNumber(0.5 * p.period) + "): beyond it the offset is ambiguous");
  }
  if (p.period > 0.0 && p.bin_size > 0.0 && !(p.bin_size <= p.period / 8.0)) {
    errors.push_back(prefix + "bin_size (" + FormatNumber(p.bin_size) + ") must be <= period / 8");
  }
  if (!(p.min_confidence >= 0.0 && p.min_confidence <= 1.0)) {
    errors.push_back(prefix + "min_confidence (" + FormatNumber(p.min_confidence) + ") must be in [0, 1]");
  }
  if (!(p.min_line_length >= 0.0)) {
    errors.push_back(prefix + "min_line_length (" + FormatNumber(p.min_line_length) + ") must be >= 0");
  }
  if (!(p.min_scan_length >= 0.0)) {
    errors.push_back(prefix + "min_scan_length (" + FormatNumber(p.min_scan_length) + ") must be >= 0");
  }
  return errors;
}

MainDirectionEstimator::MainDirectionEstimator(const MainDirectionParams& params, const FeatureMap& map)
    : params_(params), map_(map) {
  const std::vector<std::string> errors = ValidateMainDirectionParams(params);
  ThrowIfInvalid("", errors);
  n_bins_ = std::max(8, static_cast<int>(std::lround(params_.period / params_.bin_size)));
  scan_hist_.assign(n_bins_, 0.0);
  map_hist_.assign(n_bins_, 0.0);
}

void MainDirectionEstimator::addBump(double angle, double weight, std::vector<double>* h) const {
  const double bin = params_.period / n_bins_;
  double folded = std::fmod(angle, params_.period);
  if (folded < 0.0) folded += params_.period;
  const double centre = folded / bin - 0.5;  // in bins, bin k's centre is k
  const int reach = static_cast<int>(std::ceil(3.0 * params_.smoothing_sigma / bin));
  const double inv_sigma_bins = bin / params_.smoothing_sigma;
  const int k0 = static_cast<int>(std::floor(centre));
  for (int k = k0 - reach; k <= k0 + reach + 1; ++k) {
    const double z = (k - centre) * inv_sigma_bins;
    (*h)[((k % n_bins_) + n_bins_) % n_bins_] += weight * std::exp(-0.5 * z * z);
  }
}

void MainDirectionEstimator::histogram(const std::vector<LineSegment>& lines, double rotation,
                                       std::vector<double>* out) const {
  out->assign(n_bins_, 0.0);
  for (const LineSegment& l : lines) {
    const double length = l.length();
    if (length < params_.min_line_length) continue;
    addBump(l.alpha + rotation, length, out);
  }
}

HeadingCorrection MainDirectionEstimator::estimate(const std::vector<LineSegment>& lines,
                                                   const Pose2& base_in_map) {
  HeadingCorrection result;
  histogram(lines, base_in_map.yaw, &scan_hist_);
  for (const LineSegment& l : lines) {
    if (l.length() >= params_.min_line_length) result.scan_length += l.length();
  }
  // The map's lines near the position (all of them with map_radius <= 0).
  near_.clear();
  const Eigen::Vector2d here(base_in_map.x, base_in_map.y);
  for (const LineSegment& l : map_.lines()) {
    if (params_.map_radius <= 0.0 || SegmentDistance(here, l.start, l.end) <= params_.map_radius) {
      near_.push_back(l);
    }
  }
  histogram(near_, 0.0, &map_hist_);
  for (const LineSegment& l : near_) {
    if (l.length() >= params_.min_line_length) result.map_length += l.length();
  }
  double e_scan = 0.0, e_map = 0.0;
  for (int k = 0; k < n_bins_; ++k) {
    e_scan += scan_hist_[k] * scan_hist_[k];
    e_map += map_hist_[k] * map_hist_[k];
  }
  if (!(e_scan > 0.0 && e_map > 0.0)) return result;

  // corr(s) = sum_k scan[k] map[k + s]: the map is the scan turned by s bins.
  const double bin = params_.period / n_bins_;
  const int max_shift = std::min(n_bins_ / 2 - 1, static_cast<int>(std::floor(params_.max_offset / bin)));
  // Only the scan's non-zero bins (a few bumps' worth of the histogram):
  // a zero bin adds +0 (the map's bins are finite and >= 0), so skipping
  // it leaves every sum as the full loop's, bit for bit.
  scan_nonzero_.clear();
  for (int k = 0; k < n_bins_; ++k) {
    if (scan_hist_[k] != 0.0) scan_nonzero_.push_back(k);
  }
  correlation_.assign(2 * max_shift + 1, 0.0);
  for (int s = -max_shift; s <= max_shift; ++s) {
    double sum = 0.0;
    const int shift = (s % n_bins_ + n_bins_) % n_bins_;
    for (const int k : scan_nonzero_) {
      int j = k + shift;
      if (j >= n_bins_) j -= n_bins_;
      sum += scan_hist_[k] * map_hist_[j];
    }
    correlation_[s + max_shift] = sum;
  }
  const int best = static_cast<int>(std::max_element(correlation_.begin(), correlation_.end()) - correlation_.begin());
  double shift = best - max_shift;
  if (best > 0 && best + 1 < static_cast<int>(correlation_.size())) {
    const double a = correlation_[best - 1], b = correlation_[best], c = correlation_[best + 1];
    const double curvature = a - 2.0 * b + c;
    if (curvature < 0.0) shift += 0.5 * (a - c) / curvature;
  }
  result.offset = shift * bin;
  result.confidence = correlation_[best] / std::sqrt(e_scan * e_map);
  // The other peaks: local maxima of the correlation far enough from the best.
  const int separation = std::max(2, static_cast<int>(std::ceil(4.0 * params_.smoothing_sigma / bin)));
  const int n_corr = static_cast<int>(correlation_.size());
  double second = 0.0;
  for (int s = 0; s < n_corr; ++s) {
    if (std::abs(s - best) < separation) continue;
    const bool left_ok = s == 0 || correlation_[s] >= correlation_[s - 1];
    const bool right_ok = s + 1 == n_corr || correlation_[s] >= correlation_[s + 1];
    if (left_ok && right_ok) second = std::max(second, correlation_[s]);
  }
  result.second_peak = correlation_[best] > 0.0 ? second / correlation_[best] : 0.0;
  // The map's clarity: its histogram's mass near its own peak.
  {
    const int peak = static_cast<int>(std::max_element(map_hist_.begin(), map_hist_.end()) - map_hist_.begin());
    const int reach = static_cast<int>(std::ceil(3.0 * params_.smoothing_sigma / bin));
    double near_peak = 0.0, total = 0.0;
    for (int k = 0; k < n_bins_; ++k) total += map_hist_[k];
    for (int d = -reach; d <= reach; ++d) near_peak += map_hist_[((peak + d) % n_bins_ + n_bins_) % n_bins_];
    result.map_clarity = total > 0.0 ? std::min(1.0, near_peak / total) : 0.0;
  }
  // A maximum on the window's edge is not a peak: the error is larger than searched.
  const bool interior = best > 0 && best + 1 < static_cast<int>(correlation_.size());
  result.valid = interior && result.confidence >= params_.min_confidence &&
                 result.scan_length >= params_.min_scan_length;
  return result;
}

}  // namespace tag_amcl
