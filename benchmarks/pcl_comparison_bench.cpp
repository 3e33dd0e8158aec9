// pcl_comparison_bench: where PCL does what hand-written code of tag_amcl
// does (issue 15 item 8), the same inputs through both, single thread:
//
//   nn     distance to the nearest occupied cell (LikelihoodField: exact
//          EDT once, then one 2-byte load per endpoint) vs a k-d tree of the
//          occupied cells' centres (pcl::KdTreeFLANN, pcl::search::KdTree,
//          nearestKSearch k = 1, clipped at the field's 2 m): building it,
//          the ~scan_fit cloud's 541 endpoints, a filter update's
//          particle-beam endpoints; the real Intel map.
//   assoc  LandmarkWeighting's point association (the feature grid's
//          candidate lists, min Mahalanobis within the gate) vs a k-d tree
//          of the map points with a radius search that bounds the gate.
//   voxel  FeatureMapRecorder's scan-point cells (a running mean per 5 cm
//          cell and wall face, bounded memory) vs pcl::VoxelGrid over the
//          accumulated scan points.
//   cluster FeatureMapRecorder's landmark clustering (a sighting joins the
//          nearest cluster mean within landmark_merge_distance) vs
//          pcl::EuclideanClusterExtraction (tolerance = merge distance,
//          min size = landmark_min_observations) on all sightings.
//
// Built only when PCL is found (CMakeLists.txt): PCL is a benchmark-only
// dependency, never the package's (package.xml does not list it).
// Usage: pcl_comparison_bench [--reps R] [--quick] [--sections nn,assoc,voxel,cluster]
//        [--root PACKAGE_DIR] [--map MAP_YAML]

#include <limits.h>
#include <malloc.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "bench_scene.h"
#include "bench_support.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/feature_map_recorder.h"
#include "tag_amcl/features/landmark_extractor.h"
#include "tag_amcl/features/landmark_weighting.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/filter/likelihood_field_model.h"
#include "tag_amcl/filter/particle_set.h"
#include "tag_amcl/map/likelihood_field.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/scenario_loader.h"

namespace tag_amcl {
namespace {

using bench::Clock;
using bench::MsSince;
using bench::Stats;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// Keeps a result alive so the optimiser cannot drop the work.
volatile double g_sink = 0.0;

// Bytes the heap holds: small blocks plus the mmap'ed large ones.
size_t HeapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

std::string Fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Fmt(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof(buf), format, args);
  va_end(args);
  return buf;
}

// One markdown row per (case, implementation); also kept for the summary.
struct Row {
  std::string section, what, impl;
  Stats stats;
  std::string note;
};
std::vector<Row> g_rows;

void Report(const std::string& section, const std::string& what, const std::string& impl, const Stats& s,
            const std::string& note = "") {
  g_rows.push_back({section, what, impl, s, note});
  std::printf("| %s | %s | %s | %.4f / %.4f | %s |\n", section.c_str(), what.c_str(), impl.c_str(), s.median, s.p95,
              note.c_str());
  std::fflush(stdout);
}

Stats Time(int reps, const std::function<void(int)>& work, int warmup = 1) {
  return bench::TimeIndexed(reps, warmup, work);
}

// ---------------------------------------------------------------------------
// nn: the likelihood field vs a k-d tree of the occupied cells.

constexpr double kMaxDistance = 2.0;  // laser_likelihood_max_dist (amcl and ours)

// An S300 scan (541 beams, 270 deg, 1 cm noise) 0.1 m ahead of base_link.
LaserScan SimulateS300(const OccupancyMap& map, const Pose2& base_in_map, Rng* rng) {
  LaserScan scan;
  scan.angle_min = -135.0 * M_PI / 180.0;
  scan.angle_increment = 0.5 * M_PI / 180.0;
  scan.range_min = 0.1;
  scan.range_max = 30.0;
  scan.laser_in_base = Pose2(0.1, 0.0, 0.0);
  const Pose2 laser = base_in_map * scan.laser_in_base;
  for (int k = 0; k < 541; ++k) {
    const double r = bench::CastRay(map, laser.x, laser.y, laser.yaw + scan.angle_min + k * scan.angle_increment, 30.0);
    scan.ranges.push_back(r >= 30.0 ? 30.0f : static_cast<float>(std::clamp(r + rng->gaussian(0.01), 0.1, 29.99)));
  }
  return scan;
}

// A pose in free space, as central as possible, 0.6 m from obstacles.
Pose2 CentralFreePose(const OccupancyMap& map, const LikelihoodField& field) {
  double cx, cy;
  bench::FreeCellCentroid(map, &cx, &cy);
  Pose2 best(cx, cy, 0.3);
  double best_d = INFINITY;
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (!map.isFree(i, j) || field.distance(i, j) < 0.6) continue;
      double wx, wy;
      map.cellCenter(i, j, &wx, &wy);
      const double d = std::hypot(wx - cx, wy - cy);
      if (d < best_d) {
        best_d = d;
        best = Pose2(wx, wy, 0.3);
      }
    }
  }
  return best;
}

void RunNearestNeighbour(const std::string& map_yaml, int reps, bool quick) {
  std::printf("\n## nn: distance to the nearest occupied cell (%s)\n\n", map_yaml.c_str());
  const OccupancyMap map = LoadMapFromYaml(map_yaml);
  Cloud::Ptr occupied(new Cloud);
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (!map.isOccupied(i, j)) continue;
      double wx, wy;
      map.cellCenter(i, j, &wx, &wy);
      occupied->push_back(pcl::PointXYZ(static_cast<float>(wx), static_cast<float>(wy), 0.0f));
    }
  }
  std::printf("map %d x %d cells at %.3f m, %zu occupied cells\n\n", map.width(), map.height(), map.resolution(),
              occupied->size());
  std::printf("| section | case | implementation | median / p95 (ms) | agreement, notes |\n|---|---|---|---|---|\n");

  // Build.
  size_t heap0 = HeapInUse();
  std::unique_ptr<LikelihoodField> field = std::make_unique<LikelihoodField>(map, kMaxDistance);
  const size_t field_bytes = HeapInUse() - heap0;
  Report("nn", "build", "ours: LikelihoodField (EDT, 16-bit mm)",
         Time(quick ? 3 : 10, [&](int) { LikelihoodField f(map, kMaxDistance); g_sink = f.code(0, 0); }),
         Fmt("%.2f MB (%.1f B/cell)", field_bytes / 1e6, static_cast<double>(field_bytes) / (map.width() * map.height())));
  heap0 = HeapInUse();
  auto flann = std::make_unique<pcl::KdTreeFLANN<pcl::PointXYZ>>();
  flann->setInputCloud(occupied);
  const size_t tree_bytes = HeapInUse() - heap0;
  Report("nn", "build", "PCL: KdTreeFLANN of the occupied cells",
         Time(quick ? 3 : 10, [&](int) {
           pcl::KdTreeFLANN<pcl::PointXYZ> t;
           t.setInputCloud(occupied);
           g_sink = t.getEpsilon();
         }),
         Fmt("%.2f MB tree + %.2f MB cloud", tree_bytes / 1e6, occupied->size() * sizeof(pcl::PointXYZ) / 1e6));

  // The same field from the tree: one query per cell centre.
  std::vector<float> tree_field(static_cast<size_t>(map.width()) * map.height());
  pcl::Indices idx(1);
  std::vector<float> d2(1);
  auto fill = [&]() {
    for (int j = 0; j < map.height(); ++j) {
      for (int i = 0; i < map.width(); ++i) {
        double wx, wy;
        map.cellCenter(i, j, &wx, &wy);
        const pcl::PointXYZ p(static_cast<float>(wx), static_cast<float>(wy), 0.0f);
        float d = static_cast<float>(kMaxDistance);
        if (flann->nearestKSearch(p, 1, idx, d2) > 0) d = std::min(d, std::sqrt(d2[0]));
        tree_field[static_cast<size_t>(j) * map.width() + i] = d;
      }
    }
  };
  const Stats fill_stats = Time(quick ? 1 : 3, [&](int) { fill(); }, 0);
  double max_field_diff = 0.0;
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      max_field_diff = std::max(max_field_diff,
                                std::fabs(field->distance(i, j) - tree_field[static_cast<size_t>(j) * map.width() + i]));
    }
  }
  Report("nn", "build", "PCL: the same field, tree + one query per cell", fill_stats,
         Fmt("max |ours - PCL| over all %d cells: %.2f mm (ours is rounded to 1 mm)", map.width() * map.height(),
             1e3 * max_field_diff));

  // The scan at the estimate (~scan_fit cloud): 541 endpoints.
  Rng rng(3);
  const Pose2 pose = CentralFreePose(map, *field);
  const LaserScan scan = SimulateS300(map, pose, &rng);
  std::vector<double> ex, ey;
  const Pose2 laser = pose * scan.laser_in_base;
  for (size_t k = 0; k < scan.ranges.size(); ++k) {
    const float r = scan.ranges[k];
    if (!(r >= scan.range_min && r < scan.range_max)) continue;
    const double a = laser.yaw + scan.angle_min + k * scan.angle_increment;
    ex.push_back(laser.x + r * std::cos(a));
    ey.push_back(laser.y + r * std::sin(a));
  }
  std::vector<double> ours(ex.size()), theirs(ex.size()), theirs2(ex.size());
  const int scan_reps = quick ? 100 : 20 * reps;
  Report("nn", Fmt("scan fit: %zu endpoints at the estimate", ex.size()), "ours: LikelihoodField::distanceAt",
         Time(scan_reps, [&](int) {
           for (size_t k = 0; k < ex.size(); ++k) ours[k] = field->distanceAt(ex[k], ey[k]);
         }));
  Report("nn", Fmt("scan fit: %zu endpoints at the estimate", ex.size()), "PCL: KdTreeFLANN::nearestKSearch(1)",
         Time(scan_reps, [&](int) {
           for (size_t k = 0; k < ex.size(); ++k) {
             const pcl::PointXYZ p(static_cast<float>(ex[k]), static_cast<float>(ey[k]), 0.0f);
             flann->nearestKSearch(p, 1, idx, d2);
             theirs[k] = std::min(kMaxDistance, std::sqrt(static_cast<double>(d2[0])));
           }
         }));
  pcl::search::KdTree<pcl::PointXYZ> search_tree;
  search_tree.setInputCloud(occupied);
  double max_scan_diff = 0.0, sum_scan_diff = 0.0;
  for (size_t k = 0; k < ex.size(); ++k) {
    max_scan_diff = std::max(max_scan_diff, std::fabs(ours[k] - theirs[k]));
    sum_scan_diff += std::fabs(ours[k] - theirs[k]);
  }
  const Stats search_stats = Time(scan_reps, [&](int) {
    for (size_t k = 0; k < ex.size(); ++k) {
      const pcl::PointXYZ p(static_cast<float>(ex[k]), static_cast<float>(ey[k]), 0.0f);
      search_tree.nearestKSearch(p, 1, idx, d2);
      theirs2[k] = std::min(kMaxDistance, std::sqrt(static_cast<double>(d2[0])));
    }
  });
  Report("nn", Fmt("scan fit: %zu endpoints at the estimate", ex.size()), "PCL: search::KdTree::nearestKSearch(1)",
         search_stats,
         Fmt("|ours - PCL| mean %.1f mm, max %.1f mm: ours is the endpoint's cell's centre to the nearest occupied "
             "centre, PCL the endpoint itself (same for both trees: %s)",
             1e3 * sum_scan_diff / ex.size(), 1e3 * max_scan_diff, theirs == theirs2 ? "identical" : "differ"));

  // A filter update: every particle's endpoints (robotino.yaml: 3000
  // particles, laser_max_beams 90; and all 541 beams).
  const int n_particles = 3000;
  ParticleSet particles(n_particles);
  particles.resize(n_particles);
  for (int i = 0; i < n_particles; ++i) {
    particles.setPose(i, Pose2(pose.x + rng.gaussian(0.2), pose.y + rng.gaussian(0.2), pose.yaw + rng.gaussian(0.1)));
  }
  particles.setUniformWeights();
  LaserModelParams model_params;
  model_params.type = LaserModelType::kLikelihoodField;
  model_params.z_hit = 0.95;
  model_params.z_rand = 0.05;
  model_params.sigma_hit = 0.1;
  model_params.likelihood_max_dist = kMaxDistance;
  LikelihoodFieldModel model(model_params, *field);
  std::vector<double> ll(n_particles);
  const Pose2 grid_from_map = map.origin().inverse();
  const double inv_res = 1.0 / map.resolution();
  const double g_c = std::cos(grid_from_map.yaw), g_s = std::sin(grid_from_map.yaw);
  for (const int max_beams : {90, 541}) {
    BeamSelectionParams selection;
    selection.max_beams = max_beams;
    SelectedBeams beams;
    SelectBeams(scan, selection, &beams);
    const size_t b = beams.size();
    const std::string what = Fmt("update: %d particles x %zu beams", n_particles, b);
    const int update_reps = quick ? 2 : (max_beams > 100 ? std::max(3, reps / 10) : std::max(5, reps / 4));
    // Ours as the filter reads it: endpoint into the grid, one code per endpoint.
    double ours_sum = 0.0, pcl_sum = 0.0, max_diff = 0.0;
    std::vector<float> ours_d(static_cast<size_t>(n_particles) * b), pcl_d(ours_d.size());
    Report("nn", what, "ours: plain scalar loop, endpoint -> cell -> field code",
           Time(update_reps * 4, [&](int) {
             for (int i = 0; i < n_particles; ++i) {
               const double px = particles.x()[i], py = particles.y()[i], c = std::cos(particles.yaw()[i]),
                            s = std::sin(particles.yaw()[i]);
               for (size_t k = 0; k < b; ++k) {
                 const double wx = px + c * beams.end_x[k] - s * beams.end_y[k];
                 const double wy = py + s * beams.end_x[k] + c * beams.end_y[k];
                 const double gx = grid_from_map.x + g_c * wx - g_s * wy;
                 const double gy = grid_from_map.y + g_s * wx + g_c * wy;
                 const int ci = CellIndexOf(gx * inv_res), cj = CellIndexOf(gy * inv_res);
                 ours_d[i * b + k] = ci < 0 || cj < 0 || ci >= field->width() || cj >= field->height()
                                         ? static_cast<float>(kMaxDistance)
                                         : static_cast<float>(field->distance(ci, cj));
               }
             }
             g_sink = ours_d[0];
           }));
    Report("nn", what, "ours: LikelihoodFieldModel::computeLogLikelihood (the real loop, AVX2, + table + log)",
           Time(update_reps * 4, [&](int) {
             model.computeLogLikelihood(beams, particles, ll.data());
             g_sink = ll[0];
           }));
    Report("nn", what, "PCL: KdTreeFLANN::nearestKSearch(1) per endpoint",
           Time(update_reps, [&](int) {
             for (int i = 0; i < n_particles; ++i) {
               const double px = particles.x()[i], py = particles.y()[i], c = std::cos(particles.yaw()[i]),
                            s = std::sin(particles.yaw()[i]);
               for (size_t k = 0; k < b; ++k) {
                 const pcl::PointXYZ p(static_cast<float>(px + c * beams.end_x[k] - s * beams.end_y[k]),
                                       static_cast<float>(py + s * beams.end_x[k] + c * beams.end_y[k]), 0.0f);
                 flann->nearestKSearch(p, 1, idx, d2);
                 pcl_d[i * b + k] = std::min(static_cast<float>(kMaxDistance), std::sqrt(d2[0]));
               }
             }
             g_sink = pcl_d[0];
           }, 0),
           "");
    for (size_t q = 0; q < ours_d.size(); ++q) {
      ours_sum += ours_d[q];
      pcl_sum += pcl_d[q];
      max_diff = std::max(max_diff, static_cast<double>(std::fabs(ours_d[q] - pcl_d[q])));
    }
    g_rows.back().note = Fmt("mean distance ours %.1f mm, PCL %.1f mm; max |diff| %.1f mm (cell vs exact point)",
                             1e3 * ours_sum / ours_d.size(), 1e3 * pcl_sum / pcl_d.size(), 1e3 * max_diff);
    std::printf("|  |  | (agreement) |  | %s |\n", g_rows.back().note.c_str());
  }
}

// ---------------------------------------------------------------------------
// The corridor world's drive: scans (and omnicamera frames) at poses along
// the driven part, every 0.1 m (update_min_d), as tag_amcl_sim_run's 183
// updates of the corridor scenario.

struct Drive {
  std::vector<Pose2> poses;
  std::vector<LaserScan> scans;
  std::vector<LandmarkObservation> observations;  // with frames (points)
  std::vector<Eigen::Vector2d> true_edges;        // the world's vertical edges
  FeatureMap feature_map;                         // corridor, with the vertical edges
};

Drive MakeCorridorDrive(const std::string& root, int updates, bool frames) {
  Drive d;
  bench::CorridorRig rig(root);
  LandmarkExtractor extractor(LandmarkExtractorParams{}, &rig.omni_model, rig.omnicam_in_base);
  for (const VerticalEdge& e : rig.world.verticalEdges()) d.true_edges.emplace_back(e.x, e.y);
  d.feature_map = BuildFeatureMap(rig.world.map(), FeatureMapBuildParams{}, d.true_edges);
  Rng rng(1);
  cv::Mat image;
  for (int k = 0; k < updates; ++k) {
    const double x = 10.0 + 0.1 * k;
    d.poses.emplace_back(x, 1.0 + 0.15 * std::sin(0.3 * k), 0.05 * std::cos(0.17 * k));
    d.scans.push_back(rig.scanAt(d.poses.back(), &rng));
    LandmarkObservation obs;
    if (frames) {
      rig.renderer.render(d.poses.back(), &rng, &image);
      extractor.extract(d.scans.back(), &image, &obs);
    } else {
      extractor.extract(d.scans.back(), nullptr, &obs);
    }
    d.observations.push_back(obs);
  }
  return d;
}

// ---------------------------------------------------------------------------
// assoc: LandmarkWeighting's point association vs a k-d tree.

struct TreePoint {
  double x, y, i_xx, i_xy, i_yy, radius, log_norm;
};

// What LandmarkWeighting::prepare keeps of the points (all of them here:
// max_points is raised above the count), with the radius beyond which a map
// point cannot be within the gate: d2 = e^T I e >= |e|^2 / lambda_max(Sigma).
std::vector<TreePoint> PreparePoints(const LandmarkObservation& obs, const LandmarkWeightingParams& p) {
  std::vector<TreePoint> out;
  std::vector<int> order(obs.points.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return obs.points[a].confidence > obs.points[b].confidence; });
  for (size_t q = 0; q < order.size() && static_cast<int>(q) < p.max_points; ++q) {
    const PointLandmark& l = obs.points[order[q]];
    const double s2 = p.sigma_point * p.sigma_point;
    const double sxx = l.covariance(0, 0) + s2, syy = l.covariance(1, 1) + s2, sxy = l.covariance(0, 1);
    const double det = sxx * syy - sxy * sxy;
    if (!(det > 0.0)) continue;
    const double mean = 0.5 * (sxx + syy), root = std::sqrt(0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy);
    out.push_back({l.position.x(), l.position.y(), syy / det, -sxy / det, sxx / det,
                   std::sqrt(p.gate_chi2 * (mean + root)) * (1.0 + 1e-9),
                   p.point_weight * (-std::log(2.0 * M_PI) - 0.5 * std::log(det))});
  }
  return out;
}

// log p(points | particle) with the tree's candidates: min Mahalanobis^2
// over the map points within the gate's radius, capped at the gate, with the
// operations of LandmarkWeighting's point loop (the tree's float copy of the
// map points is only searched; the form uses the map's double positions).
void TreeLogLikelihood(const std::vector<TreePoint>& points, const pcl::KdTreeFLANN<pcl::PointXYZ>& tree,
                       const FeatureMap& map, const LandmarkWeightingParams& p, const ParticleSet& particles,
                       bool like_grid, double* ll, pcl::Indices* idx, std::vector<float>* d2) {
  double constant = 0.0;
  for (const TreePoint& m : points) constant += m.log_norm;
  const double* qx = map.pointX();
  const double* qy = map.pointY();
  for (size_t i = 0; i < particles.size(); ++i) {
    const double x = particles.x()[i], y = particles.y()[i], c = std::cos(particles.yaw()[i]),
                 s = std::sin(particles.yaw()[i]);
    const double cc = c * c, ss = s * s, cs = c * s;
    double sum = 0.0;
    for (const TreePoint& m : points) {
      const double mx = x + c * m.x - s * m.y, my = y + s * m.x + c * m.y;
      const double r_xx = cc * m.i_xx - 2.0 * cs * m.i_xy + ss * m.i_yy;
      const double r_xy = cs * (m.i_xx - m.i_yy) + (cc - ss) * m.i_xy;
      const double r_yy = ss * m.i_xx + 2.0 * cs * m.i_xy + cc * m.i_yy;
      double best = p.gate_chi2;
      int ci, cj;
      // like_grid: a feature placed outside the feature grid matches
      // nothing, as in LandmarkWeighting (its map has no cell there).
      if (like_grid && !map.cellOf(mx, my, &ci, &cj)) {
        sum += best;
        continue;
      }
      const int found =
          tree.radiusSearch(pcl::PointXYZ(static_cast<float>(mx), static_cast<float>(my), 0.0f), m.radius, *idx, *d2);
      for (int f = 0; f < found; ++f) {
        const int q = (*idx)[f];
        const double ex = mx - qx[q], ey = my - qy[q];
        const double form = r_xx * ex * ex + 2.0 * r_xy * ex * ey + r_yy * ey * ey;
        best = form < best ? form : best;
      }
      sum += best;
    }
    ll[i] = constant - 0.5 * p.point_weight * sum;
  }
}

void DrawCloud(const Pose2& pose, int n, double sigma_xy, double sigma_yaw, Rng* rng, ParticleSet* particles) {
  particles->resize(n);
  for (int i = 0; i < n; ++i) {
    particles->setPose(i, Pose2(pose.x + rng->gaussian(sigma_xy), pose.y + rng->gaussian(sigma_xy),
                                pose.yaw + rng->gaussian(sigma_yaw)));
  }
  particles->setUniformWeights();
}

void RunAssociationCase(const std::string& what, const FeatureMap& map, const std::vector<Pose2>& poses,
                        const std::vector<LandmarkObservation>& observations, int n_particles, int reps) {
  LandmarkWeightingParams params;
  params.line_weight = 0.0;  // points only: the part a tree could replace
  params.max_points = 1000;  // every point, in both (the default 16 is never reached here)
  LandmarkWeighting weighting(params, map);
  Cloud::Ptr cloud(new Cloud);
  for (const MapPoint& q : map.points()) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(q.position.x()), static_cast<float>(q.position.y()), 0.0f));
  }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  Report("assoc", what + ": index the map points", "PCL: KdTreeFLANN::setInputCloud", Time(reps, [&](int) {
           pcl::KdTreeFLANN<pcl::PointXYZ> t;
           t.setInputCloud(cloud);
           g_sink = t.getEpsilon();
         }),
         Fmt("%zu map points (ours: the feature map's candidate lists, built with the map)", cloud->size()));
  tree.setInputCloud(cloud);
  Rng rng(11);
  ParticleSet particles(n_particles);
  std::vector<double> ll_ours(n_particles), ll_pcl(n_particles), ll_free(n_particles);
  pcl::Indices idx;
  std::vector<float> d2;
  std::vector<double> ours_ms, pcl_ms;
  double max_diff = 0.0, max_radius = 0.0;
  size_t differing = 0, differing_free = 0, compared = 0, features = 0;
  for (int k = 0; k < reps; ++k) {
    const int in = k % static_cast<int>(poses.size());
    DrawCloud(poses[in], n_particles, 0.2, 0.05, &rng, &particles);
    auto t0 = Clock::now();
    weighting.prepare(observations[in]);
    weighting.computeLogLikelihood(particles, ll_ours.data());
    ours_ms.push_back(MsSince(t0, Clock::now()));
    t0 = Clock::now();
    const std::vector<TreePoint> prepared = PreparePoints(observations[in], params);
    TreeLogLikelihood(prepared, tree, map, params, particles, true, ll_pcl.data(), &idx, &d2);
    pcl_ms.push_back(MsSince(t0, Clock::now()));
    TreeLogLikelihood(prepared, tree, map, params, particles, false, ll_free.data(), &idx, &d2);
    features += prepared.size();
    for (const TreePoint& m : prepared) max_radius = std::max(max_radius, m.radius);
    for (int i = 0; i < n_particles; ++i) {
      const double d = std::fabs(ll_ours[i] - ll_pcl[i]);
      max_diff = std::max(max_diff, d);
      differing += d > 1e-9 * std::max(1.0, std::fabs(ll_ours[i]));
      differing_free += std::fabs(ll_ours[i] - ll_free[i]) > 1e-9 * std::max(1.0, std::fabs(ll_ours[i]));
      ++compared;
    }
  }
  const std::string case_name = Fmt("%s: %d particles x %.1f point landmarks", what.c_str(), n_particles,
                                    static_cast<double>(features) / reps);
  Report("assoc", case_name, "ours: feature grid (prepare + computeLogLikelihood)", bench::Summarize(ours_ms));
  Report("assoc", case_name, "PCL: KdTreeFLANN::radiusSearch per particle-point", bench::Summarize(pcl_ms),
         Fmt("log-likelihoods: %zu of %zu differ (> 1e-9 rel), max |diff| %.3g; gate radius <= %.2f m; without "
             "the grid's bounds (features placed off the grid matched too) %zu differ",
             differing, compared, max_diff, max_radius, differing_free));
}

void RunAssociation(const Drive& corridor, const std::string& intel_yaml, int reps) {
  std::printf("\n## assoc: point landmark association (LandmarkWeighting)\n\n");
  std::printf("| section | case | implementation | median / p95 (ms) | agreement, notes |\n|---|---|---|---|---|\n");
  // Corridor: the plugin's own observations (scan lines met with frame edges).
  std::vector<Pose2> poses;
  std::vector<LandmarkObservation> obs;
  for (size_t k = 0; k < corridor.poses.size(); ++k) {
    if (corridor.observations[k].points.empty()) continue;
    poses.push_back(corridor.poses[k]);
    obs.push_back(corridor.observations[k]);
  }
  for (const int n : {2000, 3000}) {
    RunAssociationCase(Fmt("corridor (%zu map points)", corridor.feature_map.points().size()), corridor.feature_map,
                       poses, obs, n, reps);
  }
  if (!std::ifstream(intel_yaml)) {
    std::printf("assoc: %s not found, Intel case skipped\n", intel_yaml.c_str());
    return;
  }
  // Intel: its feature map's corners and line ends; as observations the 16
  // map points nearest to a pose (max_points), 2 cm noise.
  const OccupancyMap intel = LoadMapFromYaml(intel_yaml);
  const FeatureMap map = BuildFeatureMap(intel, FeatureMapBuildParams{});
  const LikelihoodField field(intel, kMaxDistance);
  Rng rng(5);
  std::vector<Pose2> intel_poses;
  std::vector<LandmarkObservation> intel_obs;
  for (int tries = 0; tries < 100000 && intel_poses.size() < 20; ++tries) {
    const int i = static_cast<int>(rng.uniformIndex(intel.width())), j = static_cast<int>(rng.uniformIndex(intel.height()));
    if (!intel.isFree(i, j) || field.distance(i, j) < 0.5) continue;
    double wx, wy;
    intel.cellCenter(i, j, &wx, &wy);
    const Pose2 pose(wx, wy, rng.uniform(-M_PI, M_PI));
    std::vector<std::pair<double, Eigen::Vector2d>> near;
    for (const MapPoint& q : map.points()) {
      const double d = std::hypot(q.position.x() - wx, q.position.y() - wy);
      if (d < 8.0) near.push_back({d, q.position});
    }
    if (near.size() < 8) continue;
    std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    near.resize(std::min<size_t>(near.size(), 16));
    LandmarkObservation o;
    const Pose2 inv = pose.inverse();
    for (const auto& [d, q] : near) {
      PointLandmark l;
      inv.transformPoint(q.x() + rng.gaussian(0.02), q.y() + rng.gaussian(0.02), &l.position.x(), &l.position.y());
      l.covariance = Eigen::Matrix2d::Identity() * 4e-4;
      l.confidence = 1.0 / (1.0 + d);
      o.points.push_back(l);
    }
    intel_poses.push_back(pose);
    intel_obs.push_back(o);
  }
  RunAssociationCase(Fmt("Intel (%zu map points, synthetic sightings)", map.points().size()), map, intel_poses,
                     intel_obs, 3000, reps);
}

// ---------------------------------------------------------------------------
// voxel: the recorder's scan-point cells vs pcl::VoxelGrid.

void RunVoxel(const Drive& drive, int passes) {
  std::printf("\n## voxel: the recorder's scan-point cells (FeatureMapRecorder) vs pcl::VoxelGrid\n\n");
  std::printf("| section | case | implementation | median / p95 (ms) | agreement, notes |\n|---|---|---|---|---|\n");
  const FeatureMapRecorderParams params;  // point_cell 0.05
  std::vector<LinePointSet> points(drive.scans.size());
  size_t n_points = 0;
  for (size_t k = 0; k < drive.scans.size(); ++k) {
    ScanToLinePoints(drive.scans[k], ScanPointParams{}, &points[k]);
    n_points += points[k].size();
  }
  const std::string what = Fmt("corridor drive, %zu scans, %zu points", drive.scans.size(), n_points);
  const std::vector<PointLandmark> none;
  std::vector<double> add_ms, ours_total, append_ms, pcl_total, filter_ms;
  size_t surface = 0, ours_heap = 0, pcl_heap = 0, voxels = 0;
  Cloud::Ptr all(new Cloud);
  Cloud filtered;
  for (int pass = 0; pass < passes; ++pass) {
    size_t heap0 = HeapInUse();
    {
      FeatureMapRecorder recorder(params);
      const auto t_total = Clock::now();
      for (size_t k = 0; k < drive.scans.size(); ++k) {
        const auto t0 = Clock::now();
        recorder.add(drive.poses[k], points[k], none);
        add_ms.push_back(MsSince(t0, Clock::now()));
      }
      ours_total.push_back(MsSince(t_total, Clock::now()));
      surface = recorder.surfacePoints();
      ours_heap = HeapInUse() - heap0;
    }
    all.reset(new Cloud);
    filtered.clear();
    heap0 = HeapInUse();
    const auto t_total = Clock::now();
    for (size_t k = 0; k < drive.scans.size(); ++k) {
      const auto t0 = Clock::now();
      const Pose2& pose = drive.poses[k];
      for (size_t q = 0; q < points[k].size(); ++q) {
        double x, y;
        pose.transformPoint(points[k].x[q], points[k].y[q], &x, &y);
        all->push_back(pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), 0.0f));
      }
      append_ms.push_back(MsSince(t0, Clock::now()));
    }
    const auto t0 = Clock::now();
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(all);
    grid.setLeafSize(static_cast<float>(params.point_cell), static_cast<float>(params.point_cell), 1.0f);
    grid.filter(filtered);
    filter_ms.push_back(MsSince(t0, Clock::now()));
    pcl_total.push_back(MsSince(t_total, Clock::now()));
    voxels = filtered.size();
    pcl_heap = HeapInUse() - heap0;
  }
  // The recorder's cells, recomputed here with its key (floor(x / cell)),
  // their means ignoring faces, for the comparison with the voxels.
  std::map<std::pair<int, int>, std::array<double, 3>> cells;
  for (size_t k = 0; k < drive.scans.size(); ++k) {
    for (size_t q = 0; q < points[k].size(); ++q) {
      double x, y;
      drive.poses[k].transformPoint(points[k].x[q], points[k].y[q], &x, &y);
      auto& c = cells[{static_cast<int>(std::floor(x / params.point_cell)), static_cast<int>(std::floor(y / params.point_cell))}];
      c[0] += x;
      c[1] += y;
      c[2] += 1.0;
    }
  }
  double max_diff = 0.0;
  size_t matched = 0;
  for (const pcl::PointXYZ& p : filtered) {
    const auto it = cells.find({static_cast<int>(std::floor(p.x / params.point_cell)),
                                static_cast<int>(std::floor(p.y / params.point_cell))});
    if (it == cells.end()) continue;
    ++matched;
    max_diff = std::max(max_diff, std::hypot(p.x - it->second[0] / it->second[2], p.y - it->second[1] / it->second[2]));
  }
  Report("voxel", what, "ours: FeatureMapRecorder::add, per scan", bench::Summarize(add_ms),
         Fmt("%zu points kept (%zu cells, %zu with both faces of a wall); %.2f MB heap, bounded by the area seen",
             surface, cells.size(), surface - cells.size(), ours_heap / 1e6));
  Report("voxel", what, "ours: the whole recording", bench::Summarize(ours_total));
  Report("voxel", what, "PCL: append the scan to the map cloud, per scan", bench::Summarize(append_ms),
         Fmt("%.2f MB heap at the end (cloud + voxels), grows with the time driven (16 B per point)",
             pcl_heap / 1e6));
  Report("voxel", what, "PCL: VoxelGrid(0.05 m) of the map cloud, once", bench::Summarize(filter_ms),
         Fmt("%zu voxels (ours %zu cells); %zu matched by key, centroid max |diff| %.3f mm (faces not separated)",
             voxels, cells.size(), matched, 1e3 * max_diff));
  Report("voxel", what, "PCL: the whole recording (appends + VoxelGrid)", bench::Summarize(pcl_total));
}

// ---------------------------------------------------------------------------
// cluster: the recorder's landmark clustering vs EuclideanClusterExtraction.

struct ClusterResult {
  std::vector<Eigen::Vector2d> means;
  size_t all_clusters = 0;
};

ClusterResult PclClusters(const Cloud::Ptr& cloud, double tolerance, int min_size) {
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(1);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  ClusterResult r;
  r.all_clusters = clusters.size();
  for (const pcl::PointIndices& c : clusters) {
    if (static_cast<int>(c.indices.size()) < min_size) continue;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const int q : c.indices) sum += Eigen::Vector2d((*cloud)[q].x, (*cloud)[q].y);
    r.means.push_back(sum / static_cast<double>(c.indices.size()));
  }
  return r;
}

// Greedy one-to-one matching within `gate`: matched pairs and their max distance.
std::pair<size_t, double> Match(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                                double gate) {
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      const double d = (a[i] - b[j]).norm();
      if (d <= gate) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  size_t n = 0;
  double worst = 0.0;
  for (const auto& [d, i, j] : pairs) {
    if (used_a[i] || used_b[j]) continue;
    used_a[i] = used_b[j] = 1;
    ++n;
    worst = std::max(worst, d);
  }
  return {n, worst};
}

// Median distance of each landmark to the nearest true edge, and how many lie within `gate`.
std::string Accuracy(const std::vector<Eigen::Vector2d>& found, const std::vector<Eigen::Vector2d>& truth,
                     double gate) {
  if (found.empty() || truth.empty()) return "no landmarks";
  std::vector<double> d;
  for (const Eigen::Vector2d& f : found) {
    double best = INFINITY;
    for (const Eigen::Vector2d& t : truth) best = std::min(best, (f - t).norm());
    d.push_back(best);
  }
  std::sort(d.begin(), d.end());
  const size_t within = std::count_if(d.begin(), d.end(), [&](double v) { return v <= gate; });
  return Fmt("%zu of %zu within %.0f mm of a true edge, median %.1f mm", within, found.size(), 1e3 * gate,
             1e3 * d[d.size() / 2]);
}

void RunClusterCase(const std::string& what, const std::vector<Pose2>& poses,
                    const std::vector<std::vector<PointLandmark>>& sightings, const std::vector<Eigen::Vector2d>& truth,
                    int passes, int reps) {
  const FeatureMapRecorderParams params;  // merge 0.05 m, min 5 sightings
  const LinePointSet no_points;
  std::vector<double> add_ms, total_ms;
  std::vector<Eigen::Vector2d> ours;
  size_t ours_clusters = 0, n = 0;
  for (int pass = 0; pass < passes; ++pass) {
    FeatureMapRecorder recorder(params);
    const auto t_total = Clock::now();
    for (size_t k = 0; k < poses.size(); ++k) {
      const auto t0 = Clock::now();
      recorder.add(poses[k], no_points, sightings[k]);
      add_ms.push_back(MsSince(t0, Clock::now()));
    }
    total_ms.push_back(MsSince(t_total, Clock::now()));
    ours = recorder.landmarks();
    ours_clusters = recorder.landmarkClusters();
    n = recorder.landmarkObservations();
  }
  Cloud::Ptr cloud(new Cloud);
  for (size_t k = 0; k < poses.size(); ++k) {
    for (const PointLandmark& l : sightings[k]) {
      double x, y;
      poses[k].transformPoint(l.position.x(), l.position.y(), &x, &y);
      cloud->push_back(pcl::PointXYZ(static_cast<float>(x), static_cast<float>(y), 0.0f));
    }
  }
  ClusterResult theirs;
  const Stats pcl_stats = Time(reps, [&](int) { theirs = PclClusters(cloud, params.landmark_merge_distance,
                                                                     params.landmark_min_observations); });
  const auto [matched, worst] = Match(ours, theirs.means, params.landmark_merge_distance);
  const std::string case_name = Fmt("%s: %zu sightings in %zu updates", what.c_str(), n, poses.size());
  Report("cluster", case_name, "ours: FeatureMapRecorder::add (landmarks only), per update", bench::Summarize(add_ms),
         Fmt("%zu clusters, %zu landmarks (>= %d sightings); %s", ours_clusters, ours.size(),
             params.landmark_min_observations, Accuracy(ours, truth, params.landmark_merge_distance).c_str()));
  Report("cluster", case_name, "ours: the whole recording", bench::Summarize(total_ms));
  Report("cluster", case_name, "PCL: search::KdTree + EuclideanClusterExtraction, once", pcl_stats,
         Fmt("%zu clusters, %zu landmarks; %s; %zu matched to ours within 50 mm (max %.1f mm)", theirs.all_clusters,
             theirs.means.size(), Accuracy(theirs.means, truth, params.landmark_merge_distance).c_str(), matched,
             1e3 * worst));
}

void RunCluster(const Drive& drive, int passes, int reps) {
  std::printf("\n## cluster: landmark sightings into landmarks (FeatureMapRecorder) vs EuclideanClusterExtraction\n\n");
  std::printf("| section | case | implementation | median / p95 (ms) | agreement, notes |\n|---|---|---|---|---|\n");
  std::vector<std::vector<PointLandmark>> sightings;
  for (const LandmarkObservation& o : drive.observations) sightings.push_back(o.points);
  RunClusterCase("corridor drive (the plugin's points)", drive.poses, sightings, drive.true_edges, passes, reps);

  // A larger recording: 400 edges in 40 m x 40 m (>= 0.3 m apart), each
  // seen 40 times with 1 cm noise, and 10 % spurious sightings, 8 per update.
  Rng rng(9);
  std::vector<Eigen::Vector2d> truth;
  while (truth.size() < 400) {
    const Eigen::Vector2d p(rng.uniform(0.0, 40.0), rng.uniform(0.0, 40.0));
    bool clear = true;
    for (const Eigen::Vector2d& t : truth) clear &= (t - p).norm() >= 0.3;
    if (clear) truth.push_back(p);
  }
  std::vector<Eigen::Vector2d> all;
  for (int s = 0; s < 40; ++s) {
    for (const Eigen::Vector2d& t : truth) all.emplace_back(t.x() + rng.gaussian(0.01), t.y() + rng.gaussian(0.01));
  }
  for (int s = 0; s < 1600; ++s) all.emplace_back(rng.uniform(0.0, 40.0), rng.uniform(0.0, 40.0));
  for (size_t k = all.size() - 1; k > 0; --k) std::swap(all[k], all[rng.uniformIndex(static_cast<uint32_t>(k + 1))]);
  std::vector<Pose2> poses;
  std::vector<std::vector<PointLandmark>> big;
  for (size_t k = 0; k < all.size(); k += 8) {
    poses.emplace_back(0.0, 0.0, 0.0);
    big.emplace_back();
    for (size_t q = k; q < std::min(all.size(), k + 8); ++q) {
      PointLandmark l;
      l.position = all[q];
      big.back().push_back(l);
    }
  }
  RunClusterCase("synthetic, 400 edges in 40 m x 40 m", poses, big, truth, std::max(1, passes / 2),
                 std::max(3, reps / 4));
}

int Main(int argc, char** argv) {
  int reps = 50;
  bool quick = false;
  std::string root, sections = "nn,assoc,voxel,cluster", map_yaml;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--reps") && k + 1 < argc) reps = std::atoi(argv[++k]);
    else if (!std::strcmp(argv[k], "--quick")) quick = true;
    else if (!std::strcmp(argv[k], "--sections") && k + 1 < argc) sections = argv[++k];
    else if (!std::strcmp(argv[k], "--root") && k + 1 < argc) root = argv[++k];
    else if (!std::strcmp(argv[k], "--map") && k + 1 < argc) map_yaml = argv[++k];
    else {
      std::fprintf(stderr,
                   "usage: pcl_comparison_bench [--reps R] [--quick] [--sections nn,assoc,voxel,cluster] "
                   "[--root PACKAGE_DIR] [--map MAP_YAML]\n");
      return 2;
    }
  }
  if (quick) reps = std::min(reps, 8);
  if (reps < 1) reps = 1;
  if (root.empty()) root = bench::PackageDirOfExecutable();
  if (map_yaml.empty()) {
    map_yaml = root + "/../shared/data/benchmark2d/intel/map.yaml";
    if (!std::ifstream(map_yaml)) map_yaml = root + "/maps/factory.yaml";
  }
  auto has = [&](const char* s) { return ("," + sections + ",").find(std::string(",") + s + ",") != std::string::npos; };
  std::printf("pcl_comparison_bench: PCL %s, g++ %s, single thread, %d repetitions\n", PCL_VERSION_PRETTY,
              __VERSION__, reps);
  std::printf("machine: %s (%ld CPUs online), load %s\n", bench::CpuModel().c_str(), sysconf(_SC_NPROCESSORS_ONLN),
              bench::LoadAverage().c_str());
  if (has("nn")) RunNearestNeighbour(map_yaml, reps, quick);
  if (has("assoc") || has("voxel") || has("cluster")) {
    const auto t0 = Clock::now();
    const Drive drive = MakeCorridorDrive(root, quick ? 60 : 183, has("assoc") || has("cluster"));
    std::printf("\ncorridor drive: %zu updates every 0.1 m, rendered in %.1f s (not timed)\n", drive.poses.size(),
                MsSince(t0, Clock::now()) / 1e3);
    if (has("assoc")) RunAssociation(drive, root + "/../shared/data/benchmark2d/intel/map.yaml", reps);
    if (has("voxel")) RunVoxel(drive, quick ? 2 : 5);
    if (has("cluster")) RunCluster(drive, quick ? 2 : 5, reps);
  }
  std::printf("\nload at the end: %s\n", bench::LoadAverage().c_str());
  return static_cast<int>(g_sink * 0.0);
}

}  // namespace
}  // namespace tag_amcl

int main(int argc, char** argv) { return tag_amcl::bench::RunReportingErrors("pcl_comparison_bench", tag_amcl::Main, argc, argv); }
