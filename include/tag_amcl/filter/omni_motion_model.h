#pragma once
// Omnidirectional (holonomic) odometry model: translation along the direction
// of motion, a strafe across it, and a rotation, each with noise (amcl's omni
// model, alpha5 for the strafe). `corrected` selects amcl's "omni-corrected",
// where the alpha terms are variances with their documented roles (their
// square root is the standard deviation); legacy "omni" uses them as standard
// deviations with alpha1/alpha4 swapped, as amcl does.
// The Robotino is holonomic: omni-corrected is its default.

#include "tag_amcl/filter/motion_model.h"

namespace tag_amcl {

class OmniMotionModel : public MotionModel {
 public:
  OmniMotionModel(const MotionModelParams& params, bool corrected)
      : params_(params), corrected_(corrected) {}
  void apply(const Pose2& odom_before, const Pose2& odom_now, ParticleSet* particles,
             Rng* rng) const override;

 private:
  const MotionModelParams params_;
  const bool corrected_;
};

}  // namespace tag_amcl
