#include "tag_amcl/sim/camera_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/sim/fast_gaussian.h"
#include "tag_amcl/sim/pose3.h"
#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {
namespace {

}  // namespace

std::vector<std::string> ValidateCameraRenderParams(const CameraRenderParams& p, const std::string& k) {
  std::vector<std::string> errors;
  if (p.encoding != "mono8" && p.encoding != "bgr8") {
    errors.push_back(k + "encoding '" + p.encoding + "' must be mono8 or bgr8");
  }
  if (p.tag_supersampling < 1 || p.tag_supersampling > 16) {
    errors.push_back(k + "tag_supersampling (" + std::to_string(p.tag_supersampling) + ") must be in 1..16");
  }
  if (p.scene.edge_samples < 1 || p.scene.edge_samples > 16) {
    errors.push_back(k + "edge_samples (" + std::to_string(p.scene.edge_samples) + ") must be in 1..16");
  }
  if (!(p.scene.edge_threshold >= 0.0f)) errors.push_back(k + "edge_threshold must be >= 0");
  if (!(p.gain > 0.0)) errors.push_back(k + "gain (" + FormatNumber(p.gain) + ") must be > 0");
  if (!(p.noise_sigma >= 0.0)) errors.push_back(k + "noise_sigma (" + FormatNumber(p.noise_sigma) + ") must be >= 0");
  if (!(p.tag_white >= 0.0f && p.tag_white <= 255.0f) || !(p.tag_black >= 0.0f && p.tag_black < p.tag_white)) {
    errors.push_back(k + "tag_black (" + FormatNumber(p.tag_black) + ") must be >= 0 and below tag_white (" +
                     FormatNumber(p.tag_white) + ") <= 255");
  }
  if (!(p.motion_blur_exposure >= 0.0) || p.motion_blur_exposure > 0.5) {
    errors.push_back(k + "motion_blur.exposure (" + FormatNumber(p.motion_blur_exposure) + ") must be in [0, 0.5] s");
  }
  if (p.motion_blur_samples < 1 || p.motion_blur_samples > 32) {
    errors.push_back(k + "motion_blur.samples (" + std::to_string(p.motion_blur_samples) + ") must be in 1..32");
  }
  if (!(p.occlusion_tolerance >= 0.0)) errors.push_back(k + "occlusion_tolerance must be >= 0");
  return errors;
}

CameraRenderer::CameraRenderer(const CameraRenderParams& params, const CameraCalibration& calibration,
                               const Eigen::Isometry3d& optical_in_base, const World& world)
    : params_(params),
      calibration_(calibration),
      model_(calibration),
      optical_in_base_(optical_in_base),
      world_(world) {
  std::vector<std::string> errors = ValidateCameraRenderParams(params_);
  for (const std::string& e : ValidateCameraCalibration(calibration_)) errors.push_back("calibration: " + e);
  ThrowIfInvalid("", errors);
  channels_ = params_.encoding == "bgr8" ? 3 : 1;
  const int w = model_.width(), h = model_.height();
  corner_rays_.resize(static_cast<size_t>(w + 1) * (h + 1));
  std::vector<Eigen::Vector3f> base_rays(corner_rays_.size());
  const Eigen::Matrix3d rot = optical_in_base_.linear();
  for (int v = 0; v <= h; ++v) {
    for (int u = 0; u <= w; ++u) {
      Eigen::Vector3d ray;
      const size_t k = static_cast<size_t>(v) * (w + 1) + u;
      // Corner of pixel (u, v) is at (u - 0.5, v - 0.5): pixel centres are integers.
      if (model_.unproject(u - 0.5, v - 0.5, &ray)) {
        corner_rays_[k] = ray.cast<float>();
        base_rays[k] = (rot * ray).cast<float>();
      } else {
        corner_rays_[k] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
        base_rays[k] = corner_rays_[k];
      }
    }
  }
  SceneRenderParams scene = params_.scene;
  if (!(scene.bin_step > 0.0)) scene.bin_step = 0.25 / std::max(model_.fx(), model_.fy());
  scene_ = std::make_unique<SceneRenderer>(world, w, h, base_rays, optical_in_base_.translation(), scene);
  const LightingParams& l = world.params().lighting;
  light_ = Shading(l);
}

void CameraRenderer::renderTags(const Pose2& base_in_map, float* color, const float* depth, int row_begin,
                                int row_end) {
  const int w = model_.width(), h = model_.height(), cw = w + 1;
  const int rb = std::max(0, row_begin), re = row_end < 0 ? h : std::min(h, row_end);
  if (rb >= re) return;
  const int C = channels_;
  const Eigen::Isometry3d map_in_camera = (ToIsometry3(base_in_map) * optical_in_base_).inverse();
  const int n_ss = params_.tag_supersampling;
  const float tol = static_cast<float>(params_.occlusion_tolerance);
  int edges = 0;
  for (const WorldTag& tag : world_.tags()) {
    if (std::find(hidden_tags_.begin(), hidden_tags_.end(), tag.id) != hidden_tags_.end()) continue;
    const Eigen::Isometry3d tag_in_camera = map_in_camera * tag.tag_in_map;
    const Eigen::Vector3d c = tag_in_camera.translation();
    const Eigen::Matrix3d r = tag_in_camera.linear();
    const Eigen::Vector3d normal = r.col(2);
    if (normal.dot(-c) <= 0.0) continue;  // seen from behind
    const TagPattern& pattern = tag.pattern;
    const int n_cells = pattern.total_width;
    const double cell = tag.size / pattern.width_at_border;
    const double half = 0.5 * cell * n_cells;

    // Bounding box from points along the printed square's outline (the
    // distortion bends its edges).
    double u_lo = 1e18, u_hi = -1e18, v_lo = 1e18, v_hi = -1e18;
    int behind = 0;
    constexpr int kSteps = 16;
    for (int e = 0; e < 4; ++e) {
      for (int s = 0; s < kSteps; ++s) {
        const double f = -half + 2.0 * half * s / kSteps;
        const double a = e == 0 ? f : e == 1 ? half : e == 2 ? -f : -half;
        const double b = e == 0 ? -half : e == 1 ? f : e == 2 ? half : -f;
        const Eigen::Vector3d p = c + r * Eigen::Vector3d(a, b, 0.0);
        Eigen::Vector2d px;
        if (p.z() < 0.05 || !model_.project(p, &px)) {
          ++behind;
          continue;
        }
        u_lo = std::min(u_lo, px.x());
        u_hi = std::max(u_hi, px.x());
        v_lo = std::min(v_lo, px.y());
        v_hi = std::max(v_hi, px.y());
      }
    }
    if (behind == 4 * kSteps) continue;  // wholly behind the camera
    // Partly behind (the tag beside the lens): no usable projection, visit
    // every pixel.
    int u0 = 0, u1 = w - 1, v0 = rb, v1 = re - 1;
    if (behind == 0) {
      if (u_hi < -1.0 || v_hi < -1.0 || u_lo > w || v_lo > h) continue;
      u0 = std::max(0, static_cast<int>(std::floor(u_lo)) - 2);
      u1 = std::min(w - 1, static_cast<int>(std::ceil(u_hi)) + 2);
      v0 = std::max(rb, static_cast<int>(std::floor(v_lo)) - 2);
      v1 = std::min(re - 1, static_cast<int>(std::ceil(v_hi)) + 2);
    }
    if (u0 > u1 || v0 > v1) continue;

    const Eigen::Vector3f nf = normal.cast<float>();
    const Eigen::Vector3f cf = c.cast<float>();
    const Eigen::Vector3f xf = r.col(0).cast<float>(), yf = r.col(1).cast<float>();
    const float n_dot_c = nf.dot(cf);
    const float halff = static_cast<float>(half), inv_cell = static_cast<float>(1.0 / cell);
    // Where a ray (any length) meets the tag: its cell (-1 off the tag) and distance.
    auto classify = [&](const Eigen::Vector3f& ray, float* distance) {
      const float denom = nf.dot(ray);
      if (!(denom < 0.0f)) {
        *distance = std::numeric_limits<float>::infinity();
        return -1;
      }
      const float t = n_dot_c / denom;
      const Eigen::Vector3f p = t * ray - cf;
      *distance = t * ray.norm();
      const int col = static_cast<int>(std::floor((xf.dot(p) + halff) * inv_cell));
      const int row = static_cast<int>(std::floor((halff - yf.dot(p)) * inv_cell));
      if (col < 0 || row < 0 || col >= n_cells || row >= n_cells) return -1;
      return row * n_cells + col;
    };
    // Light on the tag: its normal in the map.
    const Eigen::Vector3d n_map = tag.tag_in_map.linear().col(2);
    const float light = light_.ambient + light_.diffuse * (0.5f + 0.5f * static_cast<float>(
                                                              n_map.x() * light_.dir[0] +
                                                              n_map.y() * light_.dir[1] +
                                                              n_map.z() * light_.dir[2]));
    const float white = params_.tag_white * light, black = params_.tag_black * light;
    auto albedo = [&](int cls) { return pattern.cells[cls] ? white : black; };
    auto atten = [&](float d) { return 1.0f / (1.0f + d * d * light_.inv_atten2); };

    const int gw = u1 - u0 + 2;
    classes_.resize(static_cast<size_t>(gw) * (v1 - v0 + 2));
    for (int v = v0; v <= v1 + 1; ++v) {
      for (int u = u0; u <= u1 + 1; ++u) {
        const Eigen::Vector3f& ray = corner_rays_[static_cast<size_t>(v) * cw + u];
        float d;
        classes_[static_cast<size_t>(v - v0) * gw + (u - u0)] = ray.allFinite() ? classify(ray, &d) : -1;
      }
    }
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const int* row0 = &classes_[static_cast<size_t>(v - v0) * gw + (u - u0)];
        const int* row1 = row0 + gw;
        const int k00 = row0[0], k10 = row0[1], k01 = row1[0], k11 = row1[1];
        if (k00 < 0 && k10 < 0 && k01 < 0 && k11 < 0) continue;
        const size_t g00 = static_cast<size_t>(v) * cw + u;
        const Eigen::Vector3f& r00 = corner_rays_[g00];
        const Eigen::Vector3f& r10 = corner_rays_[g00 + 1];
        const Eigen::Vector3f& r01 = corner_rays_[g00 + cw];
        const Eigen::Vector3f& r11 = corner_rays_[g00 + cw + 1];
        const size_t p = static_cast<size_t>(v) * w + u;
        float d_center;
        classify(0.25f * (r00 + r10 + r01 + r11), &d_center);
        if (!(d_center <= depth[p] + tol)) continue;  // something nearer hides the tag
        float* out = &color[p * C];
        if (k00 == k10 && k00 == k01 && k00 == k11) {
          const float value = albedo(k00) * atten(d_center);
          for (int ch = 0; ch < C; ++ch) out[ch] = value;
          continue;
        }
        ++edges;
        float background[3] = {out[0], C == 3 ? out[1] : 0.0f, C == 3 ? out[2] : 0.0f};
        float acc[3] = {0, 0, 0};
        // n x n samples on a sheared grid (n-rooks on the n^2 x n^2 sub-grid):
        // every sample has its own column and row, so an edge parallel to
        // the pixel grid takes n^2 + 1 coverage values, not n + 1 as on a
        // regular grid (which quantised such edges to 1/n px and made the
        // detected range of a far tag jump between a few values).
        const float inv_n2 = 1.0f / (n_ss * n_ss);
        for (int j = 0; j < n_ss; ++j) {
          for (int i = 0; i < n_ss; ++i) {
            const float fx = (n_ss * i + j + 0.5f) * inv_n2;
            const float fy = (n_ss * j + i + 0.5f) * inv_n2;
            const Eigen::Vector3f left = (1 - fy) * r00 + fy * r01;
            const Eigen::Vector3f right = (1 - fy) * r10 + fy * r11;
            float d;
            const int cls = classify((1 - fx) * left + fx * right, &d);
            if (cls < 0) {
              for (int ch = 0; ch < C; ++ch) acc[ch] += background[ch];
            } else {
              const float value = albedo(cls) * atten(d);
              for (int ch = 0; ch < C; ++ch) acc[ch] += value;
            }
          }
        }
        for (int ch = 0; ch < C; ++ch) out[ch] = acc[ch] * inv_n2;
      }
    }
  }
  last_tag_edges_ = edges;
}

void CameraRenderer::render(const std::vector<Pose2>& poses, Rng* rng, cv::Mat* image) {
  if (poses.empty()) throw std::invalid_argument("CameraRenderer::render: no pose");
  const int w = model_.width(), h = model_.height(), C = channels_;
  const size_t n = static_cast<size_t>(w) * h * C;
  color_.assign(n, 0.0f);
  depth_.assign(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
  const float* frame = color_.data();
  if (poses.size() == 1) {
    scene_->render(poses[0], C, color_.data(), depth_.data());
    renderTags(poses[0], color_.data(), depth_.data());
  } else {
    accum_.assign(n, 0.0f);
    for (const Pose2& pose : poses) {
      scene_->render(pose, C, color_.data(), depth_.data());
      renderTags(pose, color_.data(), depth_.data());
      for (size_t k = 0; k < n; ++k) accum_[k] += color_[k];
    }
    const float inv = 1.0f / poses.size();
    for (float& v : accum_) v *= inv;
    frame = accum_.data();
  }
  finish(frame, rng, image);
}

void CameraRenderer::renderRollingShutter(const std::vector<Pose2>& band_poses, Rng* rng, cv::Mat* image) {
  if (band_poses.empty()) throw std::invalid_argument("CameraRenderer::renderRollingShutter: no pose");
  const int w = model_.width(), h = model_.height(), C = channels_;
  color_.assign(static_cast<size_t>(w) * h * C, 0.0f);
  depth_.assign(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
  const int bands = static_cast<int>(band_poses.size());
  scene_->render(band_poses[bands / 2], C, color_.data(), depth_.data());
  int edges = 0;
  for (int b = 0; b < bands; ++b) {
    const int begin = static_cast<int>(static_cast<int64_t>(h) * b / bands);
    const int end = static_cast<int>(static_cast<int64_t>(h) * (b + 1) / bands);
    renderTags(band_poses[b], color_.data(), depth_.data(), begin, end);
    edges += last_tag_edges_;
  }
  last_tag_edges_ = edges;
  finish(color_.data(), rng, image);
}

void CameraRenderer::finish(const float* frame, Rng* rng, cv::Mat* image) const {
  const int w = model_.width(), h = model_.height(), C = channels_;
  image->create(h, w, C == 3 ? CV_8UC3 : CV_8UC1);
  const float gain = static_cast<float>(params_.gain);
  const float sigma = rng ? static_cast<float>(params_.noise_sigma) : 0.0f;
  for (int v = 0; v < h; ++v) {
    uint8_t* row = image->ptr<uint8_t>(v);
    const float* src = frame + static_cast<size_t>(v) * w * C;
    for (int u = 0; u < w; ++u) {
      for (int ch = 0; ch < C; ++ch) {
        // Stored RGB; bgr8 writes blue first.
        float value = gain * src[u * C + (C == 3 ? 2 - ch : 0)];
        if (sigma > 0.0f) value += sigma * FastGaussian(rng);
        const long q = std::lrint(value);
        row[u * C + ch] = static_cast<uint8_t>(q < 0 ? 0 : q > 255 ? 255 : q);
      }
    }
  }
}

}  // namespace tag_amcl
