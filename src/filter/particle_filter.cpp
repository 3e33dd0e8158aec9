#include "tag_amcl/filter/particle_filter.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "tag_amcl/filter/kld_sampling.h"
#include "tag_amcl/filter/systematic_resampler.h"

namespace tag_amcl {

std::vector<std::string> ValidateParticleFilterParams(const ParticleFilterParams& p) {
  std::vector<std::string> errors;
  if (p.min_particles < 1) {
    errors.push_back("min_particles (" + std::to_string(p.min_particles) + ") must be >= 1");
  }
  if (p.max_particles < p.min_particles) {
    errors.push_back("min_particles (" + std::to_string(p.min_particles) +
                     ") must be <= max_particles (" + std::to_string(p.max_particles) + ")");
  }
  if (p.max_particles > 10000000) {
    errors.push_back("max_particles (" + std::to_string(p.max_particles) + ") must be <= 10000000");
  }
  if (!(p.kld_err > 0.0 && p.kld_err < 1.0)) {
    errors.push_back("kld_err (" + std::to_string(p.kld_err) + ") must be in (0, 1)");
  }
  if (!(p.kld_z > 0.0) || !std::isfinite(p.kld_z)) {
    errors.push_back("kld_z (" + std::to_string(p.kld_z) + ") must be > 0");
  }
  if (!(p.bin_size.xy > 0.0) || !(p.bin_size.yaw > 0.0)) {
    errors.push_back("bin sizes must be > 0");
  }
  if (!(p.recovery_alpha_slow >= 0.0 && p.recovery_alpha_slow <= 1.0)) {
    errors.push_back("recovery_alpha_slow (" + std::to_string(p.recovery_alpha_slow) +
                     ") must be in [0, 1]");
  }
  if (!(p.recovery_alpha_fast >= 0.0 && p.recovery_alpha_fast <= 1.0)) {
    errors.push_back("recovery_alpha_fast (" + std::to_string(p.recovery_alpha_fast) +
                     ") must be in [0, 1]");
  }
  if (p.recovery_alpha_slow > 0.0 && p.recovery_alpha_fast > 0.0 &&
      p.recovery_alpha_fast <= p.recovery_alpha_slow) {
    errors.push_back("recovery_alpha_fast (" + std::to_string(p.recovery_alpha_fast) +
                     ") must be > recovery_alpha_slow (" + std::to_string(p.recovery_alpha_slow) +
                     ")");
  }
  if (!(p.selective_resampling_ratio > 0.0 && p.selective_resampling_ratio <= 1.0)) {
    errors.push_back("selective_resampling_ratio must be in (0, 1]");
  }
  return errors;
}

ParticleFilter::ParticleFilter(const ParticleFilterParams& params, const OccupancyMap& map, Rng* rng)
    : params_(params), rng_(rng), free_space_(map), bins_(params.bin_size) {
  particles_.reserve(params.max_particles);
  scratch_.reserve(params.max_particles);
  log_likelihood_.resize(params.max_particles);
  bins_.reset(params.max_particles);
}

void ParticleFilter::initGaussian(const Pose2& mean, const Eigen::Matrix3d& covariance, int n) {
  const int count = n > 0 ? n : params_.max_particles;
  particle_ceiling_ = 0;
  particles_.resize(count);
  // Square root through the eigen decomposition (as amcl's pf_pdf_gaussian):
  // copes with zero or slightly negative variances on an axis.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(0.5 * (covariance + covariance.transpose()));
  const Eigen::Matrix3d factor =
      eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d z(rng_->gaussian(), rng_->gaussian(), rng_->gaussian());
    const Eigen::Vector3d v = factor * z;
    particles_.setPose(i, Pose2(mean.x + v.x(), mean.y + v.y(), NormalizeAngle(mean.yaw + v.z())));
  }
  particles_.setUniformWeights();
  resetRecovery();
}

bool ParticleFilter::initUniform() {
  if (free_space_.size() == 0) return false;
  particle_ceiling_ = 0;
  particles_.resize(params_.max_particles);
  for (size_t i = 0; i < particles_.size(); ++i) particles_.setPose(i, free_space_.sample(rng_));
  particles_.setUniformWeights();
  resetRecovery();
  return true;
}

void ParticleFilter::applyMotion(const MotionModel& model, const Pose2& odom_before,
                                 const Pose2& odom_now) {
  model.apply(odom_before, odom_now, &particles_, rng_);
}

bool ParticleFilter::applyMeasurement(SensorModel* model, const SelectedBeams& beams) {
  const size_t n = particles_.size();
  if (n == 0 || beams.size() == 0) return false;
  if (log_likelihood_.size() < n) log_likelihood_.resize(n);
  double* ll = log_likelihood_.data();
  model->computeLogLikelihood(beams, particles_, ll);

  // w_i <- w_i · p_i, shifted by the largest log-likelihood so that the
  // product cannot underflow whatever the model's scale.
  double max_ll = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(ll[i])) max_ll = std::max(max_ll, ll[i]);
  }
  double* w = particles_.weight();
  if (!std::isfinite(max_ll)) {
    // No particle is supported by the scan: nothing to learn from it.
    particles_.setUniformWeights();
    return true;
  }
  double shifted_total = 0.0;
  for (size_t i = 0; i < n; ++i) {
    w[i] *= std::isfinite(ll[i]) ? std::exp(ll[i] - max_ll) : 0.0;
    shifted_total += w[i];
  }
  if (!(shifted_total > 0.0)) {
    particles_.setUniformWeights();
    return true;
  }
  // Average measurement likelihood Σ w_i p_i for augmented MCL (weights were
  // normalised). amcl divides this by N once more, which makes w_fast/w_slow
  // drop whenever KLD sampling grows the set and injects random particles
  // into a healthy filter; the plain weighted average does not.
  const double w_avg = std::exp(max_ll) * shifted_total;
  if (params_.recovery_alpha_slow > 0.0 || params_.recovery_alpha_fast > 0.0) {
    if (std::isfinite(w_avg)) {
      w_slow_ = w_slow_ == 0.0 ? w_avg : w_slow_ + params_.recovery_alpha_slow * (w_avg - w_slow_);
      w_fast_ = w_fast_ == 0.0 ? w_avg : w_fast_ + params_.recovery_alpha_fast * (w_avg - w_fast_);
    }
  }
  const double inv = 1.0 / shifted_total;
  for (size_t i = 0; i < n; ++i) w[i] *= inv;
  return true;
}

bool ParticleFilter::resample() {
  const size_t n = particles_.size();
  if (n == 0) return false;
  if (params_.selective_resampling &&
      EffectiveSampleSize(particles_) >= params_.selective_resampling_ratio * n) {
    return false;
  }
  // Probability of a random particle (augmented MCL).
  double p_random = 0.0;
  if (w_slow_ > 0.0 && free_space_.size() > 0) p_random = std::max(0.0, 1.0 - w_fast_ / w_slow_);

  // KLD size: count the bins of a systematic resample of the current size,
  // take the bound for that many bins, and resample again at that size while
  // the bound still moves (at most three passes, each O(N)).
  const double offset = rng_->uniform();
  const int max_particles = particle_ceiling_ > 0 ? std::min(particle_ceiling_, params_.max_particles)
                                                  : params_.max_particles;
  const int min_particles = std::min(params_.min_particles, max_particles);
  size_t target = n;
  if (min_particles == max_particles) {
    // Fixed size: the bound is clamped to it anyway, so skip the bin count.
    target = static_cast<size_t>(max_particles);
    SystematicResample(particles_, target, offset, &scratch_);
  }
  for (int pass = 0; pass < 3 && min_particles != max_particles; ++pass) {
    SystematicResample(particles_, target, offset, &scratch_);
    bins_.reset(target);
    for (size_t i = 0; i < target; ++i) bins_.insert(scratch_.x()[i], scratch_.y()[i], scratch_.yaw()[i]);
    const size_t bound = static_cast<size_t>(KldSampleBound(
        bins_.count(), params_.kld_err, params_.kld_z, min_particles, max_particles));
    if (bound == target) break;
    // Shrinking never needs a recount: fewer samples cannot occupy more bins.
    if (bound < target) {
      target = bound;
      SystematicResample(particles_, target, offset, &scratch_);
      break;
    }
    target = bound;
    if (pass == 2) SystematicResample(particles_, target, offset, &scratch_);
  }

  if (p_random > 0.0) {
    for (size_t i = 0; i < scratch_.size(); ++i) {
      if (rng_->uniform() < p_random) scratch_.setPose(i, free_space_.sample(rng_));
    }
    // amcl resets the averages once it injects, so recovery is a burst.
    resetRecovery();
  }
  particles_.swap(scratch_);
  particles_.setUniformWeights();
  return true;
}

std::vector<PoseCluster> ParticleFilter::clusters() { return ComputeClusters(particles_, &bins_); }

}  // namespace tag_amcl
