#include "tag_amcl/filter/pose_estimate.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tag_amcl {

ParticleSpread ComputeSpread(const ParticleSet& particles) {
  ParticleSpread spread;
  const size_t n = particles.size();
  double sw = 0.0, sx = 0.0, sy = 0.0, sc = 0.0, ss = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double w = particles.weight()[i];
    sw += w;
    sx += w * particles.x()[i];
    sy += w * particles.y()[i];
    sc += w * std::cos(particles.yaw()[i]);
    ss += w * std::sin(particles.yaw()[i]);
  }
  if (!(sw > 0.0)) return spread;
  const double mx = sx / sw, my = sy / sw;
  // Second pass about the mean: no catastrophic cancellation far from the origin.
  double vx = 0.0, vy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double w = particles.weight()[i];
    const double dx = particles.x()[i] - mx, dy = particles.y()[i] - my;
    vx += w * dx * dx;
    vy += w * dy * dy;
  }
  const double r = std::min(1.0, std::hypot(sc, ss) / sw);
  spread.mean = Pose2(mx, my, std::atan2(ss, sc));
  spread.sigma_x = std::sqrt(vx / sw);
  spread.sigma_y = std::sqrt(vy / sw);
  spread.sigma_yaw = r > 0.0 ? std::sqrt(-2.0 * std::log(r)) : M_PI;
  return spread;
}

std::vector<PoseCluster> ComputeClusters(const ParticleSet& particles, PoseBins* bins) {
  const size_t n = particles.size();
  std::vector<PoseCluster> clusters;
  if (n == 0) return clusters;
  bins->reset(n);
  std::vector<int> bin_of(n);
  for (size_t i = 0; i < n; ++i) {
    bin_of[i] = bins->insert(particles.x()[i], particles.y()[i], particles.yaw()[i]);
  }
  // Union-find over bins: neighbours in the 3x3x3 block (yaw wraps).
  const int n_bins = bins->count();
  std::vector<int> parent(n_bins);
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&parent](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  const int yaw_bins = bins->yawBinCount();
  for (int b = 0; b < n_bins; ++b) {
    int bx, by, byaw;
    bins->coordinates(b, &bx, &by, &byaw);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int da = -1; da <= 1; ++da) {
          if (dx == 0 && dy == 0 && da == 0) continue;
          const int other = bins->find(bx + dx, by + dy, (byaw + da + yaw_bins) % yaw_bins);
          if (other != PoseBins::kNone) parent[root(other)] = root(b);
        }
      }
    }
  }
  std::vector<int> cluster_of_root(n_bins, -1);
  struct Sums {
    double w = 0, x = 0, y = 0, c = 0, s = 0, xx = 0, xy = 0, yy = 0;
    int count = 0;
  };
  std::vector<Sums> sums;
  for (size_t i = 0; i < n; ++i) {
    const int r = root(bin_of[i]);
    if (cluster_of_root[r] < 0) {
      cluster_of_root[r] = static_cast<int>(sums.size());
      sums.emplace_back();
    }
    Sums& s = sums[cluster_of_root[r]];
    const double w = particles.weight()[i];
    const double x = particles.x()[i], y = particles.y()[i];
    s.w += w;
    s.x += w * x;
    s.y += w * y;
    s.c += w * std::cos(particles.yaw()[i]);
    s.s += w * std::sin(particles.yaw()[i]);
    s.xx += w * x * x;
    s.xy += w * x * y;
    s.yy += w * y * y;
    ++s.count;
  }
  clusters.reserve(sums.size());
  for (const Sums& s : sums) {
    PoseCluster c;
    c.weight = s.w;
    c.count = s.count;
    if (s.w > 0.0) {
      const double mx = s.x / s.w, my = s.y / s.w;
      c.mean = Pose2(mx, my, std::atan2(s.s, s.c));
      // Clusters span a few bins (metres), so raw moments stay well conditioned.
      c.covariance(0, 0) = std::max(0.0, s.xx / s.w - mx * mx);
      c.covariance(1, 1) = std::max(0.0, s.yy / s.w - my * my);
      c.covariance(0, 1) = c.covariance(1, 0) = s.xy / s.w - mx * my;
      const double r = std::min(1.0, std::hypot(s.c, s.s) / s.w);
      c.covariance(2, 2) = r > 0.0 ? -2.0 * std::log(r) : M_PI * M_PI;
    }
    clusters.push_back(c);
  }
  std::sort(clusters.begin(), clusters.end(),
            [](const PoseCluster& a, const PoseCluster& b) { return a.weight > b.weight; });
  return clusters;
}

}  // namespace tag_amcl
