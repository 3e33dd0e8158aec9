#include "tag_amcl/features/vertical_edge_detector.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {
std::vector<std::string> ValidateVerticalEdgeDetectorParams(const VerticalEdgeDetectorParams& p,
                                                            const std::string& prefix) {
  std::vector<std::string> errors;
  RequirePositive(prefix, "azimuth_resolution", p.azimuth_resolution, &errors);
  RequirePositive(prefix, "gradient_threshold", p.gradient_threshold, &errors);
  if (!(p.annulus_margin >= 0.0)) {
    errors.push_back(prefix + "annulus_margin (" + FormatNumber(p.annulus_margin) + ") must be >= 0");
  }
  if (!(p.min_elevation < p.max_elevation)) {
    errors.push_back(prefix + "min_elevation (" + FormatNumber(p.min_elevation) + ") must be < max_elevation (" +
                     FormatNumber(p.max_elevation) + ")");
  }
  if (!(p.max_along_cos > 0.0 && p.max_along_cos <= 1.0)) {
    errors.push_back(prefix + "max_along_cos (" + FormatNumber(p.max_along_cos) + ") must be in (0, 1]");
  }
  if (!(p.peak_window >= p.azimuth_resolution)) {
    errors.push_back(prefix + "peak_window (" + FormatNumber(p.peak_window) + ") must be >= azimuth_resolution (" +
                     FormatNumber(p.azimuth_resolution) + ")");
  }
  if (!(p.min_separation >= p.azimuth_resolution)) {
    errors.push_back(prefix + "min_separation (" + FormatNumber(p.min_separation) +
                     ") must be >= azimuth_resolution (" + FormatNumber(p.azimuth_resolution) + ")");
  }
  if (!(p.min_confidence >= 0.0 && p.min_confidence <= 1.0)) {
    errors.push_back(prefix + "min_confidence (" + FormatNumber(p.min_confidence) + ") must be in [0, 1]");
  }
  if (p.max_edges < 1) errors.push_back(prefix + "max_edges (" + FormatNumber(p.max_edges) + ") must be >= 1");
  return errors;
}

VerticalEdgeDetector::VerticalEdgeDetector(const VerticalEdgeDetectorParams& params,
                                           const OmniCameraModel& model, const Pose2& omnicam_in_base)
    : params_(params), calibration_(model.calibration()), omnicam_in_base_(omnicam_in_base) {
  std::vector<std::string> errors = ValidateVerticalEdgeDetectorParams(params);
  ThrowIfInvalid("", errors);
  const OmniCameraCalibration& c = calibration_;
  const double r_lo = c.r_min + params_.annulus_margin, r_hi = c.r_max - params_.annulus_margin;
  if (!(r_lo < r_hi)) {
    throw std::invalid_argument("edges.annulus_margin (" + FormatNumber(params_.annulus_margin) +
                                ") leaves nothing of the annulus [" + FormatNumber(c.r_min) + ", " + FormatNumber(c.r_max) + "]");
  }
  const int u0 = std::max(0, static_cast<int>(std::floor(c.cx - r_hi)) - 1);
  const int v0 = std::max(0, static_cast<int>(std::floor(c.cy - r_hi)) - 1);
  const int u1 = std::min(c.width - 1, static_cast<int>(std::ceil(c.cx + r_hi)) + 1);
  const int v1 = std::min(c.height - 1, static_cast<int>(std::ceil(c.cy + r_hi)) + 1);
  roi_ = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  n_bins_ = static_cast<int>(std::ceil(2.0 * M_PI / params_.azimuth_resolution));
  radius_lo_ = static_cast<int>(std::floor(r_lo));
  radius_extent_ = static_cast<int>(std::ceil(r_hi)) - radius_lo_ + 1;
  const double sin_lo = std::sin(params_.min_elevation), sin_hi = std::sin(std::min(params_.max_elevation, M_PI / 2));
  for (int v = roi_.y; v < roi_.y + roi_.height; ++v) {
    for (int u = roi_.x; u < roi_.x + roi_.width; ++u) {
      const double r = std::hypot(u - c.cx, v - c.cy);
      if (r < r_lo || r > r_hi) continue;
      Eigen::Vector3d ray;
      if (!model.unproject(u, v, &ray)) continue;
      if (ray.z() < sin_lo || ray.z() > sin_hi) continue;
      // Image direction of the vertical world line through this pixel.
      Eigen::Vector2d up;
      if (!model.project(ray + Eigen::Vector3d(0.0, 0.0, 1e-3), &up)) continue;
      Eigen::Vector2d dir = up - Eigen::Vector2d(u, v);
      if (!(dir.norm() > 0.0)) continue;
      dir.normalize();
      const double azimuth = std::atan2(ray.y(), ray.x());
      PixelEntry e;
      e.offset = (v - roi_.y) * roi_.width + (u - roi_.x);
      e.bin = std::min(n_bins_ - 1, static_cast<int>((azimuth + M_PI) / (2.0 * M_PI) * n_bins_));
      e.radius = static_cast<int>(std::lround(r)) - radius_lo_;
      e.line_u = static_cast<float>(dir.x());
      e.line_v = static_cast<float>(dir.y());
      e.azimuth = static_cast<float>(azimuth);
      table_.push_back(e);
    }
  }
  if (table_.empty()) {
    throw std::invalid_argument("edges: no pixel of the annulus sees elevations in [" +
                                FormatNumber(params_.min_elevation) + ", " + FormatNumber(params_.max_elevation) + "] rad");
  }
  bin_start_.assign(n_bins_ + 1, 0);
  for (const PixelEntry& e : table_) ++bin_start_[e.bin + 1];
  std::partial_sum(bin_start_.begin(), bin_start_.end(), bin_start_.begin());
  by_bin_.resize(table_.size());
  std::vector<int> fill(bin_start_.begin(), bin_start_.end() - 1);
  for (size_t i = 0; i < table_.size(); ++i) by_bin_[fill[table_[i].bin]++] = static_cast<int>(i);
  votes_.assign(table_.size(), 0.0f);
  histogram_.assign(n_bins_, 0.0);
  window_sum_.assign(n_bins_, 0.0);
  covered_.assign(radius_extent_, 0);
}

void VerticalEdgeDetector::detect(const cv::Mat& image, std::vector<VerticalEdgeBearing>* edges) {
  edges->clear();
  if (image.cols != calibration_.width || image.rows != calibration_.height) {
    throw std::invalid_argument("omnicamera image is " + std::to_string(image.cols) + "x" +
                                std::to_string(image.rows) + ", the calibration " +
                                std::to_string(calibration_.width) + "x" + std::to_string(calibration_.height));
  }
  if (image.type() == CV_8UC1) {
    gray_ = image(roi_);
  } else if (image.type() == CV_8UC3) {
    cv::cvtColor(image(roi_), gray_, cv::COLOR_BGR2GRAY);
  } else {
    throw std::invalid_argument("omnicamera image must be mono8 or bgr8 (OpenCV type " +
                                std::to_string(image.type()) + ")");
  }
  cv::Sobel(gray_, grad_u_, CV_16S, 1, 0, 3);
  cv::Sobel(gray_, grad_v_, CV_16S, 0, 1, 3);
  const int16_t* gu = grad_u_.ptr<int16_t>();
  const int16_t* gv = grad_v_.ptr<int16_t>();

  // Vote: thresholded gradient magnitude, across the radial line only.
  std::fill(histogram_.begin(), histogram_.end(), 0.0);
  const float threshold2 = static_cast<float>(params_.gradient_threshold * params_.gradient_threshold);
  const float along2 = static_cast<float>(params_.max_along_cos * params_.max_along_cos);
  for (size_t i = 0; i < table_.size(); ++i) {
    const PixelEntry& e = table_[i];
    const float a = gu[e.offset], b = gv[e.offset];
    const float m2 = a * a + b * b;
    const float along = a * e.line_u + b * e.line_v;
    if (m2 < threshold2 || along * along > along2 * m2) {
      votes_[i] = 0.0f;
      continue;
    }
    votes_[i] = std::sqrt(m2);
    histogram_[e.bin] += votes_[i];
  }

  // Peaks of the accumulator summed over +-peak_window.
  const int w = std::max(0, static_cast<int>(std::lround(params_.peak_window / params_.azimuth_resolution)));
  const int sep = std::max(1, static_cast<int>(std::lround(params_.min_separation / params_.azimuth_resolution)));
  std::vector<double>& window_sum = window_sum_;
  for (int b = 0; b < n_bins_; ++b) {
    double s = 0.0;
    for (int k = -w; k <= w; ++k) s += histogram_[(b + k + n_bins_) % n_bins_];
    window_sum[b] = s;
  }
  std::vector<int>& peaks = peaks_;
  peaks.clear();
  for (int b = 0; b < n_bins_; ++b) {
    if (!(window_sum[b] > 0.0)) continue;
    bool is_max = true;
    for (int k = 1; k <= sep && is_max; ++k) {
      // Ties go to the lower bin, so a flat top gives one peak.
      if (window_sum[(b + k) % n_bins_] > window_sum[b] ||
          window_sum[(b - k + n_bins_) % n_bins_] >= window_sum[b]) {
        is_max = false;
      }
    }
    if (is_max) peaks.push_back(b);
  }
  std::sort(peaks.begin(), peaks.end(), [&](int a, int b) { return window_sum[a] > window_sum[b]; });

  for (int b : peaks) {
    if (static_cast<int>(edges->size()) >= params_.max_edges) break;
    // Support and azimuth of the pixels within the window around the peak.
    std::fill(covered_.begin(), covered_.end(), 0);
    const double centre = -M_PI + (b + 0.5) * 2.0 * M_PI / n_bins_;
    double weight = 0.0, moment = 0.0;
    for (int k = -w; k <= w; ++k) {
      const int q = (b + k + n_bins_) % n_bins_;
      for (int s = bin_start_[q]; s < bin_start_[q + 1]; ++s) {
        const int i = by_bin_[s];
        const PixelEntry& e = table_[i];
        covered_[e.radius] |= 1;  // the band reaches this radius here
        if (votes_[i] <= 0.0f) continue;
        covered_[e.radius] |= 2;  // and an edge pixel is on it
        weight += votes_[i];
        moment += votes_[i] * AngleDiff(e.azimuth, centre);
      }
    }
    int band = 0, hit = 0;
    for (unsigned char f : covered_) {
      band += (f & 1) ? 1 : 0;
      hit += (f & 2) ? 1 : 0;
    }
    if (band == 0 || weight <= 0.0) continue;
    VerticalEdgeBearing edge;
    edge.confidence = static_cast<double>(hit) / band;
    if (edge.confidence < params_.min_confidence) continue;
    edge.azimuth = NormalizeAngle(centre + moment / weight + omnicam_in_base_.yaw);
    edge.strength = weight;
    edges->push_back(edge);
  }
}

}  // namespace tag_amcl
