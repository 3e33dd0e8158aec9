#pragma once
// What the filter believes: the heaviest cluster's mean and covariance (amcl's
// estimate) and the spread of the whole set (read by the kidnap monitor).

#include <Eigen/Core>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/particle_set.h"
#include "tag_amcl/filter/pose_bins.h"

namespace tag_amcl {

struct PoseCluster {
  double weight = 0.0;   // sum of normalised particle weights
  int count = 0;         // particles in the cluster
  Pose2 mean;            // yaw is the circular mean
  // Covariance of (x, y, yaw); the yaw variance is the circular one,
  // -2 ln R (amcl's convention), and x/y–yaw terms are zero as in amcl.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct ParticleSpread {
  double sigma_x = 0.0;    // m, weighted standard deviation
  double sigma_y = 0.0;    // m
  double sigma_yaw = 0.0;  // rad, circular: sqrt(-2 ln R)
  Pose2 mean;
};

// Weighted spread of the whole set (weights normalised or not).
ParticleSpread ComputeSpread(const ParticleSet& particles);

// Groups particles whose bins touch (26-neighbourhood, yaw wraps) into
// clusters, heaviest first. `bins` is a workspace.
std::vector<PoseCluster> ComputeClusters(const ParticleSet& particles, PoseBins* bins);

}  // namespace tag_amcl
