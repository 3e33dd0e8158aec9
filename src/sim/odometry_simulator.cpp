#include "tag_amcl/sim/odometry_simulator.h"

#include <Eigen/Dense>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {

std::vector<std::string> ValidateOdometrySimParams(const OdometrySimParams& p) {
  std::vector<std::string> errors;
  if (p.model != "wheel" && p.model != "alpha" && p.model != "perfect") {
    errors.push_back("sensors.odometry.model '" + p.model + "' must be wheel, alpha or perfect");
  }
  if (!(p.rate > 0.0) || p.rate > 1000.0) {
    errors.push_back("sensors.odometry.rate (" + FormatNumber(p.rate) + ") must be in (0, 1000] Hz");
  }
  if (!(p.wheel_radius > 0.0)) errors.push_back("sensors.odometry.wheel_radius (" + FormatNumber(p.wheel_radius) + ") must be > 0");
  if (!(p.wheel_distance > 0.0)) errors.push_back("sensors.odometry.wheel_distance (" + FormatNumber(p.wheel_distance) + ") must be > 0");
  if (!(p.wheel_slip_variance >= 0.0)) errors.push_back("sensors.odometry.wheel_slip_variance (" + FormatNumber(p.wheel_slip_variance) + ") must be >= 0");
  for (int k = 0; k < 3; ++k) {
    if (!(p.wheel_scale[k] > 0.0)) {
      errors.push_back("sensors.odometry.wheel_scale[" + std::to_string(k) + "] (" +
                       FormatNumber(p.wheel_scale[k]) + ") must be > 0");
    }
  }
  const double alphas[5] = {p.alpha1, p.alpha2, p.alpha3, p.alpha4, p.alpha5};
  for (int k = 0; k < 5; ++k) {
    if (!(alphas[k] >= 0.0)) {
      errors.push_back("sensors.odometry.alpha" + std::to_string(k + 1) + " (" + FormatNumber(alphas[k]) + ") must be >= 0");
    }
  }
  if (!(p.translation_scale > 0.0)) errors.push_back("sensors.odometry.translation_scale (" + FormatNumber(p.translation_scale) + ") must be > 0");
  if (!(p.rotation_scale > 0.0)) errors.push_back("sensors.odometry.rotation_scale (" + FormatNumber(p.rotation_scale) + ") must be > 0");
  if (!std::isfinite(p.yaw_drift_rate)) errors.push_back("sensors.odometry.yaw_drift_rate must be finite");
  if (p.frame_id.empty() || p.child_frame_id.empty()) errors.push_back("sensors.odometry frame ids must not be empty");
  return errors;
}

OdometrySimulator::OdometrySimulator(const OdometrySimParams& params) : params_(params) {
  const std::vector<std::string> errors = ValidateOdometrySimParams(params_);
  ThrowIfInvalid("", errors);
  // Wheel k at bearing g rolls along (-sin g, cos g): its rim moves by the
  // body velocity projected on that direction plus L * w.
  for (int k = 0; k < 3; ++k) {
    const double g = params_.wheel_bearings[k];
    body_to_wheels_.row(k) << -std::sin(g), std::cos(g), params_.wheel_distance;
  }
  body_to_wheels_ /= params_.wheel_radius;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(body_to_wheels_);
  if (!lu.isInvertible()) {
    throw std::invalid_argument("sensors.odometry.wheel_bearings do not span the plane's motions");
  }
  wheels_to_body_ = lu.inverse();
}

std::array<double, 3> OdometrySimulator::wheelRotations(const Pose2& m) const {
  const Eigen::Vector3d w = body_to_wheels_ * Eigen::Vector3d(m.x, m.y, m.yaw);
  return {{w[0], w[1], w[2]}};
}

Pose2 OdometrySimulator::bodyMotion(const std::array<double, 3>& w) const {
  const Eigen::Vector3d b = wheels_to_body_ * Eigen::Vector3d(w[0], w[1], w[2]);
  return {b[0], b[1], b[2]};
}

Pose2 OdometrySimulator::update(const Pose2& true_motion, double dt, Rng* rng) {
  // The controller integrates the wheels as a constant twist over the
  // period; for the small motions of one period this equals the chord.
  Pose2 m = true_motion;
  const double trans = std::hypot(m.x, m.y);
  const double rot = std::fabs(m.yaw);
  const bool moving = trans > 1e-9 || rot > 1e-9;
  if (params_.model == "wheel") {
    std::array<double, 3> w = wheelRotations(m);
    for (int k = 0; k < 3; ++k) {
      w[k] *= params_.wheel_scale[k];
      w[k] += rng->gaussian(std::sqrt(params_.wheel_slip_variance * std::fabs(w[k])));
    }
    m = bodyMotion(w);
  } else if (params_.model == "alpha") {
    const double sd_trans = std::sqrt(params_.alpha3 * trans + params_.alpha4 * rot);
    const double sd_strafe = std::sqrt(params_.alpha5 * trans + params_.alpha4 * rot);
    const double sd_rot = std::sqrt(params_.alpha1 * rot + params_.alpha2 * trans);
    // Along and across the direction of motion (forward when not translating).
    const double bearing = trans > 1e-12 ? std::atan2(m.y, m.x) : 0.0;
    const double c = std::cos(bearing), s = std::sin(bearing);
    const double e_along = rng->gaussian(sd_trans);
    const double e_across = rng->gaussian(sd_strafe);
    m.x += c * e_along - s * e_across;
    m.y += s * e_along + c * e_across;
    m.yaw += rng->gaussian(sd_rot);
  }
  m.x *= params_.translation_scale;
  m.y *= params_.translation_scale;
  m.yaw *= params_.rotation_scale;
  if (moving) m.yaw += params_.yaw_drift_rate * dt;
  m.yaw = NormalizeAngle(m.yaw);
  pose_ = pose_ * m;
  if (dt > 0.0) twist_ = {m.x / dt, m.y / dt, m.yaw / dt};
  return m;
}

}  // namespace tag_amcl
