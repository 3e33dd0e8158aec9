// features_bench: cost of the landmark features (Siemiątkowska; issue 6) on
// the `corridor` world, single thread, on the machine it runs on:
//   lines      Hough + regression of one S300 scan (541 beams)
//   edges      radial edges of one 640x480 omnicamera frame
//   points     edges met with lines
//   weighting  eq. 3 for N particles (prepare + log-likelihood, and the
//              whole reweight with exp and normalisation)
//   heading    main-direction histogram + cross-correlation
//   map        building the feature map of the corridor (and of the Intel
//              map when ../shared/data is there)
//   plugin     LandmarkReweighter as the filter calls it: a frame's edges
//              when it arrives (setOmniFrame, once per frame), and per
//              update headingHint + reweight (lines, points from the
//              frame's bearings, eq. 3, main directions) for N particles
// Goals (issue 6): edges <= 10 ms per frame, <= 1 ms per update at 2000.
//
// Usage: features_bench [--reps R] [--particles N] [--root PACKAGE_DIR]
// (the package is found from the executable's catkin workspace by default).

#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "bench_support.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/landmark_extractor.h"
#include "tag_amcl/features/landmark_reweighter.h"
#include "tag_amcl/features/landmark_weighting.h"
#include "tag_amcl/features/main_direction.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/scenario_loader.h"

namespace tag_amcl {
namespace {

using bench::Clock;
using bench::CpuModel;
using bench::MsSince;
using bench::Stats;

// Times `work(k)` for k = 0 .. reps - 1 (each call one repetition).
Stats Time(int reps, const std::function<void(int)>& work) { return bench::TimeIndexed(reps, 0, work); }

void Report(const char* name, const Stats& s, double goal_ms = -1.0) {
  std::printf("%-44s median %8.3f ms   p95 %8.3f ms", name, s.median, s.p95);
  if (goal_ms > 0.0) std::printf("   goal <= %.1f ms: %s", goal_ms, s.median <= goal_ms ? "PASS" : "FAIL");
  std::printf("\n");
}

int Main(int argc, char** argv) {
  int reps = 200, n_particles = 2000;
  std::string root;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--reps") && k + 1 < argc) reps = std::atoi(argv[++k]);
    else if (!std::strcmp(argv[k], "--particles") && k + 1 < argc) n_particles = std::atoi(argv[++k]);
    else if (!std::strcmp(argv[k], "--root") && k + 1 < argc) root = argv[++k];
    else {
      std::fprintf(stderr, "usage: features_bench [--reps R] [--particles N] [--root PACKAGE_DIR]\n");
      return 2;
    }
  }
  if (root.empty()) root = bench::PackageDirOfExecutable();
  if (reps < 1 || n_particles < 1) {
    std::fprintf(stderr, "features_bench: --reps and --particles must be >= 1\n");
    return 2;
  }
  std::printf("features_bench on %s, single thread, %d repetitions\n", CpuModel().c_str(), reps);

  bench::CorridorRig rig(root);

  // Inputs along the corridor's driven part (rendered once, not timed).
  Rng rng(1);
  const int n_inputs = 20;
  std::vector<Pose2> poses;
  std::vector<LaserScan> scans(n_inputs);
  std::vector<cv::Mat> images(n_inputs);
  for (int k = 0; k < n_inputs; ++k) {
    poses.emplace_back(10.0 + 0.9 * k, 1.0 + 0.2 * std::sin(k), 0.05 * std::cos(1.7 * k));
    scans[k] = rig.scanAt(poses[k], &rng);
    rig.renderer.render(poses[k], &rng, &images[k]);
  }
  std::printf("corridor world: scans of %zu beams, omnicamera %dx%d\n", scans[0].ranges.size(), images[0].cols,
              images[0].rows);

  LandmarkExtractorParams extractor_params;
  LandmarkExtractor extractor(extractor_params, &rig.omni_model, rig.omnicam_in_base);
  LinePointSet points;
  HoughLineExtractor lines_only(extractor_params.lines);
  std::vector<LineSegment> lines;
  int line_count = 0;
  Report("lines: Hough + regression, one scan", Time(reps, [&](int k) {
           ScanToLinePoints(scans[k % n_inputs], extractor_params.scan, &points);
           lines_only.extract(points, &lines);
           line_count += static_cast<int>(lines.size());
         }));
  std::printf("%-44s %.1f\n", "  lines per scan", static_cast<double>(line_count) / reps);

  VerticalEdgeDetector edges(extractor_params.edges, rig.omni_model, rig.omnicam_in_base);
  std::vector<VerticalEdgeBearing> bearings;
  int edge_count = 0;
  Report("edges: Sobel + radial Hough, one frame", Time(reps, [&](int k) {
           edges.detect(images[k % n_inputs], &bearings);
           edge_count += static_cast<int>(bearings.size());
         }), 10.0);
  std::printf("%-44s %.1f (of %zu band pixels)\n", "  edges per frame", static_cast<double>(edge_count) / reps,
              edges.bandPixels());

  std::vector<LandmarkObservation> observations(n_inputs);
  int point_count = 0;
  Report("whole extraction (scan + frame + points)", Time(reps, [&](int k) {
           extractor.extract(scans[k % n_inputs], &images[k % n_inputs], &observations[k % n_inputs]);
           point_count += static_cast<int>(observations[k % n_inputs].points.size());
         }));
  std::printf("%-44s %.1f\n", "  point landmarks per update", static_cast<double>(point_count) / reps);

  // The corridor's feature map, with the world's vertical edges (door frames).
  std::vector<Eigen::Vector2d> vertical_edges;
  for (const VerticalEdge& e : rig.world.verticalEdges()) vertical_edges.emplace_back(e.x, e.y);
  FeatureMap map;
  Report("map: build the corridor feature map", Time(3, [&](int) {
           map = BuildFeatureMap(rig.world.map(), FeatureMapBuildParams{}, vertical_edges);
         }));
  std::printf("%-44s %zu lines, %zu points (with %zu world vertical edges given)\n", "  corridor feature map", map.lines().size(),
              map.points().size(), vertical_edges.size());
  const std::string intel = root + "/../shared/data/benchmark2d/intel/map.yaml";
  if (std::ifstream(intel)) {
    const OccupancyMap intel_map = LoadMapFromYaml(intel);
    FeatureMap intel_features;
    Report("map: build the Intel feature map", Time(3, [&](int) {
             intel_features = BuildFeatureMap(intel_map, FeatureMapBuildParams{});
           }));
    std::printf("%-44s %zu lines, %zu points\n", "  Intel feature map", intel_features.lines().size(),
                intel_features.points().size());
  } else {
    std::printf("map: Intel map not found at %s (skipped)\n", intel.c_str());
  }

  // Weighting: a tracking cloud around each pose.
  LandmarkWeighting weighting(LandmarkWeightingParams{}, map);
  ParticleSet particles(n_particles);
  std::vector<double> ll(n_particles);
  auto draw = [&](int k) {
    particles.resize(n_particles);
    const Pose2& p = poses[k % n_inputs];
    for (int i = 0; i < n_particles; ++i) {
      particles.setPose(i, Pose2(p.x + rng.gaussian(0.2), p.y + rng.gaussian(0.2), p.yaw + rng.gaussian(0.05)));
    }
    particles.setUniformWeights();
  };
  std::vector<double> ll_ms, reweight_ms;
  int used = 0;
  for (int k = 0; k < reps; ++k) {
    draw(k);
    const LandmarkObservation& obs = observations[k % n_inputs];
    auto t0 = Clock::now();
    used += weighting.prepare(obs);
    weighting.computeLogLikelihood(particles, ll.data());
    ll_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t0 = Clock::now();
    weighting.reweight(obs, &particles);
    reweight_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  char name[96];
  std::snprintf(name, sizeof(name), "weighting: log-likelihood, %d particles", n_particles);
  Report(name, bench::Summarize(ll_ms), n_particles == 2000 ? 1.0 : -1.0);
  std::snprintf(name, sizeof(name), "weighting: reweight, %d particles", n_particles);
  Report(name, bench::Summarize(reweight_ms));
  std::printf("%-44s %.1f\n", "  features used per update", static_cast<double>(used) / reps);

  MainDirectionEstimator heading(MainDirectionParams{}, map);
  Report("heading: main-direction correlation", Time(reps, [&](int k) {
           const HeadingCorrection h = heading.estimate(observations[k % n_inputs].lines, poses[k % n_inputs]);
           if (!std::isfinite(h.offset)) std::printf("!");
         }));

  // The plugin's core as the filter calls it: the frame when it arrives,
  // then one update (hint + reweight) per scan, the set drawn around the
  // pose as above (its spread below heading_max_sigma_*: the hint's
  // correlation runs). Odometry = the pose, frame and scan at one stamp.
  LandmarkReweighter plugin(LandmarkReweighterParams{}, std::make_shared<const FeatureMap>(map));
  plugin.setOmniCamera(rig.scenario.omnicam.calibration, rig.omnicam_in_base);
  std::vector<double> frame_ms, update_ms;
  int update_points = 0;
  for (int k = 0; k < reps; ++k) {
    draw(k);
    const int in = k % n_inputs;
    const double stamp = 100.0 + 0.1 * k;
    auto t0 = Clock::now();
    plugin.setOmniFrame(images[in], stamp, &poses[in]);
    frame_ms.push_back(MsSince(t0, Clock::now()));
    ReweightContext context;
    context.stamp = stamp;
    context.scan = &scans[in];
    context.odom_pose = poses[in];
    context.estimate = poses[in];
    context.has_estimate = true;
    HeadingHint hint;
    t0 = Clock::now();
    plugin.headingHint(context, particles, &hint);
    plugin.reweight(context, &particles);
    update_ms.push_back(MsSince(t0, Clock::now()));
    update_points += plugin.lastUpdate().points;
  }
  Report("plugin: a frame arrives (its edges)", bench::Summarize(frame_ms), 10.0);
  std::snprintf(name, sizeof(name), "plugin: one update, %d particles", n_particles);
  Report(name, bench::Summarize(update_ms), n_particles == 2000 ? 1.0 : -1.0);
  std::printf("%-44s %.1f\n", "  point landmarks per update", static_cast<double>(update_points) / reps);
  return 0;
}

}  // namespace
}  // namespace tag_amcl

int main(int argc, char** argv) { return tag_amcl::bench::RunReportingErrors("features_bench", tag_amcl::Main, argc, argv); }
