#pragma once
// Monte Carlo localization over an occupancy map (Thrun et al., Probabilistic
// Robotics ch. 8): motion update, measurement update, KLD-adaptive systematic
// resampling, augmented-MCL recovery (table 8.3) and the cluster estimate.
// No ROS, no threads; randomness from the injected Rng.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/free_space_sampler.h"
#include "tag_amcl/filter/motion_model.h"
#include "tag_amcl/filter/particle_set.h"
#include "tag_amcl/filter/pose_bins.h"
#include "tag_amcl/filter/pose_estimate.h"
#include "tag_amcl/filter/sensor_model.h"

namespace tag_amcl {

struct ParticleFilterParams {
  int min_particles = 100;    // amcl: min_particles
  int max_particles = 5000;   // amcl: max_particles
  double kld_err = 0.01;      // amcl: kld_err
  double kld_z = 0.99;        // amcl: kld_z
  BinSize bin_size;           // KLD / cluster bins (amcl: 0.5 m, 10 deg)
  // Augmented MCL: exponential averages of the mean weight (amcl:
  // recovery_alpha_slow / recovery_alpha_fast; 0 disables recovery).
  double recovery_alpha_slow = 0.0;
  double recovery_alpha_fast = 0.0;
  // Resample only when N_eff < ratio · N (amcl: selective_resampling with 0.5).
  bool selective_resampling = false;
  double selective_resampling_ratio = 0.5;
};

std::vector<std::string> ValidateParticleFilterParams(const ParticleFilterParams& params);

class ParticleFilter {
 public:
  // `map` must outlive the filter (free cells for global localization and
  // recovery).
  ParticleFilter(const ParticleFilterParams& params, const OccupancyMap& map, Rng* rng);

  // max_particles (or n) samples from N(mean, cov) (cov of x, y, yaw).
  void initGaussian(const Pose2& mean, const Eigen::Matrix3d& covariance, int n = -1);
  // max_particles samples uniform over the map's free cells. Returns false
  // (and leaves the set unchanged) when the map has no free cell.
  bool initUniform();

  void applyMotion(const MotionModel& model, const Pose2& odom_before, const Pose2& odom_now);
  // Weighs the set by the scan; updates the recovery averages. Returns false
  // when there are no beams to score (weights unchanged).
  bool applyMeasurement(SensorModel* model, const SelectedBeams& beams);
  // Resamples (KLD-adaptive size, recovery injection). With selective
  // resampling on, does nothing when N_eff is high; returns whether it ran.
  bool resample();

  const ParticleSet& particles() const { return particles_; }
  ParticleSet& mutableParticles() { return particles_; }
  // Estimate: clusters, heaviest first (empty set -> empty vector).
  std::vector<PoseCluster> clusters();
  ParticleSpread spread() const { return ComputeSpread(particles_); }

  // Caps KLD resampling below max_particles (0: no cap): a set seeded from
  // tags stays as small as it was drawn, whatever the map's area.
  void setParticleCeiling(int ceiling) { particle_ceiling_ = ceiling; }
  int particleCeiling() const { return particle_ceiling_; }

  double wSlow() const { return w_slow_; }
  double wFast() const { return w_fast_; }
  void resetRecovery() { w_slow_ = w_fast_ = 0.0; }
  const ParticleFilterParams& params() const { return params_; }
  // New bounds and rates from the next update on; the particles stay. The
  // bin size is fixed at construction (bins would have to be rebuilt).
  void setParams(const ParticleFilterParams& params) {
    const BinSize bin_size = params_.bin_size;
    params_ = params;
    params_.bin_size = bin_size;
  }
  bool hasFreeSpace() const { return free_space_.size() > 0; }
  // One pose uniform over the free cells (requires hasFreeSpace()).
  Pose2 sampleFreeSpace() { return free_space_.sample(rng_); }

 private:
  ParticleFilterParams params_;
  Rng* rng_;
  FreeSpaceSampler free_space_;
  ParticleSet particles_;
  ParticleSet scratch_;
  std::vector<double> log_likelihood_;
  PoseBins bins_;
  int particle_ceiling_ = 0;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
};

}  // namespace tag_amcl
