#pragma once
// Plain (unweighted) sample statistics of a particle set, computed
// independently of the core's estimators.

#include <cmath>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/common/pose2.h"
#include "tag_amcl/filter/particle_set.h"

namespace tag_amcl {
namespace testing {

struct SampleStats {
  Pose2 mean;           // yaw: circular mean
  double sd_x = 0.0;
  double sd_y = 0.0;
  double sd_yaw = 0.0;  // of the yaw differences to the circular mean
  double cov_xy = 0.0;
};

inline SampleStats ComputeSampleStats(const ParticleSet& set) {
  SampleStats s;
  const size_t n = set.size();
  if (n == 0) return s;
  double sx = 0, sy = 0, sc = 0, ss = 0;
  for (size_t i = 0; i < n; ++i) {
    sx += set.x()[i];
    sy += set.y()[i];
    sc += std::cos(set.yaw()[i]);
    ss += std::sin(set.yaw()[i]);
  }
  s.mean = Pose2(sx / n, sy / n, std::atan2(ss, sc));
  double vx = 0, vy = 0, va = 0, cxy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double dx = set.x()[i] - s.mean.x, dy = set.y()[i] - s.mean.y;
    const double da = AngleDiff(set.yaw()[i], s.mean.yaw);
    vx += dx * dx;
    vy += dy * dy;
    va += da * da;
    cxy += dx * dy;
  }
  s.sd_x = std::sqrt(vx / n);
  s.sd_y = std::sqrt(vy / n);
  s.sd_yaw = std::sqrt(va / n);
  s.cov_xy = cxy / n;
  return s;
}

// n particles at `pose` with uniform weights.
inline ParticleSet ParticlesAt(const Pose2& pose, size_t n) {
  ParticleSet set(n);
  set.resize(n);
  for (size_t i = 0; i < n; ++i) set.setPose(i, pose);
  set.setUniformWeights();
  return set;
}

}  // namespace testing
}  // namespace tag_amcl
