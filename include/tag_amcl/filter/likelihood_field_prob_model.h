#pragma once
// ROS amcl's "likelihood_field_prob": the likelihood-field beam term multiplied
// over beams as a true product, kept in log space (Σ log pz), with amcl's
// optional beam skipping: beams that fewer than `beam_skip_threshold` of the
// particles explain (endpoint within `beam_skip_distance` of an obstacle) are
// taken as unmapped obstacles and left out, unless so many are left out
// (`beam_skip_error_threshold`) that the map itself is in doubt.

#include <cstdint>
#include <vector>

#include "tag_amcl/filter/sensor_model.h"

namespace tag_amcl {

class LikelihoodFieldProbModel : public SensorModel {
 public:
  LikelihoodFieldProbModel(const LaserModelParams& params, const LikelihoodField& field);
  void computeLogLikelihood(const SelectedBeams& beams, const ParticleSet& particles,
                            double* log_likelihood) override;

 private:
  void rebuildTable(double range_max);

  const LaserModelParams params_;
  const LikelihoodField& field_;
  std::vector<float> log_term_by_code_;  // log(z_hit·N + z_rand/range_max)
  double table_range_max_ = -1.0;
  // Beam skipping workspace: distance code per (particle, beam).
  std::vector<uint16_t> codes_;
  std::vector<int> explained_count_;
  std::vector<unsigned char> keep_beam_;
  std::vector<float> sums_;  // per particle, reused
};

}  // namespace tag_amcl
