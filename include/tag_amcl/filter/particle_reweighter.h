#pragma once
// More evidence for the particle filter besides the laser model: the core
// side of tag_amcl's measurement plugins (ros/measurement_model.h wraps it
// for pluginlib). At every filter update the Localizer
//   1. applies the motion model, then asks each reweighter for a heading
//      hint (optional): a measured heading that lets the particles' yaw be
//      drawn around it with a tighter spread than odometry gives;
//   2. applies the laser model, then lets each reweighter multiply its own
//      likelihood into the weights (log space, normalised).
// Implementations keep their own sensor data (images, features) and must
// not allocate in the per-particle loop.

#include <string>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/filter/particle_set.h"

namespace tag_amcl {

// What one update hands the reweighters.
struct ReweightContext {
  double stamp = 0.0;       // s, the scan's time
  const LaserScan* scan = nullptr;  // the update's scan (laser_in_base set)
  Pose2 odom_pose;          // base_link in odom at the scan
  Pose2 estimate;           // the filter's estimate before this update (map frame)
  bool has_estimate = false;
};

// A measured heading offered to the motion sampling. It nudges, never
// replaces (docs/features.md, "Real buildings"): the Localizer redraws the yaw of only a fraction of
// the particles (at most kMaxHeadingHintFraction) from N(yaw, sigma); the
// others keep the motion model's yaw, and the laser model then weighs both
// (a narrow proposal mixed with the motion model's).
struct HeadingHint {
  double yaw = 0.0;       // rad, base_link heading in the map
  double sigma = 0.0;     // rad, standard deviation of the redrawn particles' yaw around it
  double fraction = 0.25; // of the particles redrawn, clamped to [0, kMaxHeadingHintFraction]
  static constexpr double kMaxHeadingHintFraction = 0.5;
};

class ParticleReweighter {
 public:
  virtual ~ParticleReweighter() = default;

  // Called after the motion model, before the laser model. Return true and
  // fill *hint to have hint.fraction of the particles' yaw redrawn from
  // N(hint.yaw, hint.sigma) (positions stay as the motion model put them;
  // the other particles are left alone).
  virtual bool headingHint(const ReweightContext& /*context*/, const ParticleSet& /*particles*/,
                           HeadingHint* /*hint*/) {
    return false;
  }

  // Called after the laser model: multiply this model's likelihood into the
  // weights (and normalise). Return false when it had nothing to add.
  virtual bool reweight(const ReweightContext& context, ParticleSet* particles) = 0;

  // For logs and status ("landmarks").
  virtual std::string name() const = 0;
};

}  // namespace tag_amcl
