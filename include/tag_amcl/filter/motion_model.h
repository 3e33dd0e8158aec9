#pragma once
// Odometry motion models with ROS amcl's semantics (Thrun, Burgard, Fox,
// "Probabilistic Robotics", table 5.6 for the differential model).
//
// Contract shared by every model: given the robot's odometry pose at the last
// filter update and now (both base_link in the odom frame), move every
// particle by that relative motion plus noise drawn from `rng`. Models are
// stateless apart from their const parameters.

#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/particle_set.h"

namespace tag_amcl {

enum class MotionModelType { kDiff, kOmni, kDiffCorrected, kOmniCorrected };

struct MotionModelParams {
  // amcl: odom_model_type (diff | omni | diff-corrected | omni-corrected).
  MotionModelType type = MotionModelType::kDiffCorrected;
  // Rotation noise from rotation (amcl: odom_alpha1).
  double alpha1 = 0.2;
  // Rotation noise from translation (amcl: odom_alpha2).
  double alpha2 = 0.2;
  // Translation noise from translation (amcl: odom_alpha3).
  double alpha3 = 0.2;
  // Translation noise from rotation (amcl: odom_alpha4).
  double alpha4 = 0.2;
  // Strafe noise from translation, omni models only (amcl: odom_alpha5).
  double alpha5 = 0.2;
};

// Parses amcl's names; returns false for an unknown name.
bool ParseMotionModelType(const std::string& name, MotionModelType* type);
std::string ToString(MotionModelType type);

std::vector<std::string> ValidateMotionModelParams(const MotionModelParams& params);

class MotionModel {
 public:
  virtual ~MotionModel() = default;
  // Moves every particle of `particles` by the odometry motion
  // odom_before -> odom_now, with noise.
  virtual void apply(const Pose2& odom_before, const Pose2& odom_now, ParticleSet* particles,
                     Rng* rng) const = 0;
};

std::unique_ptr<MotionModel> CreateMotionModel(const MotionModelParams& params);

}  // namespace tag_amcl
