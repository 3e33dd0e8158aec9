#include "tag_amcl/sim/laser_simulator.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {

std::vector<std::string> ValidateLaserSimParams(const LaserSimParams& p) {
  std::vector<std::string> errors;
  const std::string k = "sensors.laser.";
  if (!(p.rate > 0.0) || p.rate > 200.0) errors.push_back(k + "rate (" + FormatNumber(p.rate) + ") must be in (0, 200] Hz");
  if (p.beams < 1 || p.beams > 100000) errors.push_back(k + "beams (" + std::to_string(p.beams) + ") must be in 1..100000");
  if (!(p.angle_increment > 0.0)) errors.push_back(k + "angle_increment (" + FormatNumber(p.angle_increment) + ") must be > 0");
  if ((p.beams - 1) * p.angle_increment > 2.0 * M_PI + 1e-9) {
    errors.push_back(k + "beams * angle_increment covers more than 360 degrees");
  }
  if (!(p.range_min >= 0.0)) errors.push_back(k + "range_min (" + FormatNumber(p.range_min) + ") must be >= 0");
  if (!(p.range_max > p.range_min)) {
    errors.push_back(k + "range_max (" + FormatNumber(p.range_max) + ") must be > range_min (" + FormatNumber(p.range_min) + ")");
  }
  if (!(p.range_sigma >= 0.0)) errors.push_back(k + "range_sigma (" + FormatNumber(p.range_sigma) + ") must be >= 0");
  if (!(p.range_resolution >= 0.0)) errors.push_back(k + "range_resolution (" + FormatNumber(p.range_resolution) + ") must be >= 0");
  if (!(p.clutter_probability >= 0.0 && p.clutter_probability <= 1.0)) {
    errors.push_back(k + "clutter_probability (" + FormatNumber(p.clutter_probability) + ") must be in [0, 1]");
  }
  if (!(p.dropout_probability >= 0.0 && p.dropout_probability <= 1.0)) {
    errors.push_back(k + "dropout_probability (" + FormatNumber(p.dropout_probability) + ") must be in [0, 1]");
  }
  if (p.no_return != "inf" && p.no_return != "max" && p.no_return != "nan") {
    errors.push_back(k + "no_return '" + p.no_return + "' must be inf, max or nan");
  }
  if (!p.laser_in_base.isFinite()) errors.push_back(k + "mount must be finite numbers");
  const double roll = std::fabs(NormalizeAngle(p.laser_in_base.roll));
  if (std::fabs(p.laser_in_base.pitch) > 1e-6 || (roll > 1e-6 && std::fabs(roll - M_PI) > 1e-6)) {
    errors.push_back(k + "mount must keep the scan horizontal (pitch 0, roll 0 or pi)");
  }
  if (p.frame_id.empty()) errors.push_back(k + "frame_id must not be empty");
  return errors;
}

LaserSimulator::LaserSimulator(const LaserSimParams& params, const World& world, const SceneClutter* clutter)
    : params_(params), clutter_(clutter) {
  const std::vector<std::string> errors = ValidateLaserSimParams(params_);
  ThrowIfInvalid("", errors);
  upside_down_ = std::fabs(NormalizeAngle(params_.laser_in_base.roll)) > M_PI / 2;
  laser_in_base_ = Pose2(params_.laser_in_base.x, params_.laser_in_base.y, params_.laser_in_base.yaw);
  if (params_.no_return == "inf") no_return_value_ = std::numeric_limits<float>::infinity();
  else if (params_.no_return == "nan") no_return_value_ = std::numeric_limits<float>::quiet_NaN();
  else no_return_value_ = static_cast<float>(params_.range_max);
  const OccupancyMap& map = world.map();
  std::vector<uint8_t> solid = world.solidAbove(params_.laser_in_base.z);
  if (clutter_) clutter_->applyStatic(map, &solid);
  caster_ = GridRayCaster(map.width(), map.height(), map.resolution(), map.origin(), std::move(solid));
}

void LaserSimulator::scan(const Pose2& base_in_map, double t, Rng* rng, std::vector<float>* ranges) const {
  const Pose2 laser = base_in_map * laser_in_base_;
  discs_.clear();
  if (clutter_) clutter_->discsAt(t, &discs_);
  const double sign = upside_down_ ? -1.0 : 1.0;  // upside down: beams sweep clockwise seen from above
  ranges->resize(params_.beams);
  for (int k = 0; k < params_.beams; ++k) {
    const double bearing = laser.yaw + sign * (params_.angle_min + k * params_.angle_increment);
    const GridRayHit hit = caster_.cast(laser.x, laser.y, bearing, params_.range_max);
    double r = hit.hit ? hit.range : std::numeric_limits<double>::infinity();
    if (!discs_.empty() && r > 0.0) {
      r = std::min(r, SceneClutter::RangeToDiscs(discs_, laser.x, laser.y, std::cos(bearing), std::sin(bearing)));
    }
    if (rng) {
      // Draw every random number for every beam, so one beam's outcome never
      // shifts the noise of the next (same seed, same scan, any world).
      const double u_drop = rng->uniform();
      const double u_clutter = rng->uniform();
      const double u_short = rng->uniform();
      const double noise = rng->gaussian(params_.range_sigma);
      if (u_drop < params_.dropout_probability) {
        r = std::numeric_limits<double>::infinity();
      } else if (std::isfinite(r)) {
        if (u_clutter < params_.clutter_probability) {
          r = params_.range_min + u_short * (r - params_.range_min);
        } else {
          r += noise;
        }
        if (params_.range_resolution > 0.0) {
          r = std::round(r / params_.range_resolution) * params_.range_resolution;
        }
        if (r < params_.range_min) r = params_.range_min;
      }
    }
    (*ranges)[k] = (std::isfinite(r) && r <= params_.range_max) ? static_cast<float>(r) : no_return_value_;
  }
}

}  // namespace tag_amcl
