#include "tag_amcl/filter/beam_model.h"

#include <algorithm>
#include <cmath>

namespace tag_amcl {

BeamModel::BeamModel(const LaserModelParams& params, const OccupancyMap& map,
                     const LikelihoodField& field)
    : params_(params), map_(map), field_(field) {}

double BeamModel::castRay(double x, double y, double angle, double max_range) const {
  // March in the grid frame (cells of size res from the map's origin).
  const Pose2 start_in_grid = map_.origin().inverse() * Pose2(x, y, angle);
  const double c = std::cos(start_in_grid.yaw), s = std::sin(start_in_grid.yaw);
  const double res = map_.resolution();
  const double extent_x = map_.width() * res, extent_y = map_.height() * res;
  double travelled = 0.0;
  while (travelled < max_range) {
    const double gx = start_in_grid.x + c * travelled, gy = start_in_grid.y + s * travelled;
    const int i = static_cast<int>(std::floor(gx / res)), j = static_cast<int>(std::floor(gy / res));
    // Leaving the map counts as a hit, as amcl's map_calc_range.
    if (!map_.inBounds(i, j)) return std::min(travelled, max_range);
    if (!map_.isFree(i, j)) return travelled;
    // The field is the distance between cell centres: an obstacle's edge can
    // be up to half a diagonal closer, so step a little short of it; never
    // step over the map's edge either.
    const double clearance = field_.distance(i, j) - 0.75 * res;
    const double to_edge = std::min(std::min(gx, extent_x - gx), std::min(gy, extent_y - gy));
    travelled += std::max(std::min(clearance, to_edge), 0.5 * res);
  }
  return max_range;
}

void BeamModel::computeLogLikelihood(const SelectedBeams& beams, const ParticleSet& particles,
                                     double* log_likelihood) {
  const double range_max = beams.range_max;
  const double denominator = 2.0 * params_.sigma_hit * params_.sigma_hit;
  const size_t n = particles.size();
  for (size_t i = 0; i < n; ++i) {
    const Pose2 laser_in_map = particles.pose(i) * beams.laser_in_base;
    double p = 1.0;
    for (size_t b = 0; b < beams.size(); ++b) {
      const double z = beams.range[b];
      const double bearing_in_laser = beams.bearing[b] - beams.laser_in_base.yaw;
      const double expected = castRay(laser_in_map.x, laser_in_map.y,
                                      laser_in_map.yaw + bearing_in_laser, range_max);
      const double diff = z - expected;
      double pz = params_.z_hit * std::exp(-diff * diff / denominator);
      if (diff < 0.0) pz += params_.z_short * params_.lambda_short * std::exp(-params_.lambda_short * z);
      if (beams.is_max_range[b]) pz += params_.z_max;
      else pz += params_.z_rand / range_max;
      p += pz * pz * pz;
    }
    log_likelihood[i] = std::log(p);
  }
}

}  // namespace tag_amcl
