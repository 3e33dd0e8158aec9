#include "tag_amcl/filter/likelihood_field_prob_model.h"

#include <algorithm>
#include <cmath>

#include "beam_term_table.h"
#include "endpoint_term_sum.h"

namespace tag_amcl {

LikelihoodFieldProbModel::LikelihoodFieldProbModel(const LaserModelParams& params,
                                                   const LikelihoodField& field)
    : params_(params), field_(field) {}

void LikelihoodFieldProbModel::rebuildTable(double range_max) {
  // pz can reach 0 only with z_rand = 0 far from walls; floor it so one beam
  // cannot veto a particle with -inf.
  internal::BuildBeamTermTable(params_, field_, range_max,
                               [](double pz) { return std::log(std::max(pz, 1e-300)); },
                               &log_term_by_code_);
  table_range_max_ = range_max;
}

void LikelihoodFieldProbModel::computeLogLikelihood(const SelectedBeams& beams,
                                                    const ParticleSet& particles,
                                                    double* log_likelihood) {
  if (beams.range_max != table_range_max_) rebuildTable(beams.range_max);
  const internal::GridView grid(field_);
  const float* table = log_term_by_code_.data();
  const size_t n = particles.size();
  const size_t n_beams = beams.size();

  if (!params_.do_beamskip || n_beams == 0) {
    sums_.resize(n);
    internal::SumEndpointTerms(grid, beams, particles, table, sums_.data());
    for (size_t i = 0; i < n; ++i) log_likelihood[i] = sums_[i];
    return;
  }

  // Beam skipping: first the codes of every (particle, beam), and how many
  // particles explain each beam.
  codes_.resize(n * n_beams);
  explained_count_.assign(n_beams, 0);
  keep_beam_.assign(n_beams, 0);
  const uint16_t near_code =
      static_cast<uint16_t>(std::lround(params_.beam_skip_distance / LikelihoodField::kQuantumMetres));
  for (size_t i = 0; i < n; ++i) {
    uint16_t* row = &codes_[i * n_beams];
    internal::ForEachEndpointCode(grid, beams, particles.pose(i), [&](int b, uint16_t code) {
      row[b] = code;
      explained_count_[b] += code < near_code ? 1 : 0;
    });
  }
  size_t kept = 0;
  for (size_t b = 0; b < n_beams; ++b) {
    if (explained_count_[b] > params_.beam_skip_threshold * static_cast<double>(n)) {
      keep_beam_[b] = 1;
      ++kept;
    }
  }
  // Too many unexplained beams: the filter is probably lost, not the map
  // wrong. Use every beam (amcl's beam_skip_error_threshold).
  const bool use_all = static_cast<double>(n_beams - kept) / n_beams >= params_.beam_skip_error_threshold;
  for (size_t i = 0; i < n; ++i) {
    const uint16_t* row = &codes_[i * n_beams];
    float sum = 0.0f;
    for (size_t b = 0; b < n_beams; ++b) {
      if (use_all || keep_beam_[b]) sum += table[row[b]];
    }
    log_likelihood[i] = sum;
  }
}

}  // namespace tag_amcl
