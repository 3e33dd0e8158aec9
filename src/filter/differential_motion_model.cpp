#include "tag_amcl/filter/differential_motion_model.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

void DifferentialMotionModel::apply(const Pose2& odom_before, const Pose2& odom_now,
                                    ParticleSet* particles, Rng* rng) const {
  // The motion in odometry coordinates, as amcl computes it.
  const double dx = odom_now.x - odom_before.x;
  const double dy = odom_now.y - odom_before.y;
  const double dyaw = AngleDiff(odom_now.yaw, odom_before.yaw);
  const double trans = std::hypot(dx, dy);
  // Below 1 cm the heading of the motion is noise; treat it as a pure turn.
  const double rot1 = trans < 0.01 ? 0.0 : AngleDiff(std::atan2(dy, dx), odom_before.yaw);
  const double rot2 = AngleDiff(dyaw, rot1);
  // Driving backwards is not a half turn: measure rotations modulo pi.
  const double rot1_noise = std::min(std::fabs(AngleDiff(rot1, 0.0)), std::fabs(AngleDiff(rot1, M_PI)));
  const double rot2_noise = std::min(std::fabs(AngleDiff(rot2, 0.0)), std::fabs(AngleDiff(rot2, M_PI)));

  const MotionModelParams& a = params_;
  double sd_rot1 = a.alpha1 * rot1_noise * rot1_noise + a.alpha2 * trans * trans;
  double sd_trans = a.alpha3 * trans * trans + a.alpha4 * rot1_noise * rot1_noise +
                    a.alpha4 * rot2_noise * rot2_noise;
  double sd_rot2 = a.alpha1 * rot2_noise * rot2_noise + a.alpha2 * trans * trans;
  if (corrected_) {
    sd_rot1 = std::sqrt(sd_rot1);
    sd_trans = std::sqrt(sd_trans);
    sd_rot2 = std::sqrt(sd_rot2);
  }

  double* x = particles->x();
  double* y = particles->y();
  double* yaw = particles->yaw();
  const size_t n = particles->size();
  for (size_t i = 0; i < n; ++i) {
    const double rot1_hat = rot1 - rng->gaussian(sd_rot1);
    const double trans_hat = trans - rng->gaussian(sd_trans);
    const double rot2_hat = rot2 - rng->gaussian(sd_rot2);
    const double heading = yaw[i] + rot1_hat;
    x[i] += trans_hat * std::cos(heading);
    y[i] += trans_hat * std::sin(heading);
    yaw[i] = NormalizeAngle(yaw[i] + rot1_hat + rot2_hat);
  }
}

}  // namespace tag_amcl
