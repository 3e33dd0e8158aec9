#include "tag_amcl/filter/omni_motion_model.h"

#include <cmath>

namespace tag_amcl {

void OmniMotionModel::apply(const Pose2& odom_before, const Pose2& odom_now,
                            ParticleSet* particles, Rng* rng) const {
  const double dx = odom_now.x - odom_before.x;
  const double dy = odom_now.y - odom_before.y;
  const double rot = AngleDiff(odom_now.yaw, odom_before.yaw);
  const double trans = std::hypot(dx, dy);
  // Direction of the motion relative to the robot's heading at the start.
  const double motion_bearing = AngleDiff(std::atan2(dy, dx), odom_before.yaw);

  const MotionModelParams& a = params_;
  double sd_trans, sd_rot, sd_strafe;
  if (corrected_) {
    // amcl's omni-corrected: the alphas have their documented roles
    // (alpha1 rotation from rotation, alpha4 translation from rotation).
    sd_trans = std::sqrt(a.alpha3 * trans * trans + a.alpha4 * rot * rot);
    sd_rot = std::sqrt(a.alpha1 * rot * rot + a.alpha2 * trans * trans);
    sd_strafe = std::sqrt(a.alpha4 * rot * rot + a.alpha5 * trans * trans);
  } else {
    // amcl's legacy omni: alpha1/alpha4 swapped and variances used as
    // standard deviations.
    sd_trans = a.alpha3 * trans * trans + a.alpha1 * rot * rot;
    sd_rot = a.alpha4 * rot * rot + a.alpha2 * trans * trans;
    sd_strafe = a.alpha1 * rot * rot + a.alpha5 * trans * trans;
  }

  double* x = particles->x();
  double* y = particles->y();
  double* yaw = particles->yaw();
  const size_t n = particles->size();
  for (size_t i = 0; i < n; ++i) {
    const double bearing = motion_bearing + yaw[i];
    const double c = std::cos(bearing), s = std::sin(bearing);
    const double trans_hat = trans + rng->gaussian(sd_trans);
    const double rot_hat = rot + rng->gaussian(sd_rot);
    const double strafe_hat = rng->gaussian(sd_strafe);
    x[i] += trans_hat * c + strafe_hat * s;
    y[i] += trans_hat * s - strafe_hat * c;
    yaw[i] = NormalizeAngle(yaw[i] + rot_hat);
  }
}

}  // namespace tag_amcl
