#pragma once
// ROS amcl's likelihood-field model, score for score (Probabilistic Robotics
// §6.4 with amcl's ad-hoc sum): p = 1 + Σ_beams (z_hit·N(d; 0, σ) + z_rand /
// range_max)^3 with d the distance of the beam endpoint to the nearest
// obstacle (clipped, max outside the map). Readings at range_max are ignored.
//
// The per-beam term depends on d only, so it is tabulated per distance code of
// the LikelihoodField (a few KiB): the hot loop is a transform, one 2-byte
// load and one table load per beam.

#include <vector>

#include "tag_amcl/filter/sensor_model.h"

namespace tag_amcl {

class LikelihoodFieldModel : public SensorModel {
 public:
  LikelihoodFieldModel(const LaserModelParams& params, const LikelihoodField& field);
  void computeLogLikelihood(const SelectedBeams& beams, const ParticleSet& particles,
                            double* log_likelihood) override;

 private:
  void rebuildTable(double range_max);

  const LaserModelParams params_;
  const LikelihoodField& field_;
  std::vector<float> cubed_term_by_code_;  // (z_hit·N + z_rand/range_max)^3
  double table_range_max_ = -1.0;
  std::vector<float> sums_;  // per particle, reused
};

}  // namespace tag_amcl
