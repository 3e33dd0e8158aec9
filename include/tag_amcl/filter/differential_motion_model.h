#pragma once
// Differential-drive odometry model: rotate, translate, rotate (Probabilistic
// Robotics, table 5.6). `corrected` selects amcl's "diff-corrected": the alpha
// terms are variances and their square root is the noise's standard
// deviation. Without it (amcl's legacy "diff") the variance is used directly as
// a standard deviation, as in amcl; kept for compatibility only.

#include "tag_amcl/filter/motion_model.h"

namespace tag_amcl {

class DifferentialMotionModel : public MotionModel {
 public:
  DifferentialMotionModel(const MotionModelParams& params, bool corrected)
      : params_(params), corrected_(corrected) {}
  void apply(const Pose2& odom_before, const Pose2& odom_now, ParticleSet* particles,
             Rng* rng) const override;

 private:
  const MotionModelParams params_;
  const bool corrected_;
};

}  // namespace tag_amcl
