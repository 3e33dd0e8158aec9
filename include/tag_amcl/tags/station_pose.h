#pragma once
// The pose of a station (a machine carrying a tag pair) relative to
// base_link, measured from the two tags' observed positions only: the
// paper's point that a robot can still dock at a machine that was moved
// since the map was made, because the pair gives the machine's pose directly.
//
// Station frame: origin the midpoint of the two tags, x the baseline's normal
// pointing towards the robot (out of the machine's front), y = x turned by
// +90 degrees (so the frame is right-handed, z up).

#include <Eigen/Core>

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/tags/tag_observation.h"

namespace tag_amcl {

struct StationSighting {
  std::string station;
  std::vector<int> tag_ids;  // the two tags it was measured from
  Pose2 station_in_base;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // (x, y, yaw)
};

// False (and *why_not) when a position is not finite or the tags coincide
// (closer than 1 cm). sigma_a, sigma_b: isotropic position noise of each tag (m).
bool MeasureStationPose(const TagObservation& a, double sigma_a, const TagObservation& b,
                        double sigma_b, StationSighting* sighting, std::string* why_not);

}  // namespace tag_amcl
