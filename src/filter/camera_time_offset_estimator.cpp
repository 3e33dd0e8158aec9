#include "tag_amcl/filter/camera_time_offset_estimator.h"

#include <algorithm>
#include <cmath>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

std::vector<std::string> ValidateCameraTimeOffsetEstimatorParams(const CameraTimeOffsetEstimatorParams& p) {
  std::vector<std::string> errors;
  if (p.min_samples < 3) errors.push_back("camera_time_offset min_samples (" + std::to_string(p.min_samples) + ") must be >= 3");
  if (!(p.min_excitation > 0.0)) errors.push_back("camera_time_offset min_excitation (" + FormatNumber(p.min_excitation) + ") must be > 0");
  if (!(p.window >= p.min_samples)) errors.push_back("camera_time_offset window (" + FormatNumber(p.window) + ") must be >= min_samples");
  if (!(p.max_yaw_residual > 0.0)) errors.push_back("camera_time_offset max_yaw_residual (" + FormatNumber(p.max_yaw_residual) + ") must be > 0 rad");
  if (!(p.outlier_sigmas > 0.0) || !(p.outlier_floor >= 0.0)) errors.push_back("camera_time_offset outlier_sigmas must be > 0 and outlier_floor >= 0");
  if (p.max_rejections_in_row < 1) errors.push_back("camera_time_offset max_rejections_in_row must be >= 1");
  if (!(p.max_offset > 0.0)) errors.push_back("camera_time_offset max_offset (" + FormatNumber(p.max_offset) + ") must be > 0 s");
  return errors;
}

CameraTimeOffsetEstimator::CameraTimeOffsetEstimator(const CameraTimeOffsetEstimatorParams& params)
    : params_(params) {}

void CameraTimeOffsetEstimator::reset() {
  s_ = sw_ = sww_ = sz_ = swz_ = szz_ = 0.0;
  samples_ = rejected_ = rejected_in_row_ = 0;
  reporting_ = false;
  theta_ = sigma_ = bias_ = residual_sigma_ = 0.0;
}

bool CameraTimeOffsetEstimator::add(double yaw_residual, double yaw_rate, double applied_offset) {
  if (!std::isfinite(yaw_residual) || !std::isfinite(yaw_rate) || !std::isfinite(applied_offset) ||
      std::fabs(yaw_residual) > params_.max_yaw_residual) {
    ++rejected_;
    return false;
  }
  const double w = yaw_rate, z = yaw_residual + yaw_rate * applied_offset;
  if (reporting_) {
    const double error = z - (bias_ + w * theta_);
    // The fit's own uncertainty at this yaw rate widens the gate too.
    const double gate = std::max(params_.outlier_floor,
                                 params_.outlier_sigmas * std::hypot(residual_sigma_, w * sigma_));
    if (std::fabs(error) > gate) {
      ++rejected_;
      if (++rejected_in_row_ >= params_.max_rejections_in_row) reset();
      return false;
    }
  }
  rejected_in_row_ = 0;
  const double keep = 1.0 - 1.0 / params_.window;
  s_ = keep * s_ + 1.0;
  sw_ = keep * sw_ + w;
  sww_ = keep * sww_ + w * w;
  sz_ = keep * sz_ + z;
  swz_ = keep * swz_ + w * z;
  szz_ = keep * szz_ + z * z;
  ++samples_;
  fit();
  return true;
}

void CameraTimeOffsetEstimator::fit() {
  const double mean_w = sw_ / s_, mean_z = sz_ / s_;
  const double sxx = sww_ - s_ * mean_w * mean_w;  // excitation
  const double sxy = swz_ - s_ * mean_w * mean_z;
  const double syy = szz_ - s_ * mean_z * mean_z;
  if (samples_ < params_.min_samples || !(sxx >= params_.min_excitation)) return;
  const double theta = sxy / sxx;
  const double ss_res = std::max(0.0, syy - theta * sxy);
  const double dof = std::max(1.0, s_ - 2.0);
  residual_sigma_ = std::sqrt(ss_res / dof);
  sigma_ = residual_sigma_ / std::sqrt(sxx);
  theta_ = std::clamp(theta, -params_.max_offset, params_.max_offset);
  bias_ = mean_z - theta_ * mean_w;
  reporting_ = true;
}

}  // namespace tag_amcl
