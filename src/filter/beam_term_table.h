#pragma once
// The likelihood-field beam term pz(d) = z_hit·exp(-d²/2σ²) + z_rand/range_max
// tabulated per distance code of a LikelihoodField, each value passed through
// `transform` (cube, log, ...). Internal header (src/ only).

#include <cmath>
#include <vector>

#include "tag_amcl/filter/sensor_model.h"
#include "tag_amcl/map/likelihood_field.h"

namespace tag_amcl {
namespace internal {

template <typename Transform>
void BuildBeamTermTable(const LaserModelParams& params, const LikelihoodField& field,
                        double range_max, Transform&& transform, std::vector<float>* table) {
  const double denominator = 2.0 * params.sigma_hit * params.sigma_hit;
  const double rand_term = range_max > 0.0 ? params.z_rand / range_max : 0.0;
  table->resize(field.maxCode() + 1);
  for (size_t code = 0; code < table->size(); ++code) {
    const double d = code * LikelihoodField::kQuantumMetres;
    const double pz = params.z_hit * std::exp(-d * d / denominator) + rand_term;
    (*table)[code] = static_cast<float>(transform(pz));
  }
}

}  // namespace internal
}  // namespace tag_amcl
