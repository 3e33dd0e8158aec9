#include "tag_amcl/filter/likelihood_field_model.h"

#include <cmath>

#include "beam_term_table.h"
#include "endpoint_term_sum.h"

namespace tag_amcl {

LikelihoodFieldModel::LikelihoodFieldModel(const LaserModelParams& params,
                                           const LikelihoodField& field)
    : params_(params), field_(field) {}

void LikelihoodFieldModel::rebuildTable(double range_max) {
  internal::BuildBeamTermTable(params_, field_, range_max, [](double pz) { return pz * pz * pz; },
                               &cubed_term_by_code_);
  table_range_max_ = range_max;
}

void LikelihoodFieldModel::computeLogLikelihood(const SelectedBeams& beams,
                                                const ParticleSet& particles,
                                                double* log_likelihood) {
  if (beams.range_max != table_range_max_) rebuildTable(beams.range_max);
  const size_t n = particles.size();
  sums_.resize(n);
  internal::SumEndpointTerms(internal::GridView(field_), beams, particles,
                             cubed_term_by_code_.data(), sums_.data());
  // amcl starts its sum at 1: p = 1 + Σ pz^3.
  for (size_t i = 0; i < n; ++i) log_likelihood[i] = std::log(1.0 + static_cast<double>(sums_[i]));
}

}  // namespace tag_amcl
