#include "tag_amcl/filter/motion_model.h"

#include <cmath>

#include "tag_amcl/filter/differential_motion_model.h"
#include "tag_amcl/filter/omni_motion_model.h"

namespace tag_amcl {

bool ParseMotionModelType(const std::string& name, MotionModelType* type) {
  if (name == "diff") *type = MotionModelType::kDiff;
  else if (name == "omni") *type = MotionModelType::kOmni;
  else if (name == "diff-corrected") *type = MotionModelType::kDiffCorrected;
  else if (name == "omni-corrected") *type = MotionModelType::kOmniCorrected;
  else return false;
  return true;
}

std::string ToString(MotionModelType type) {
  switch (type) {
    case MotionModelType::kDiff: return "diff";
    case MotionModelType::kOmni: return "omni";
    case MotionModelType::kDiffCorrected: return "diff-corrected";
    case MotionModelType::kOmniCorrected: return "omni-corrected";
  }
  return "?";
}

std::vector<std::string> ValidateMotionModelParams(const MotionModelParams& p) {
  std::vector<std::string> errors;
  const double alphas[] = {p.alpha1, p.alpha2, p.alpha3, p.alpha4, p.alpha5};
  for (int k = 0; k < 5; ++k) {
    if (!std::isfinite(alphas[k]) || alphas[k] < 0.0) {
      errors.push_back("odom_alpha" + std::to_string(k + 1) + " (" + std::to_string(alphas[k]) +
                       ") must be a finite number >= 0");
    }
  }
  return errors;
}

std::unique_ptr<MotionModel> CreateMotionModel(const MotionModelParams& params) {
  switch (params.type) {
    case MotionModelType::kDiff: return std::make_unique<DifferentialMotionModel>(params, false);
    case MotionModelType::kDiffCorrected:
      return std::make_unique<DifferentialMotionModel>(params, true);
    case MotionModelType::kOmni: return std::make_unique<OmniMotionModel>(params, false);
    case MotionModelType::kOmniCorrected: return std::make_unique<OmniMotionModel>(params, true);
  }
  return nullptr;
}

}  // namespace tag_amcl
