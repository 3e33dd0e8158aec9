#include "tag_amcl/tags/tag_corner_refiner.h"

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {

std::vector<std::string> ValidateTagCornerRefinerParams(const TagCornerRefinerParams& p) {
  std::vector<std::string> errors;
  const std::string prefix = "corner_refinement.";
  if (p.min_pixels_per_cell < 2 || p.max_pixels_per_cell < p.min_pixels_per_cell) {
    errors.push_back(prefix + "pixels per cell [" + std::to_string(p.min_pixels_per_cell) + ", " +
                     std::to_string(p.max_pixels_per_cell) + "] must satisfy 2 <= min <= max");
  }
  if (!std::isfinite(p.min_edge_px) || p.min_edge_px < 0.0) {
    errors.push_back(prefix + "min_edge_px (" + FormatNumber(p.min_edge_px) + ") must be >= 0");
  }
  if (p.max_iterations < 1) {
    errors.push_back(prefix + "max_iterations (" + std::to_string(p.max_iterations) + ") must be >= 1");
  }
  if (!std::isfinite(p.convergence_px) || p.convergence_px <= 0.0) {
    errors.push_back(prefix + "convergence_px (" + FormatNumber(p.convergence_px) + ") must be > 0");
  }
  if (!std::isfinite(p.template_blur) || p.template_blur <= 0.0) {
    errors.push_back(prefix + "template_blur (" + FormatNumber(p.template_blur) + ") must be > 0");
  }
  if (!std::isfinite(p.min_correlation) || p.min_correlation < -1.0 || p.min_correlation > 1.0) {
    errors.push_back(prefix + "min_correlation (" + FormatNumber(p.min_correlation) + ") must be in [-1, 1]");
  }
  if (!std::isfinite(p.max_corner_shift_px) || p.max_corner_shift_px <= 0.0) {
    errors.push_back(prefix + "max_corner_shift_px (" + FormatNumber(p.max_corner_shift_px) + ") must be > 0");
  }
  return errors;
}

using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;

// Template coordinates: cells, origin at the printed square's centre, x
// right, y down (rows of the printed pattern).
struct TagCornerRefiner::Template {
  struct Sample {
    float x, y;       // template coordinates
    float value;      // blurred template, 0 dark .. 1 light
    Vector8d steepest;  // gradient times the warp's Jacobian at identity
  };
  std::vector<Sample> samples;  // where the template has gradient
  Eigen::LDLT<Matrix8d> hessian;
  double half_extent = 0.0;  // the template spans [-half_extent, half_extent]^2
  double mean = 0.0, variance = 0.0;  // of the samples' values
};

TagCornerRefiner::TagCornerRefiner(const TagCornerRefinerParams& params) : params_(params) {
  ThrowIfInvalid("TagCornerRefiner", ValidateTagCornerRefinerParams(params));
}

TagCornerRefiner::~TagCornerRefiner() = default;
TagCornerRefiner::TagCornerRefiner(TagCornerRefiner&&) noexcept = default;
TagCornerRefiner& TagCornerRefiner::operator=(TagCornerRefiner&&) noexcept = default;

const TagCornerRefiner::Template& TagCornerRefiner::templateFor(const TagPattern& pattern, int ppc, double blur) {
  auto key = std::make_tuple(pattern.family, pattern.id, ppc, static_cast<int>(std::lround(blur * 20.0)));
  blur = std::get<3>(key) / 20.0;
  auto found = templates_.find(key);
  if (found != templates_.end()) return *found->second;

  const int size = pattern.total_width * ppc;
  cv::Mat image(size, size, CV_32F);
  for (int r = 0; r < size; ++r) {
    float* row = image.ptr<float>(r);
    for (int q = 0; q < size; ++q) row[q] = pattern.at(q / ppc, r / ppc) ? 1.0f : 0.0f;
  }
  // Outside the printed square nothing is known: replicate its light ring.
  cv::GaussianBlur(image, image, cv::Size(0, 0), blur, 0, cv::BORDER_REPLICATE);

  auto t = std::make_unique<Template>();
  t->half_extent = pattern.total_width / 2.0;
  Matrix8d hessian = Matrix8d::Zero();
  double sum = 0.0, sum_sq = 0.0;
  // Pixels with less gradient than this (per template pixel) carry nothing.
  constexpr float kMinGradient = 0.02f;
  for (int r = 1; r + 1 < size; ++r) {
    for (int q = 1; q + 1 < size; ++q) {
      // Central differences, per cell (template coordinates).
      const float gx = 0.5f * (image.at<float>(r, q + 1) - image.at<float>(r, q - 1));
      const float gy = 0.5f * (image.at<float>(r + 1, q) - image.at<float>(r - 1, q));
      if (std::hypot(gx, gy) < kMinGradient) continue;
      Template::Sample s;
      s.x = static_cast<float>((q + 0.5) / ppc - t->half_extent);
      s.y = static_cast<float>((r + 0.5) / ppc - t->half_extent);
      s.value = image.at<float>(r, q);
      const double dx = gx * ppc, dy = gy * ppc, x = s.x, y = s.y;
      // d(warp)/dp at identity for H = I + [p1 p3 p5; p2 p4 p6; p7 p8 0].
      s.steepest << dx * x, dy * x, dx * y, dy * y, dx, dy, -(dx * x + dy * y) * x, -(dx * x + dy * y) * y;
      hessian += s.steepest * s.steepest.transpose();
      sum += s.value;
      sum_sq += s.value * s.value;
      t->samples.push_back(s);
    }
  }
  const double n = static_cast<double>(t->samples.size());
  t->mean = sum / n;
  t->variance = sum_sq / n - t->mean * t->mean;
  t->hessian.compute(hessian);
  return *templates_.emplace(key, std::move(t)).first->second;
}

namespace {

bool Refuse(std::string* why_not, const std::string& why) {
  if (why_not) *why_not = why;
  return false;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& h, double x, double y) {
  const Eigen::Vector3d p = h * Eigen::Vector3d(x, y, 1.0);
  return p.head<2>() / p.z();
}

// Bilinear sample of a CV_32F image at (u, v); false outside its pixels.
bool Sample(const cv::Mat& image, double u, double v, float* value) {
  if (!(u >= 0.0 && v >= 0.0 && u < image.cols - 1 && v < image.rows - 1)) return false;
  const int q = static_cast<int>(u), r = static_cast<int>(v);
  const float a = static_cast<float>(u - q), b = static_cast<float>(v - r);
  const float* top = image.ptr<float>(r) + q;
  const float* bottom = image.ptr<float>(r + 1) + q;
  *value = (1 - b) * ((1 - a) * top[0] + a * top[1]) + b * ((1 - a) * bottom[0] + a * bottom[1]);
  return true;
}

}  // namespace

bool TagCornerRefiner::refine(const cv::Mat& gray8, const TagPattern& pattern, const LensDistortion* lens,
                              std::array<Eigen::Vector2d, 4>* corners, std::string* why_not) {
  if (gray8.type() != CV_8UC1) return Refuse(why_not, "image is not 8-bit gray");
  const std::array<Eigen::Vector2d, 4>& raw = *corners;
  double shortest = INFINITY;
  for (int k = 0; k < 4; ++k) {
    if (!raw[k].allFinite()) return Refuse(why_not, "non-finite corner");
    shortest = std::min(shortest, (raw[(k + 1) % 4] - raw[k]).norm());
  }
  if (shortest < params_.min_edge_px) {
    return Refuse(why_not, "tag edge " + FormatNumber(shortest) + " px is below min_edge_px");
  }
  const int ppc = std::clamp(static_cast<int>(std::lround(shortest / pattern.width_at_border)),
                             params_.min_pixels_per_cell, params_.max_pixels_per_cell);
  // Image pixels per template pixel; the image is blurred by template_blur
  // of them, the template by as much plus what the image's own sampling
  // adds: each pixel integrates its area (variance 1/12 px^2), and every
  // bilinear resampling another 1/6 on average (the alignment's, and the
  // undistortion's when there is one). A template sharper than the image
  // fits a black square's rounded corners with a smaller square: far tags
  // read up to 0.3 % too far without this.
  const bool distorted = lens != nullptr && !lens->isPinhole();
  const double scale = shortest / (pattern.width_at_border * ppc);
  const double image_blur = params_.template_blur * scale;
  const double sampling_variance = 1.0 / 12.0 + (distorted ? 2.0 : 1.0) / 6.0;
  const Template& t = templateFor(pattern, ppc, std::sqrt(image_blur * image_blur + sampling_variance) / scale);

  // Corners in ideal pixels K (x, y, 1) of the undistorted normalised
  // coordinates; without distortion these are the raw pixels.
  std::vector<cv::Point2d> ideal(4);
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  if (distorted) {
    for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) K(r, c) = lens->K()(r, c);
    std::vector<cv::Point2d> pixels(4), normalised;
    for (int k = 0; k < 4; ++k) pixels[k] = cv::Point2d(raw[k].x(), raw[k].y());
    if (!lens->undistort(pixels, &normalised)) return Refuse(why_not, "undistortion of a corner failed");
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d q = Apply(K, normalised[k].x, normalised[k].y);
      ideal[k] = cv::Point2d(q.x(), q.y());
    }
  } else {
    for (int k = 0; k < 4; ++k) ideal[k] = cv::Point2d(raw[k].x(), raw[k].y());
  }

  // The warp, template coordinates -> ideal pixels, from the four corners.
  const double half_border = pattern.width_at_border / 2.0;
  std::vector<cv::Point2d> border(4);
  for (int k = 0; k < 4; ++k) {
    border[k] = cv::Point2d((2 * kBorderCornerCell[k][0] - 1) * half_border, (2 * kBorderCornerCell[k][1] - 1) * half_border);
  }
  const cv::Mat initial = cv::findHomography(border, ideal, 0);
  if (initial.empty()) return Refuse(why_not, "degenerate corners");
  Eigen::Matrix3d warp;
  for (int r = 0; r < 3; ++r) for (int c = 0; c < 3; ++c) warp(r, c) = initial.at<double>(r, c);

  // The image around the tag, in ideal pixels (resampled through the lens).
  double u_min = INFINITY, v_min = INFINITY, u_max = -INFINITY, v_max = -INFINITY;
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) {
      const Eigen::Vector2d p = Apply(warp, sx * t.half_extent, sy * t.half_extent);
      u_min = std::min(u_min, p.x()), u_max = std::max(u_max, p.x());
      v_min = std::min(v_min, p.y()), v_max = std::max(v_max, p.y());
    }
  }
  const double margin = params_.max_corner_shift_px + 2.0;
  // A degenerate homography (e.g. from a nonsensical camera matrix) puts the
  // tag at infinity or beyond int range: no neighbourhood to cut out.
  const double extent = 4.0 * (gray8.cols + gray8.rows);
  if (!(std::abs(u_min) < extent && std::abs(u_max) < extent && std::abs(v_min) < extent &&
        std::abs(v_max) < extent)) {
    return Refuse(why_not, "tag's neighbourhood is not in the image");
  }
  cv::Rect roi(static_cast<int>(std::floor(u_min - margin)), static_cast<int>(std::floor(v_min - margin)), 0, 0);
  roi.width = static_cast<int>(std::ceil(u_max + margin)) - roi.x + 1;
  roi.height = static_cast<int>(std::ceil(v_max + margin)) - roi.y + 1;
  if (!(roi.width > 0 && roi.height > 0 && static_cast<size_t>(roi.area()) <= gray8.total())) {
    return Refuse(why_not, "tag's neighbourhood is not in the image");
  }
  cv::Mat patch;
  if (distorted) {
    // Where each ideal pixel of the ROI is in the raw image: the lens on a
    // coarse grid of nodes, bilinear in between (the distortion is smooth;
    // projecting every pixel would cost more than the alignment).
    constexpr int kStep = 8;
    const int nodes_u = (roi.width - 1) / kStep + 2, nodes_v = (roi.height - 1) / kStep + 2;
    std::vector<cv::Point3f> rays;
    rays.reserve(static_cast<size_t>(nodes_u) * nodes_v);
    const Eigen::Matrix3d K_inv = K.inverse();
    for (int j = 0; j < nodes_v; ++j) {
      for (int i = 0; i < nodes_u; ++i) {
        const Eigen::Vector2d n = Apply(K_inv, roi.x + i * kStep, roi.y + j * kStep);
        rays.emplace_back(static_cast<float>(n.x()), static_cast<float>(n.y()), 1.0f);
      }
    }
    std::vector<cv::Point2f> nodes;
    lens->project(rays, &nodes);
    cv::Mat map(roi.height, roi.width, CV_32FC2);
    for (int r = 0; r < roi.height; ++r) {
      const int j = r / kStep;
      const float b = static_cast<float>(r - j * kStep) / kStep;
      cv::Point2f* row = map.ptr<cv::Point2f>(r);
      for (int q = 0; q < roi.width; ++q) {
        const int i = q / kStep;
        const float a = static_cast<float>(q - i * kStep) / kStep;
        const cv::Point2f* top = &nodes[static_cast<size_t>(j) * nodes_u + i];
        const cv::Point2f* bottom = top + nodes_u;
        row[q] = (1 - b) * ((1 - a) * top[0] + a * top[1]) + b * ((1 - a) * bottom[0] + a * bottom[1]);
      }
    }
    for (const cv::Point2f& s : nodes) {
      if (!(s.x >= 0 && s.y >= 0 && s.x <= gray8.cols - 1 && s.y <= gray8.rows - 1)) {
        return Refuse(why_not, "tag's neighbourhood is not in the image");
      }
    }
    cv::remap(gray8, patch, map, cv::noArray(), cv::INTER_LINEAR);
    patch.convertTo(patch, CV_32F);
  } else {
    if (roi != (roi & cv::Rect(0, 0, gray8.cols, gray8.rows))) {
      return Refuse(why_not, "tag's neighbourhood is not in the image");
    }
    gray8(roi).convertTo(patch, CV_32F);
  }
  // The same blur on the image (in its pixels: one template pixel is
  // shortest / (width_at_border * ppc) of them), so that the two differ by
  // the camera's own blur only: a blurred template against a sharp image
  // rounds the pattern's corners differently and biases the fit.
  cv::GaussianBlur(patch, patch, cv::Size(0, 0), image_blur, 0, cv::BORDER_REPLICATE);
  const Eigen::Matrix3d to_patch = (Eigen::Matrix3d() << 1, 0, -roi.x, 0, 1, -roi.y, 0, 0, 1).finished();

  std::vector<float> values(t.samples.size());
  double correlation = 0.0;
  bool converged = false;
  for (int iteration = 0; iteration < params_.max_iterations; ++iteration) {
    const Eigen::Matrix3d w = to_patch * warp;
    double sum = 0.0, sum_sq = 0.0, sum_cross = 0.0;
    for (size_t i = 0; i < t.samples.size(); ++i) {
      const Template::Sample& s = t.samples[i];
      const Eigen::Vector2d p = Apply(w, s.x, s.y);
      if (!Sample(patch, p.x(), p.y(), &values[i])) return Refuse(why_not, "the alignment left the image");
      sum += values[i];
      sum_sq += values[i] * values[i];
      sum_cross += values[i] * s.value;
    }
    // The image's gain and offset against the template (least squares).
    const double n = static_cast<double>(t.samples.size());
    const double mean = sum / n;
    const double variance = sum_sq / n - mean * mean;
    const double covariance = sum_cross / n - mean * t.mean;
    correlation = variance > 0.0 ? covariance / std::sqrt(variance * t.variance) : 0.0;
    if (!(correlation >= params_.min_correlation)) {
      return Refuse(why_not, "pattern correlation " + FormatNumber(correlation) + " below min_correlation");
    }
    const double gain = covariance / t.variance;
    const double offset = mean - gain * t.mean;
    Vector8d b = Vector8d::Zero();
    for (size_t i = 0; i < t.samples.size(); ++i) {
      const double error = (values[i] - offset) / gain - t.samples[i].value;
      b += t.samples[i].steepest * error;
    }
    const Vector8d dp = t.hessian.solve(b);
    Eigen::Matrix3d step;
    step << 1 + dp[0], dp[2], dp[4], dp[1], 1 + dp[3], dp[5], dp[6], dp[7], 1;
    const Eigen::Matrix3d next = warp * step.inverse();
    double motion = 0.0;
    for (const cv::Point2d& c : border) motion = std::max(motion, (Apply(next, c.x, c.y) - Apply(warp, c.x, c.y)).norm());
    warp = next;
    if (!warp.allFinite()) return Refuse(why_not, "the alignment diverged");
    if (motion < params_.convergence_px) {
      converged = true;
      break;
    }
  }
  if (!converged) return Refuse(why_not, "the alignment did not converge");

  std::array<Eigen::Vector2d, 4> out;
  for (int k = 0; k < 4; ++k) out[k] = Apply(warp, border[k].x, border[k].y);
  if (distorted) {
    const Eigen::Matrix3d K_inv = K.inverse();
    std::vector<cv::Point3d> rays;
    for (const Eigen::Vector2d& q : out) {
      const Eigen::Vector2d n = Apply(K_inv, q.x(), q.y());
      rays.emplace_back(n.x(), n.y(), 1.0);
    }
    std::vector<cv::Point2d> pixels;
    lens->project(rays, &pixels);
    for (int k = 0; k < 4; ++k) out[k] = Eigen::Vector2d(pixels[k].x, pixels[k].y);
  }
  for (int k = 0; k < 4; ++k) {
    const double moved = (out[k] - raw[k]).norm();
    if (!out[k].allFinite() || moved > params_.max_corner_shift_px) {
      return Refuse(why_not, "corner " + std::to_string(k) + " would move " + FormatNumber(moved) +
                                 " px (more than max_corner_shift_px)");
    }
  }
  *corners = out;
  return true;
}

}  // namespace tag_amcl
