#pragma once
// A pose measured from AprilTags (tag_localizer_node's tag_seed) as the
// localizer takes it: the robot pose in the map at the image stamp with its
// covariance, and the odometry pose at that stamp, so the seed can be moved
// to the time of the scan it is applied with.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

struct TagSeed {
  Pose2 base_in_map;                                     // at the image stamp
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, yaw)
  Pose2 odom_at_stamp;                                   // base_link in odom at the image stamp
  // The robot's motion from odometry at the time odom_at_stamp was taken
  // (base_link frame), and the offset added to the image stamp for that
  // lookup (camera_time_offset or its estimate, Localizer::cameraTimeOffset).
  bool has_motion = false;
  double vx = 0.0, vy = 0.0;  // m/s
  double yaw_rate = 0.0;      // rad/s
  double applied_time_offset = 0.0;  // s
};

// Sets the seed's motion (has_motion, vx, vy, yaw_rate in base_link) from
// two odometry poses dt > 0 apart around its stamp.
void SetSeedMotion(const Pose2& before, const Pose2& after, double dt, TagSeed* seed);

enum class SeedFusion {
  kNone,      // while tracking, a consistent seed only confirms the estimate
  kReweight,  // ... and multiplies particle weights by the seed's likelihood
};
bool ParseSeedFusion(const std::string& name, SeedFusion* fusion);
std::string ToString(SeedFusion fusion);

struct TagSeedParams {
  bool use_tag_seeds = true;
  // Particles drawn from the seed's Gaussian when it replaces the set, and
  // the ceiling of KLD resampling until the next initial pose or global
  // localization: a fixed number, whatever the map's area.
  int seed_particles = 500;
  // Floors of the seed's standard deviations: a seed is never trusted more
  // than this (tag position noise is not all in the model).
  double seed_min_sigma_xy = 0.02;    // m
  double seed_min_sigma_yaw = 0.0175; // rad (1 deg)
  // A seed is consistent with the estimate while its squared Mahalanobis
  // distance (seed and estimate covariances added) is at most this
  // (chi-square, 3 dof, 99 %: 11.34).
  double seed_consistency_chi2 = 11.34;
  SeedFusion seed_fusion = SeedFusion::kNone;
  // An inconsistent seed this close to the estimate (both limits) is a
  // tracking error, not a kidnap: kidnap_seed_count of them in a row re-seed
  // the set while TRACKING, without declaring KIDNAPPED (clutter pushes a
  // laser-only estimate by decimetres; tags know better). 0: every
  // inconsistent seed counts as kidnap evidence.
  double seed_correction_distance = 0.5;  // m
  double seed_correction_yaw = 0.35;      // rad (20 deg)
  // Camera timing (docs/kidnap.md). The shells look odometry up at image
  // stamp + camera_time_offset (or its estimate); while TRACKING the
  // localizer estimates the offset from the seeds' yaw residuals against
  // the yaw rate and, with estimate_camera_time_offset, uses the estimate
  // once it reports. The consistency gate adds the motion over the stamp's
  // uncertainty to the seed's covariance: sigma_t^2 = seed_stamp_sigma^2 +
  // (the estimate's variance once it reports, camera_time_offset_sigma^2
  // before), times (velocity in the map, yaw rate).
  double camera_time_offset = 0.0;        // s, added to an image stamp (a camera stamped late: < 0)
  bool estimate_camera_time_offset = true;
  double seed_stamp_sigma = 0.03;         // s: jitter, rolling shutter, what the offset leaves
  double camera_time_offset_sigma = 0.1;  // s: how wrong camera_time_offset may be until estimated
  // m per rad/s: a seed's position standard deviation grows by this times the
  // yaw rate (a rolling shutter shears the tags while turning: docs/kidnap.md).
  double seed_yaw_rate_sigma_xy = 0.04;
};

std::vector<std::string> ValidateTagSeedParams(const TagSeedParams& params);

// What the localizer did with a seed.
enum class SeedOutcome {
  kSeeded,        // it replaced the particle set
  kConsistent,    // it agreed with the estimate (and was fused when seed_fusion is reweight)
  kInconsistent,  // it disagreed with the estimate: kidnap evidence
  kIgnored,       // use_tag_seeds is off, or the seed was not finite
};
std::string ToString(SeedOutcome outcome);

}  // namespace tag_amcl
