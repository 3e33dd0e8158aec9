#pragma once
// Laser sensor models. Contract shared by every model: given the selected beams
// of one scan (endpoints in base_link) and the particle set (base_link poses
// in the map frame), write each particle's measurement log-likelihood
// log p(z | x_i) (up to a constant common to all particles) into
// `log_likelihood[i]`. The filter multiplies it into the weights.

#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/filter/particle_set.h"
#include "tag_amcl/map/likelihood_field.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

enum class LaserModelType { kLikelihoodField, kLikelihoodFieldProb, kBeam };

struct LaserModelParams {
  // amcl: laser_model_type (likelihood_field | likelihood_field_prob | beam).
  LaserModelType type = LaserModelType::kLikelihoodField;
  BeamSelectionParams beams;   // laser_max_beams, laser_min_range, laser_max_range
  double z_hit = 0.95;         // amcl: laser_z_hit, weight of the Gaussian hit term
  double z_short = 0.1;        // amcl: laser_z_short (beam model)
  double z_max = 0.05;         // amcl: laser_z_max (beam model)
  double z_rand = 0.05;        // amcl: laser_z_rand, weight of the uniform term
  double sigma_hit = 0.2;      // amcl: laser_sigma_hit, m
  double lambda_short = 0.1;   // amcl: laser_lambda_short, 1/m (beam model)
  double likelihood_max_dist = 2.0;  // amcl: laser_likelihood_max_dist, m
  // Beam skipping (likelihood_field_prob only), amcl's do_beamskip & co.
  bool do_beamskip = false;
  double beam_skip_distance = 0.5;        // m
  double beam_skip_threshold = 0.3;       // fraction of particles that must agree
  double beam_skip_error_threshold = 0.9; // fraction of skipped beams that voids skipping
};

bool ParseLaserModelType(const std::string& name, LaserModelType* type);
std::string ToString(LaserModelType type);

std::vector<std::string> ValidateLaserModelParams(const LaserModelParams& params);

class SensorModel {
 public:
  virtual ~SensorModel() = default;
  virtual void computeLogLikelihood(const SelectedBeams& beams, const ParticleSet& particles,
                                    double* log_likelihood) = 0;
  // Whether readings at range_max must be kept by beam selection.
  virtual bool usesMaxRangeReadings() const { return false; }
};

// `field` (and `map`, for the beam model) must outlive the model.
std::unique_ptr<SensorModel> CreateSensorModel(const LaserModelParams& params,
                                               const OccupancyMap& map,
                                               const LikelihoodField& field);

}  // namespace tag_amcl
