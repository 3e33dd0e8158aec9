#include "tag_amcl/sim/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tag_amcl {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

float Grey(const Rgb& c) { return 0.299f * c[0] + 0.587f * c[1] + 0.114f * c[2]; }

}  // namespace

SceneRenderer::SceneRenderer(const World& world, int width, int height,
                             const std::vector<Eigen::Vector3f>& corner_rays,
                             const Eigen::Vector3d& viewpoint_in_base, const SceneRenderParams& params)
    : width_(width), height_(height), params_(params), viewpoint_in_base_(viewpoint_in_base) {
  const size_t n_corners = static_cast<size_t>(width + 1) * (height + 1);
  if (width <= 0 || height <= 0 || corner_rays.size() != n_corners) {
    throw std::invalid_argument("SceneRenderer: corner_rays must hold (width+1)*(height+1) rays");
  }
  if (!(params.bin_step > 0.0)) throw std::invalid_argument("SceneRenderer: bin_step must be > 0");
  if (params.edge_samples < 1 || params.edge_samples > 16) {
    throw std::invalid_argument("SceneRenderer: edge_samples must be in 1..16");
  }
  const OccupancyMap& map = world.map();
  caster_ = GridRayCaster(map.width(), map.height(), map.resolution(), map.origin(), world.cellLabels());
  wall_height_ = static_cast<float>(world.wallHeight());

  const WorldParams& wp = world.params();
  const LightingParams& l = wp.lighting;
  light_ = Shading(l);
  const float up_light = light_.ambient + light_.diffuse * (0.5f + 0.5f * light_.dir[2]);
  const float down_light = light_.ambient + light_.diffuse * (0.5f - 0.5f * light_.dir[2]);
  for (const WorldMaterial& m : world.materials()) {
    Material out;
    out.height = static_cast<float>(m.height);
    out.paint_height = static_cast<float>(m.paint_height);
    for (int c = 0; c < 3; ++c) {
      out.color[c] = m.color[c];
      out.color_above[c] = m.color_above[c];
      out.top_color[c] = m.color[c] * up_light;
    }
    out.grey = Grey(m.color);
    out.grey_above = Grey(m.color_above);
    out.top_grey = Grey(m.color) * up_light;
    materials_.push_back(out);
  }
  for (int c = 0; c < 3; ++c) {
    floor_color_[c] = wp.floor_color[c] * up_light;
    ceiling_color_[c] = wp.ceiling_color[c] * down_light;
    background_[c] = wp.background_color[c];
  }
  floor_grey_ = Grey(wp.floor_color) * up_light;
  ceiling_grey_ = Grey(wp.ceiling_color) * down_light;
  background_grey_ = Grey(wp.background_color);

  // Azimuth and slope of every corner ray; the bins span the azimuths used
  // (around their mean direction), or the whole circle.
  std::vector<double> az(n_corners, 0.0);
  corner_slope_.assign(n_corners, kNaN);
  corner_bin_.assign(n_corners, kNaN);
  double sum_c = 0.0, sum_s = 0.0;
  size_t valid = 0;
  max_slope_ = -kInf;
  for (size_t k = 0; k < n_corners; ++k) {
    const Eigen::Vector3f& r = corner_rays[k];
    if (!r.allFinite()) continue;
    const double h = std::hypot(r.x(), r.y());
    az[k] = std::atan2(r.y(), r.x());
    corner_slope_[k] = static_cast<float>(h > 1e-6 ? r.z() / h : (r.z() > 0 ? 1e6 : -1e6));
    max_slope_ = std::max(max_slope_, corner_slope_[k]);
    sum_c += std::cos(az[k]);
    sum_s += std::sin(az[k]);
    ++valid;
  }
  if (valid == 0) throw std::invalid_argument("SceneRenderer: no corner has a ray");
  bin_step_ = params.bin_step;
  const double mean = std::atan2(sum_s, sum_c);
  double lo = kInf, hi = -kInf;
  for (size_t k = 0; k < n_corners; ++k) {
    if (std::isnan(corner_slope_[k])) continue;
    const double rel = NormalizeAngle(az[k] - mean);
    lo = std::min(lo, rel);
    hi = std::max(hi, rel);
  }
  full_circle_ = std::hypot(sum_c, sum_s) < 0.5 * valid || hi - lo > 1.8 * M_PI;
  if (full_circle_) {
    bins_ = static_cast<int>(std::ceil(2.0 * M_PI / bin_step_));
    bin_step_ = 2.0 * M_PI / bins_;
    bin_first_ = -M_PI;
  } else {
    bins_ = static_cast<int>(std::ceil((hi - lo) / bin_step_)) + 1;
    bin_first_ = mean + lo;
  }
  for (size_t k = 0; k < n_corners; ++k) {
    if (std::isnan(corner_slope_[k])) continue;
    const double rel = full_circle_ ? NormalizeAngle(az[k]) + M_PI : NormalizeAngle(az[k] - mean) - lo;
    corner_bin_[k] = static_cast<float>(rel / bin_step_);
  }
  profile_.resize(bins_);
  corner_dist_.resize(n_corners);
}

void SceneRenderer::castProfile(const Pose2& base_in_map) {
  double vx, vy;
  base_in_map.transformPoint(viewpoint_in_base_.x(), viewpoint_in_base_.y(), &vx, &vy);
  view_z_ = static_cast<float>(viewpoint_in_base_.z());
  const float neutral = light_.ambient + light_.diffuse * 0.5f;
  for (int b = 0; b < bins_; ++b) {
    Bin& bin = profile_[b];
    bin.n_layers = 0;
    bin.has_wall = false;
    const double a = base_in_map.yaw + bin_first_ + b * bin_step_;
    caster_.traverse(vx, vy, std::cos(a), std::sin(a), params_.max_distance,
                     [&](const GridRayHit& h, double exit) {
                       const uint8_t m = static_cast<uint8_t>(h.label - 1);
                       const Material& mat = materials_[m];
                       const float light =
                           (h.normal_x == 0.0 && h.normal_y == 0.0)
                               ? neutral
                               : light_.ambient + light_.diffuse * (0.5f + 0.5f * static_cast<float>(
                                                                      h.normal_x * light_.dir[0] +
                                                                      h.normal_y * light_.dir[1]));
                       const float s = static_cast<float>(h.range);
                       // Full height, or too tall for any of the camera's rays
                       // to pass over: nothing behind it is seen.
                       if (mat.height >= wall_height_ - 1e-4f || view_z_ + s * max_slope_ <= mat.height) {
                         bin.has_wall = true;
                         bin.wall_s = s;
                         bin.wall_light = light;
                         bin.wall_material = m;
                         return false;
                       }
                       if (bin.n_layers > 0) {
                         Layer& last = bin.layers[bin.n_layers - 1];
                         if ((last.material == m && std::fabs(last.s_out - s) < 1e-5f) ||
                             bin.n_layers == kMaxLayers) {
                           last.s_out = static_cast<float>(exit);
                           return true;
                         }
                       }
                       bin.layers[bin.n_layers++] = {s, static_cast<float>(exit), mat.height, light, m};
                       return true;
                     });
  }
}

template <int C>
float SceneRenderer::shade(float bin_coord, float slope, float* out) const {
  int b = static_cast<int>(std::lrint(bin_coord));
  if (full_circle_) {
    b %= bins_;
    if (b < 0) b += bins_;
  } else {
    b = std::min(std::max(b, 0), bins_ - 1);
  }
  const Bin& bin = profile_[b];
  const float zc = view_z_;
  const float s_floor = slope < 0.0f ? zc / -slope : kInf;
  const float s_ceil = slope > 0.0f ? (wall_height_ - zc) / slope : kInf;
  const float s_lim = std::min(s_floor, s_ceil);
  const float* col = nullptr;
  float grey = 0.0f, light = 1.0f, s = 0.0f;
  bool found = false;
  for (int k = 0; k < bin.n_layers && !found; ++k) {
    const Layer& layer = bin.layers[k];
    if (layer.s_in >= s_lim) break;
    const float z = zc + layer.s_in * slope;
    const Material& mat = materials_[layer.material];
    if (z <= layer.height) {
      const bool below = z < mat.paint_height;
      col = below ? mat.color : mat.color_above;
      grey = below ? mat.grey : mat.grey_above;
      light = layer.face_light;
      s = layer.s_in;
      found = true;
    } else if (slope < 0.0f) {
      const float s_top = (layer.height - zc) / slope;
      if (s_top <= layer.s_out) {
        col = mat.top_color;
        grey = mat.top_grey;
        s = s_top;
        found = true;
      }
    }
  }
  if (!found) {
    if (bin.has_wall && bin.wall_s < s_lim) {
      const Material& mat = materials_[bin.wall_material];
      const float z = zc + bin.wall_s * slope;
      const bool below = z < mat.paint_height;
      col = below ? mat.color : mat.color_above;
      grey = below ? mat.grey : mat.grey_above;
      light = bin.wall_light;
      s = bin.wall_s;
    } else if (s_lim < params_.max_distance) {
      const bool floor = s_floor <= s_ceil;
      col = floor ? floor_color_ : ceiling_color_;
      grey = floor ? floor_grey_ : ceiling_grey_;
      s = s_lim;
    } else {
      if (C == 1) out[0] = background_grey_;
      else for (int c = 0; c < C; ++c) out[c] = background_[c];
      return static_cast<float>(params_.max_distance);
    }
  }
  const float d = s * std::sqrt(1.0f + slope * slope);
  const float f = light / (1.0f + d * d * light_.inv_atten2);
  if (C == 1) out[0] = grey * f;
  else for (int c = 0; c < C; ++c) out[c] = col[c] * f;
  return d;
}

template <int C>
void SceneRenderer::renderImpl(float* color, float* depth) {
  const int cw = width_ + 1;
  const size_t n_corners = static_cast<size_t>(cw) * (height_ + 1);
  corner_color_.resize(n_corners * C);
  for (size_t k = 0; k < n_corners; ++k) {
    if (std::isnan(corner_slope_[k])) {
      corner_dist_[k] = kNaN;
      continue;
    }
    corner_dist_[k] = shade<C>(corner_bin_[k], corner_slope_[k], &corner_color_[k * C]);
  }
  const int n = params_.edge_samples;
  const float inv_n2 = 1.0f / static_cast<float>(n * n);
  const float half_bins = 0.5f * bins_;
  int edges = 0;
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const size_t k00 = static_cast<size_t>(v) * cw + u, k10 = k00 + 1, k01 = k00 + cw, k11 = k01 + 1;
      const float d00 = corner_dist_[k00], d10 = corner_dist_[k10], d01 = corner_dist_[k01],
                  d11 = corner_dist_[k11];
      if (std::isnan(d00) || std::isnan(d10) || std::isnan(d01) || std::isnan(d11)) continue;
      const size_t p = static_cast<size_t>(v) * width_ + u;
      const float* c00 = &corner_color_[k00 * C];
      const float* c10 = &corner_color_[k10 * C];
      const float* c01 = &corner_color_[k01 * C];
      const float* c11 = &corner_color_[k11 * C];
      const int probe = C == 1 ? 0 : 1;  // green carries most of the luminance
      const float lo = std::min(std::min(c00[probe], c10[probe]), std::min(c01[probe], c11[probe]));
      const float hi = std::max(std::max(c00[probe], c10[probe]), std::max(c01[probe], c11[probe]));
      float* out = &color[p * C];
      if (hi - lo <= params_.edge_threshold) {
        for (int c = 0; c < C; ++c) out[c] = 0.25f * (c00[c] + c10[c] + c01[c] + c11[c]);
        depth[p] = std::max(std::max(d00, d10), std::max(d01, d11));
        continue;
      }
      // Across an edge: shade n x n samples inside the pixel, rays
      // interpolated from the corners (bins unwrapped around the circle).
      ++edges;
      const float b00 = corner_bin_[k00];
      auto unwrap = [&](float b) {
        if (!full_circle_) return b;
        if (b - b00 > half_bins) return b - bins_;
        if (b00 - b > half_bins) return b + bins_;
        return b;
      };
      const float b10 = unwrap(corner_bin_[k10]), b01 = unwrap(corner_bin_[k01]),
                  b11 = unwrap(corner_bin_[k11]);
      const float s00 = corner_slope_[k00], s10 = corner_slope_[k10], s01 = corner_slope_[k01],
                  s11 = corner_slope_[k11];
      float acc[3] = {0, 0, 0};
      float dmax = 0.0f;
      for (int j = 0; j < n; ++j) {
        const float fy = (j + 0.5f) / n;
        for (int i = 0; i < n; ++i) {
          const float fx = (i + 0.5f) / n;
          const float w00 = (1 - fx) * (1 - fy), w10 = fx * (1 - fy), w01 = (1 - fx) * fy, w11 = fx * fy;
          float sample[3];
          const float d = shade<C>(w00 * b00 + w10 * b10 + w01 * b01 + w11 * b11,
                                   w00 * s00 + w10 * s10 + w01 * s01 + w11 * s11, sample);
          for (int c = 0; c < C; ++c) acc[c] += sample[c];
          dmax = std::max(dmax, d);
        }
      }
      for (int c = 0; c < C; ++c) out[c] = acc[c] * inv_n2;
      depth[p] = dmax;
    }
  }
  last_edge_pixels_ = edges;
}

void SceneRenderer::render(const Pose2& base_in_map, int channels, float* color, float* depth) {
  castProfile(base_in_map);
  if (channels == 1) renderImpl<1>(color, depth);
  else if (channels == 3) renderImpl<3>(color, depth);
  else throw std::invalid_argument("SceneRenderer: channels must be 1 or 3");
}

}  // namespace tag_amcl
