#include "tag_amcl/filter/sensor_model.h"

#include <cmath>

#include "tag_amcl/filter/beam_model.h"
#include "tag_amcl/filter/likelihood_field_model.h"
#include "tag_amcl/filter/likelihood_field_prob_model.h"

namespace tag_amcl {

bool ParseLaserModelType(const std::string& name, LaserModelType* type) {
  if (name == "likelihood_field") *type = LaserModelType::kLikelihoodField;
  else if (name == "likelihood_field_prob") *type = LaserModelType::kLikelihoodFieldProb;
  else if (name == "beam") *type = LaserModelType::kBeam;
  else return false;
  return true;
}

std::string ToString(LaserModelType type) {
  switch (type) {
    case LaserModelType::kLikelihoodField: return "likelihood_field";
    case LaserModelType::kLikelihoodFieldProb: return "likelihood_field_prob";
    case LaserModelType::kBeam: return "beam";
  }
  return "?";
}

std::vector<std::string> ValidateLaserModelParams(const LaserModelParams& p) {
  std::vector<std::string> errors;
  auto require = [&errors](bool ok, const std::string& name, double value, const char* rule) {
    if (!ok) errors.push_back(name + " (" + std::to_string(value) + ") " + rule);
  };
  require(p.beams.max_beams >= 1, "laser_max_beams", p.beams.max_beams, "must be >= 1");
  require(std::isfinite(p.beams.min_range), "laser_min_range", p.beams.min_range, "must be finite");
  require(std::isfinite(p.beams.max_range), "laser_max_range", p.beams.max_range, "must be finite");
  if (p.beams.min_range > 0.0 && p.beams.max_range > 0.0) {
    require(p.beams.min_range < p.beams.max_range, "laser_min_range", p.beams.min_range,
            "must be < laser_max_range");
  }
  const std::pair<const char*, double> weights[] = {{"laser_z_hit", p.z_hit},
                                                    {"laser_z_short", p.z_short},
                                                    {"laser_z_max", p.z_max},
                                                    {"laser_z_rand", p.z_rand}};
  for (const auto& [name, value] : weights) {
    require(std::isfinite(value) && value >= 0.0 && value <= 1.0, name, value, "must be in [0, 1]");
  }
  require(p.z_hit + p.z_rand > 0.0, "laser_z_hit + laser_z_rand", p.z_hit + p.z_rand, "must be > 0");
  require(std::isfinite(p.sigma_hit) && p.sigma_hit > 0.0, "laser_sigma_hit", p.sigma_hit, "must be > 0");
  require(std::isfinite(p.lambda_short) && p.lambda_short > 0.0, "laser_lambda_short",
          p.lambda_short, "must be > 0");
  require(std::isfinite(p.likelihood_max_dist) && p.likelihood_max_dist > 0.0 &&
              p.likelihood_max_dist <= 65.0,
          "laser_likelihood_max_dist", p.likelihood_max_dist, "must be in (0, 65] m");
  require(p.beam_skip_distance > 0.0, "beam_skip_distance", p.beam_skip_distance, "must be > 0");
  require(p.beam_skip_threshold >= 0.0 && p.beam_skip_threshold <= 1.0, "beam_skip_threshold",
          p.beam_skip_threshold, "must be in [0, 1]");
  require(p.beam_skip_error_threshold >= 0.0 && p.beam_skip_error_threshold <= 1.0,
          "beam_skip_error_threshold", p.beam_skip_error_threshold, "must be in [0, 1]");
  return errors;
}

std::unique_ptr<SensorModel> CreateSensorModel(const LaserModelParams& params,
                                               const OccupancyMap& map,
                                               const LikelihoodField& field) {
  switch (params.type) {
    case LaserModelType::kLikelihoodField:
      return std::make_unique<LikelihoodFieldModel>(params, field);
    case LaserModelType::kLikelihoodFieldProb:
      return std::make_unique<LikelihoodFieldProbModel>(params, field);
    case LaserModelType::kBeam: return std::make_unique<BeamModel>(params, map, field);
  }
  return nullptr;
}

}  // namespace tag_amcl
