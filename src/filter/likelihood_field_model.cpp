#include "tag_amcl/filter/likelihood_field_model.h"

#include <cmath>

#include "endpoint_term_sum.h"

namespace tag_amcl {

LikelihoodFieldModel::LikelihoodFieldModel(const LaserModelParams& params,
                                           const LikelihoodField& field)
    : params_(params), field_(field) {}

void LikelihoodFieldModel::rebuildTable(double range_max) {
  const double denominator = 2.0 * params_.sigma_hit * params_.sigma_hit;
  const double rand_term = range_max > 0.0 ? params_.z_rand / range_max : 0.0;
  cubed_term_by_code_.resize(field_.maxCode() + 1);
  for (size_t code = 0; code < cubed_term_by_code_.size(); ++code) {
    const double d = code * LikelihoodField::kQuantumMetres;
    const double pz = params_.z_hit * std::exp(-d * d / denominator) + rand_term;
    cubed_term_by_code_[code] = static_cast<float>(pz * pz * pz);
  }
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
