#include "tag_amcl/sim/omni_camera_renderer.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/sim/fast_gaussian.h"
#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {
namespace {

}  // namespace

std::vector<std::string> ValidateOmniCameraRenderParams(const OmniCameraRenderParams& p,
                                                        const std::string& k) {
  std::vector<std::string> errors;
  if (p.encoding != "mono8" && p.encoding != "bgr8") {
    errors.push_back(k + "encoding '" + p.encoding + "' must be mono8 or bgr8");
  }
  if (p.scene.edge_samples < 1 || p.scene.edge_samples > 16) {
    errors.push_back(k + "edge_samples (" + std::to_string(p.scene.edge_samples) + ") must be in 1..16");
  }
  if (!(p.gain > 0.0)) errors.push_back(k + "gain (" + FormatNumber(p.gain) + ") must be > 0");
  if (!(p.noise_sigma >= 0.0)) errors.push_back(k + "noise_sigma (" + FormatNumber(p.noise_sigma) + ") must be >= 0");
  return errors;
}

OmniCameraRenderer::OmniCameraRenderer(const OmniCameraRenderParams& params,
                                       const OmniCameraCalibration& calibration,
                                       const Eigen::Isometry3d& omnicam_in_base, const World& world)
    : params_(params), model_(calibration), omnicam_in_base_(omnicam_in_base) {
  const std::vector<std::string> errors = ValidateOmniCameraRenderParams(params_);
  ThrowIfInvalid("", errors);
  channels_ = params_.encoding == "bgr8" ? 3 : 1;
  const int w = calibration.width, h = calibration.height;
  region_.resize(static_cast<size_t>(w) * h);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double r = std::hypot(u - calibration.cx, v - calibration.cy);
      region_[static_cast<size_t>(v) * w + u] = r < calibration.r_min ? 1 : r > calibration.r_max ? 2 : 0;
    }
  }
  // Corner rays of the pixels that touch the annulus (a one-pixel margin so
  // edge pixels have all four corners).
  std::vector<Eigen::Vector3f> rays(static_cast<size_t>(w + 1) * (h + 1),
                                    Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  const Eigen::Matrix3d rot = omnicam_in_base_.linear();
  for (int v = 0; v <= h; ++v) {
    for (int u = 0; u <= w; ++u) {
      const double r = std::hypot(u - 0.5 - calibration.cx, v - 0.5 - calibration.cy);
      if (r < calibration.r_min - 2.0 || r > calibration.r_max + 2.0) continue;
      Eigen::Vector3d ray;
      if (model_.unproject(u - 0.5, v - 0.5, &ray)) {
        rays[static_cast<size_t>(v) * (w + 1) + u] = (rot * ray).cast<float>();
      }
    }
  }
  SceneRenderParams scene = params_.scene;
  if (!(scene.bin_step > 0.0)) scene.bin_step = 0.25 / calibration.r_max;
  scene_ = std::make_unique<SceneRenderer>(world, w, h, rays, omnicam_in_base_.translation(), scene);
}

void OmniCameraRenderer::render(const Pose2& base_in_map, Rng* rng, cv::Mat* image) {
  const OmniCameraCalibration& c = model_.calibration();
  const int w = c.width, h = c.height, C = channels_;
  color_.assign(static_cast<size_t>(w) * h * C, 0.0f);
  depth_.assign(static_cast<size_t>(w) * h, 0.0f);
  scene_->render(base_in_map, C, color_.data(), depth_.data());
  image->create(h, w, C == 3 ? CV_8UC3 : CV_8UC1);
  const float gain = static_cast<float>(params_.gain);
  const float sigma = rng ? static_cast<float>(params_.noise_sigma) : 0.0f;
  for (int v = 0; v < h; ++v) {
    uint8_t* row = image->ptr<uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      const size_t p = static_cast<size_t>(v) * w + u;
      for (int ch = 0; ch < C; ++ch) {
        float value = region_[p] == 1   ? params_.robot_grey
                      : region_[p] == 2 ? params_.rim_grey
                                        : gain * color_[p * C + (C == 3 ? 2 - ch : 0)];
        if (sigma > 0.0f) value += sigma * FastGaussian(rng);
        const long q = std::lrint(value);
        row[u * C + ch] = static_cast<uint8_t>(q < 0 ? 0 : q > 255 ? 255 : q);
      }
    }
  }
}

}  // namespace tag_amcl
