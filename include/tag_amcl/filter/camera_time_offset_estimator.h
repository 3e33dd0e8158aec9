#pragma once
// Estimates the camera's time offset (the correction to add to an image
// stamp to get its exposure time; a USB camera stamped on arrival has a
// negative one, minus its latency) from tag seeds while TRACKING
// (docs/kidnap.md, camera timing).
//
// A seed measured at the exposure time t_e but paired with the odometry at
// t_a = stamp + applied offset is turned by the yaw the robot turned in
// between: its yaw residual against the estimate is
//   r = b + w (theta - applied),
// with w the yaw rate, theta the true offset and b a constant heading bias
// (tag map vs laser map). With z = r + w applied this is the straight line
// z = b + w theta: a least-squares fit of z on w, with exponential
// forgetting (the offset may drift), outlier rejection against the current
// fit, and a minimum excitation (the spread of the yaw rates seen) before
// it reports.

#include <string>
#include <vector>

namespace tag_amcl {

struct CameraTimeOffsetEstimatorParams {
  // Seeds before the estimate reports, and the minimum sum of squared
  // deviations of their yaw rates ((rad/s)^2): e.g. 20 seeds at +-0.5 rad/s.
  int min_samples = 30;
  double min_excitation = 5.0;
  // Effective window of the exponential forgetting (seeds).
  double window = 2000.0;
  // Residuals larger than this are never used (a wrong tag solution).
  double max_yaw_residual = 0.35;  // rad
  // Once reporting: a residual further than this many standard deviations
  // from the fit (and further than outlier_floor) is rejected.
  double outlier_sigmas = 3.5;
  double outlier_floor = 0.02;  // rad
  // After this many rejections in a row the fit starts again.
  int max_rejections_in_row = 30;
  // The estimate is kept within [-max_offset, max_offset].
  double max_offset = 0.5;  // s
};

std::vector<std::string> ValidateCameraTimeOffsetEstimatorParams(const CameraTimeOffsetEstimatorParams& params);

class CameraTimeOffsetEstimator {
 public:
  explicit CameraTimeOffsetEstimator(const CameraTimeOffsetEstimatorParams& params = {});

  // One seed: its yaw residual (seed - estimate, rad), the yaw rate at its
  // stamp (rad/s) and the offset its odometry was looked up with (s).
  // Returns false when the sample was rejected.
  bool add(double yaw_residual, double yaw_rate, double applied_offset);
  void reset();

  // True once min_samples and min_excitation are reached.
  bool reporting() const { return reporting_; }
  double offset() const { return theta_; }       // s (valid once reporting)
  double offsetSigma() const { return sigma_; }  // s, its standard deviation
  double bias() const { return bias_; }          // rad
  double residualSigma() const { return residual_sigma_; }  // rad
  int samples() const { return samples_; }       // accepted since the (re)start
  int rejected() const { return rejected_; }     // rejected since the (re)start

 private:
  void fit();

  CameraTimeOffsetEstimatorParams params_;
  // Forgotten sums: weight, w, w^2, z, w z, z^2.
  double s_ = 0.0, sw_ = 0.0, sww_ = 0.0, sz_ = 0.0, swz_ = 0.0, szz_ = 0.0;
  int samples_ = 0, rejected_ = 0, rejected_in_row_ = 0;
  bool reporting_ = false;
  double theta_ = 0.0, sigma_ = 0.0, bias_ = 0.0, residual_sigma_ = 0.0;
};

}  // namespace tag_amcl
