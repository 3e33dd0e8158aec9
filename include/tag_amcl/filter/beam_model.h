#pragma once
// ROS amcl's beam model (Probabilistic Robotics §6.3, with amcl's sum of
// cubes): for each beam the expected range is ray-cast in the map, and
// pz = z_hit·N(z − z*; σ) + z_short·λe^{−λz} (z < z*) + z_max·[z = max] +
// z_rand/max. Ray casting marches on the distance field (sphere tracing),
// stopping at the first occupied or unknown cell as amcl's map_calc_range.

#include "tag_amcl/filter/sensor_model.h"

namespace tag_amcl {

class BeamModel : public SensorModel {
 public:
  BeamModel(const LaserModelParams& params, const OccupancyMap& map, const LikelihoodField& field);
  void computeLogLikelihood(const SelectedBeams& beams, const ParticleSet& particles,
                            double* log_likelihood) override;
  bool usesMaxRangeReadings() const override { return true; }

  // Range from (x, y) along `angle` (map frame) to the first occupied or
  // unknown cell, at most max_range. Public for tests.
  double castRay(double x, double y, double angle, double max_range) const;

 private:
  const LaserModelParams params_;
  const OccupancyMap& map_;
  const LikelihoodField& field_;
};

}  // namespace tag_amcl
