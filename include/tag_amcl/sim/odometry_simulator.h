#pragma once
// Simulated Robotino odometry: the true body motion of each odometry period
// turned into what the base controller would integrate, with the two kinds
// of error the second paper stresses (Siemiątkowska §1: "systematic and
// non-systematic"):
//   - non-systematic: either per-wheel slip on the three omni wheels
//     (`wheel` model: the true body motion becomes three wheel rotations,
//     each gets noise whose variance grows with how far it turned, and the
//     forward kinematics turns them back into a body motion), or amcl-style
//     alpha noise on translation / strafe / rotation (`alpha` model);
//   - systematic: a scale error per wheel (wheel model), a translation and a
//     rotation scale, and a heading drift while moving.
// Noise is a random walk (variance proportional to the motion of each
// period), so the result does not depend on the odometry rate.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/sim/robot_path.h"

namespace tag_amcl {

struct OdometrySimParams {
  std::string model = "wheel";  // wheel | alpha | perfect
  double rate = 50.0;           // Hz of odom and odom -> base_link
  double time_offset = 0.0;     // s, stamp of the first message after the start
  std::string frame_id = "odom";
  std::string child_frame_id = "base_link";

  // Robotino drive: three omni wheels 120 degrees apart (radius and
  // distance as openrobotino's OmniDrive defaults, rw = 40 mm, rb = 125 mm).
  double wheel_radius = 0.040;    // m
  double wheel_distance = 0.125;  // m, base centre to wheel contact
  // Where each wheel sits, as the bearing from the base centre (rad); each
  // rolls perpendicular to its bearing.
  std::array<double, 3> wheel_bearings = {{M_PI / 3.0, M_PI, -M_PI / 3.0}};
  // Variance (rad^2) of a wheel's measured rotation per radian it turned
  // (slip of the rollers). 0.001 rad gives a position standard deviation of
  // about 1.5 % of the distance after a metre of straight driving.
  double wheel_slip_variance = 0.001;
  // Measured / true rotation of each wheel (worn or mis-sized wheels).
  std::array<double, 3> wheel_scale = {{1.0, 1.0, 1.0}};

  // alpha model: amcl's alphas with their documented roles (as the
  // localizer's omni-corrected model reads them), as the variance after a
  // 1 m / 1 rad motion, spread as a random walk.
  double alpha1 = 0.005;  // rotation noise from rotation (rad^2 / rad)
  double alpha2 = 0.005;  // rotation noise from translation (rad^2 / m)
  double alpha3 = 0.005;  // translation noise from translation (m^2 / m)
  double alpha4 = 0.005;  // translation and strafe noise from rotation (m^2 / rad)
  double alpha5 = 0.005;  // strafe noise from translation (m^2 / m)

  // Systematic, every model.
  double translation_scale = 1.0;  // reported / true translation
  double rotation_scale = 1.0;     // reported / true rotation
  double yaw_drift_rate = 0.0;     // rad/s added to the heading while moving

  // Diagonal of the pose and twist covariance in nav_msgs/Odometry
  // (x, y, yaw); the Robotino driver publishes fixed values too.
  double pose_variance_xy = 1e-3;
  double pose_variance_yaw = 1e-3;
  double twist_variance_xy = 1e-3;
  double twist_variance_yaw = 1e-3;
};

std::vector<std::string> ValidateOdometrySimParams(const OdometrySimParams& params);

class OdometrySimulator {
 public:
  // Throws std::invalid_argument with the validation messages.
  explicit OdometrySimulator(const OdometrySimParams& params);

  // One odometry period: base_link moved by `true_motion` (in base_link at
  // the period's start) over dt seconds. Returns the reported motion and
  // adds it to pose().
  Pose2 update(const Pose2& true_motion, double dt, Rng* rng);

  // base_link in odom, starting at the identity.
  const Pose2& pose() const { return pose_; }
  // The reported body twist of the last period.
  const BodyTwist& twist() const { return twist_; }
  const OdometrySimParams& params() const { return params_; }

  // Wheel rotations (rad) for a small body motion, and back.
  std::array<double, 3> wheelRotations(const Pose2& motion) const;
  Pose2 bodyMotion(const std::array<double, 3>& wheel_rotations) const;

 private:
  const OdometrySimParams params_;
  Eigen::Matrix3d body_to_wheels_;
  Eigen::Matrix3d wheels_to_body_;
  Pose2 pose_;
  BodyTwist twist_;
};

}  // namespace tag_amcl
