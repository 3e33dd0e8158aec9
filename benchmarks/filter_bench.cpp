// filter_bench: figures for the filter's hot paths, single thread, on the
// machine it runs on (DESIGN.md: "Benchmarks are programs, not tests: they
// print figures (median, p95) and the machine they ran on").
//
// Sections (benchmarks/README.md explains each line):
//   update   one filter update (ParticleFilter::applyMotion + applyMeasurement
//            + resample, each timed too) for N x beams, likelihood_field model
//   models   likelihood_field vs likelihood_field_prob vs beam at 2000 x 60
//   parts    what the three parts are made of (sensor loop vs weight update,
//            Gaussian draws, systematic resample vs KLD bins, cluster estimate)
//   memory   bytes per map cell of the LikelihoodField and of a Localizer
//   build    LikelihoodField build time on a generated 100 m x 100 m map
//
// Usage: filter_bench [--sections update,models,parts,memory,build]
//                     [--map MAP.yaml | --generated-map] [--quick] [--cpu K]
//        filter_bench --profile N:BEAMS[:MODEL] [--reps R]   (for perf/callgrind)
//        filter_bench --write-maps DIR                     (PNG of the generated maps)
//
// No ROS: only the core library (tag_amcl_core) and OpenCV, which it links.

#include <malloc.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench_scene.h"
#include "bench_support.h"
#include "tag_amcl/common/command_line.h"
#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/kld_sampling.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/filter/localizer.h"
#include "tag_amcl/filter/motion_model.h"
#include "tag_amcl/filter/particle_filter.h"
#include "tag_amcl/filter/pose_bins.h"
#include "tag_amcl/filter/pose_estimate.h"
#include "tag_amcl/filter/sensor_model.h"
#include "tag_amcl/filter/systematic_resampler.h"
#include "tag_amcl/map/likelihood_field.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {
namespace bench {
namespace {

// Keeps the optimiser from discarding a computed value.
template <typename T>
void DoNotOptimize(const T& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

// ---------------------------------------------------------------------------
// Machine and build description (timing and CPU: bench_support.h).

std::string ExecutablePath() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return "";
  buf[n] = '\0';
  return buf;
}

std::string DirName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

bool FileExists(const std::string& path) { return access(path.c_str(), R_OK) == 0; }

// The workspace of this binary: <ws>/devel/lib/tag_amcl/filter_bench.
std::string WorkspaceOfExecutable() {
  std::string dir = DirName(ExecutablePath());
  for (int k = 0; k < 3; ++k) dir = DirName(dir);
  return dir;
}

// CMAKE_BUILD_TYPE and its flags from the workspace's CMakeCache.txt (the core
// library was compiled by the same cache).
std::string CMakeBuildDescription() {
  const std::string cache = WorkspaceOfExecutable() + "/build/CMakeCache.txt";
  std::ifstream in(cache);
  if (!in) return "CMakeCache.txt not found next to the binary";
  std::string line, type, flags_common, compiler;
  std::vector<std::pair<std::string, std::string>> per_type;
  while (std::getline(in, line)) {
    auto value = [&line]() { return line.substr(line.find('=') + 1); };
    if (line.rfind("CMAKE_BUILD_TYPE:", 0) == 0) type = value();
    else if (line.rfind("CMAKE_CXX_FLAGS:", 0) == 0) flags_common = value();
    else if (line.rfind("CMAKE_CXX_COMPILER:", 0) == 0) compiler = value();
    else if (line.rfind("CMAKE_CXX_FLAGS_", 0) == 0) {
      const auto colon = line.find(':');
      per_type.emplace_back(line.substr(16, colon - 16), value());
    }
  }
  std::string type_flags;
  std::string upper = type;
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  for (const auto& [t, f] : per_type) {
    if (t == upper) type_flags = f;
  }
  return "CMAKE_BUILD_TYPE=" + (type.empty() ? std::string("(empty)") : type) + ", flags '" +
         Trim(flags_common + " " + type_flags) + " -Wall -Wextra', compiler " + compiler;
}

void PrintHeader(const std::string& map_description) {
  std::printf("tag_amcl filter_bench\n");
  std::printf("  cpu            : %s (%ld online CPUs, cpu MHz %s)\n", CpuModel().c_str(),
              sysconf(_SC_NPROCESSORS_ONLN), CpuMHz().c_str());
  std::printf("  compiler       : g++ %s, -std=c++%ld\n", __VERSION__, __cplusplus / 100 % 100);
  std::printf("  build          : %s\n", CMakeBuildDescription().c_str());
#if defined(NDEBUG) && defined(__OPTIMIZE__)
  std::printf("  this file      : optimised, NDEBUG");
#else
  std::printf("  this file      : NOT an optimised NDEBUG build: figures are meaningless");
#endif
#if defined(__AVX2__)
  std::printf(", AVX2 code\n");
#else
  std::printf(", baseline x86-64 code (SSE2; no -march)\n");
#endif
  std::printf("  threads        : 1 (the filter is single-threaded; OpenCV set to 1 thread)\n");
  std::printf("  load average   : %s (other processes share the CPUs)\n", LoadAverage().c_str());
  std::printf("  map            : %s\n", map_description.c_str());
}

// ---------------------------------------------------------------------------
// Maps.

// Paints axis-aligned rectangles (metres) into an occupancy grid.
class GridPainter {
 public:
  GridPainter(double size_x, double size_y, double resolution)
      : resolution_(resolution),
        width_(static_cast<int>(std::lround(size_x / resolution))),
        height_(static_cast<int>(std::lround(size_y / resolution))),
        cells_(static_cast<size_t>(width_) * height_, int8_t{-1}) {}

  void rect(double x0, double y0, double x1, double y1, int8_t value) {
    const int i0 = std::max(0, static_cast<int>(std::floor(x0 / resolution_ + 1e-9)));
    const int j0 = std::max(0, static_cast<int>(std::floor(y0 / resolution_ + 1e-9)));
    const int i1 = std::min(width_, static_cast<int>(std::ceil(x1 / resolution_ - 1e-9)));
    const int j1 = std::min(height_, static_cast<int>(std::ceil(y1 / resolution_ - 1e-9)));
    for (int j = j0; j < j1; ++j) {
      for (int i = i0; i < i1; ++i) cells_[static_cast<size_t>(j) * width_ + i] = value;
    }
  }
  void wall(double x0, double y0, double x1, double y1) { rect(x0, y0, x1, y1, 100); }
  void free(double x0, double y0, double x1, double y1) { rect(x0, y0, x1, y1, 0); }

  OccupancyMap build() { return OccupancyMap(width_, height_, resolution_, Pose2(), std::move(cells_)); }

 private:
  double resolution_;
  int width_, height_;
  std::vector<int8_t> cells_;
};

// An office floor: rows of rooms (3-6 m wide, 4-6 m deep, one 0.9 m door each,
// 1-3 desks or cabinets inside, seen as outlines) on both sides of 2 m
// corridors, crossed by a 2 m corridor every ~25 m; 0.1 m interior walls,
// 0.2 m outer walls, 1 m of unknown space around the building. Deterministic
// for a seed.
OccupancyMap GenerateOfficeMap(double size_x, double size_y, double resolution, uint64_t seed) {
  Rng rng(seed);
  GridPainter p(size_x, size_y, resolution);
  const double margin = 1.0, outer = 0.2, inner = 0.1, corridor = 2.0, door = 0.9;
  const double x_lo = margin + outer, x_hi = size_x - margin - outer;
  const double y_lo = margin + outer, y_hi = size_y - margin - outer;
  p.free(margin, margin, size_x - margin, size_y - margin);

  // Vertical corridors (x ranges).
  std::vector<std::pair<double, double>> vertical;
  for (double xc = x_lo + 12.0; xc + corridor < x_hi - 8.0; xc += 25.0) vertical.emplace_back(xc, xc + corridor);
  // A room [a, b] must keep clear of a corridor and its two side walls.
  auto overlaps = [inner](const std::pair<double, double>& v, double a, double b) {
    return b > v.first - inner && a < v.second + inner;
  };

  struct Room {
    double x0, y0, x1, y1;
    bool door_at_top;  // corridor above (door in the top wall) or below
  };
  std::vector<Room> rooms;
  std::vector<std::pair<double, double>> strips;  // y ranges of room strips
  // Bands: rooms (door on top) | wall | corridor | wall | rooms (door below) | wall.
  double y = y_lo;
  while (true) {
    const double d1 = rng.uniform(4.0, 6.0), d2 = rng.uniform(4.0, 6.0);
    const double need = d1 + inner + corridor + inner + d2 + inner;
    if (y + need > y_hi) break;
    const double s1_lo = y, s1_hi = y + d1;
    const double c_lo = s1_hi + inner, c_hi = c_lo + corridor;
    const double s2_lo = c_hi + inner, s2_hi = s2_lo + d2;
    p.wall(x_lo, s1_hi, x_hi, c_lo);                    // corridor wall below
    p.wall(x_lo, c_hi, x_hi, s2_lo);                    // corridor wall above
    if (s2_hi + inner < y_hi) p.wall(x_lo, s2_hi, x_hi, s2_hi + inner);  // back wall
    strips.emplace_back(s1_lo, s1_hi);
    strips.emplace_back(s2_lo, s2_hi);
    for (int side = 0; side < 2; ++side) {
      const double ya = side == 0 ? s1_lo : s2_lo, yb = side == 0 ? s1_hi : s2_hi;
      double x = x_lo;
      while (x < x_hi - 3.0) {
        double w = rng.uniform(3.0, 6.0);
        if (x + w > x_hi - 3.0) w = x_hi - x;
        const std::pair<double, double>* hit = nullptr;
        for (const auto& v : vertical) {
          if (overlaps(v, x, x + w)) {
            hit = &v;
            break;
          }
        }
        if (hit) {
          // Cut the room at the corridor and continue after its wall (x
          // always moves forward: after the cut, x >= the corridor's end).
          if (hit->first - inner - x > 2.5) rooms.push_back({x, ya, hit->first - inner, yb, side == 0});
          else if (x > x_lo + 0.01) p.free(x - inner, ya, x, yb);  // merge the sliver into the previous room
          x = std::max(x, hit->second + inner);
          continue;
        }
        rooms.push_back({x, ya, x + w, yb, side == 0});
        if (x + w < x_hi) p.wall(x + w, ya, x + w + inner, yb);
        x += w + inner;
      }
    }
    y = s2_hi + inner;
  }
  // What is left at the top: an open hall with pillars.
  if (y < y_hi - 2.0) {
    for (double px = x_lo + 3.0; px < x_hi - 1.0; px += 6.0) {
      for (double py = y + 2.0; py < y_hi - 1.0; py += 6.0) p.wall(px, py, px + 0.4, py + 0.4);
    }
  }
  // Vertical corridors through the room strips, walls on both sides.
  for (const auto& v : vertical) {
    p.free(v.first, y_lo, v.second, y_hi);
    for (const auto& s : strips) {
      p.wall(v.first - inner, s.first, v.first, s.second);
      p.wall(v.second, s.first, v.second + inner, s.second);
    }
  }
  // Doors and furniture.
  for (const Room& r : rooms) {
    const double dx = rng.uniform(r.x0 + 0.3, std::max(r.x0 + 0.3, r.x1 - door - 0.3));
    if (r.door_at_top) p.free(dx, r.y1 - 0.01, dx + door, r.y1 + inner + 0.01);
    else p.free(dx, r.y0 - inner - 0.01, dx + door, r.y0 + 0.01);
    const int items = 1 + static_cast<int>(rng.uniformIndex(3));
    for (int k = 0; k < items; ++k) {
      const double w = rng.uniform(0.5, 1.6), h = rng.uniform(0.4, 0.8);
      // In the half of the room away from the door, 0.3 m from the walls.
      const double fx0 = r.x0 + 0.3, fx1 = r.x1 - 0.3 - w;
      const double mid = 0.5 * (r.y0 + r.y1);
      const double fy0 = r.door_at_top ? r.y0 + 0.3 : mid, fy1 = r.door_at_top ? mid - h : r.y1 - 0.3 - h;
      if (fx1 <= fx0 || fy1 <= fy0) continue;
      const double fx = rng.uniform(fx0, fx1), fy = rng.uniform(fy0, fy1);
      // A SLAM map sees furniture as its outline (one cell thick).
      p.wall(fx, fy, fx + w, fy + h);
      p.free(fx + resolution, fy + resolution, fx + w - resolution, fy + h - resolution);
    }
  }
  // Outer walls last.
  p.wall(margin, margin, size_x - margin, y_lo);
  p.wall(margin, y_hi, size_x - margin, size_y - margin);
  p.wall(margin, margin, x_lo, size_y - margin);
  p.wall(x_hi, margin, size_x - margin, size_y - margin);
  return p.build();
}

struct MapCensus {
  double free = 0.0, occupied = 0.0, unknown = 0.0;  // fractions of cells
};

MapCensus Census(const OccupancyMap& map) {
  size_t f = 0, o = 0, u = 0;
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (map.isFree(i, j)) ++f;
      else if (map.isOccupied(i, j)) ++o;
      else ++u;
    }
  }
  const double n = static_cast<double>(map.width()) * map.height();
  return {f / n, o / n, u / n};
}

std::string Describe(const OccupancyMap& map) {
  const MapCensus c = Census(map);
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%d x %d cells at %.3f m (%.1f m x %.1f m); free %.1f %%, occupied %.1f %%, unknown %.1f %%",
                map.width(), map.height(), map.resolution(), map.width() * map.resolution(),
                map.height() * map.resolution(), 100.0 * c.free, 100.0 * c.occupied, 100.0 * c.unknown);
  return buf;
}

// Writes a map as an image (free white, occupied black, unknown grey; row 0
// at the top, as map_server images), for a look at the generated maps.
bool WriteMapImage(const OccupancyMap& map, const std::string& path) {
  cv::Mat image(map.height(), map.width(), CV_8U);
  for (int j = 0; j < map.height(); ++j) {
    uint8_t* row = image.ptr<uint8_t>(map.height() - 1 - j);
    for (int i = 0; i < map.width(); ++i) row[i] = map.isFree(i, j) ? 254 : map.isOccupied(i, j) ? 0 : 205;
  }
  return cv::imwrite(path, image);
}

// ---------------------------------------------------------------------------
// The simulated robot: a SICK S300 (541 beams over 270 deg, 0.5 deg apart)
// 0.1 m ahead of base_link, a true pose in free space, the scan ray-cast from
// it, and the odometry of one filter step (update_min_d of params_diff.yaml).

constexpr int kScanBeams = 541;
constexpr double kScanFov = 270.0 * M_PI / 180.0;
constexpr double kScanRangeMax = 30.0;  // m (S300 data output range; laser_max_range)
constexpr double kScanRangeMin = 0.1;
constexpr double kRangeNoise = 0.01;    // m, 1 sigma
constexpr double kSpreadXY = 0.2;       // m, particle cloud 1 sigma
constexpr double kSpreadYaw = 0.1;      // rad
const Pose2 kLaserInBase(0.1, 0.0, 0.0);
const Pose2 kOdomStep(0.1, 0.0, 0.05);  // odometry between two updates
const Pose2 kOdomBefore(3.0, -2.0, 0.7);

LaserScan SimulateScan(const OccupancyMap& map, const Pose2& base_in_map, Rng* rng) {
  LaserScan scan;
  scan.angle_min = -0.5 * kScanFov;
  scan.angle_increment = kScanFov / (kScanBeams - 1);
  scan.range_min = kScanRangeMin;
  scan.range_max = kScanRangeMax;
  scan.laser_in_base = kLaserInBase;
  const Pose2 laser_in_map = base_in_map * kLaserInBase;
  scan.ranges.resize(kScanBeams);
  for (int k = 0; k < kScanBeams; ++k) {
    const double angle = laser_in_map.yaw + scan.angle_min + k * scan.angle_increment;
    const double r = bench::CastRay(map, laser_in_map.x, laser_in_map.y, angle, kScanRangeMax);
    scan.ranges[k] = r >= kScanRangeMax
                         ? static_cast<float>(kScanRangeMax)
                         : static_cast<float>(std::clamp(r + rng->gaussian(kRangeNoise), kScanRangeMin,
                                                         kScanRangeMax - 0.01));
  }
  return scan;
}

int CountReturns(const LaserScan& scan) {
  int n = 0;
  for (float r : scan.ranges) n += r < scan.range_max ? 1 : 0;
  return n;
}

struct Scene {
  std::shared_ptr<const OccupancyMap> map;
  std::string map_description;
  std::unique_ptr<LikelihoodField> field;
  Pose2 pose_before;  // true base pose at the previous update
  Pose2 pose_now;     // true base pose now (scan taken here)
  LaserScan scan;
  LocalizerParams params;  // params_diff.yaml values (amcl names in comments)
};

LocalizerParams ReferenceParams() {
  // /work/shared/data/benchmark2d/params_diff.yaml (the repository's
  // reference parameter set for these buildings), laser limits of an S300.
  LocalizerParams p;
  p.motion.type = MotionModelType::kDiffCorrected;  // odom_model_type
  p.motion.alpha1 = p.motion.alpha2 = p.motion.alpha3 = p.motion.alpha4 = 0.05;
  p.laser.type = LaserModelType::kLikelihoodField;
  p.laser.beams.max_beams = 60;     // laser_max_beams
  p.laser.beams.min_range = 0.1;    // laser_min_range
  p.laser.beams.max_range = 30.0;   // laser_max_range
  p.laser.z_hit = 0.95;
  p.laser.z_rand = 0.05;
  p.laser.sigma_hit = 0.1;
  p.laser.likelihood_max_dist = 2.0;
  p.update_min_d = 0.1;
  p.update_min_a = 0.1;
  p.resample_interval = 1;
  return p;
}

// A true pose 0.6 m from any obstacle, after the odometry step still 0.5 m
// clear, from which every beam of the S300 returns; the candidate nearest to
// the centroid of the free space wins (a corridor or a room of the building).
bool ChooseTruePose(Scene* scene) {
  const OccupancyMap& map = *scene->map;
  const LikelihoodField& field = *scene->field;
  double cx, cy;
  const size_t n_free = bench::FreeCellCentroid(map, &cx, &cy);
  std::vector<std::pair<double, Pose2>> candidates;
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (!map.isFree(i, j)) continue;
      double wx, wy;
      map.cellCenter(i, j, &wx, &wy);
      if (field.distance(i, j) >= 0.6) candidates.push_back({0.0, Pose2(wx, wy, 0.3)});
    }
  }
  if (n_free == 0 || candidates.empty()) return false;
  for (auto& c : candidates) c.first = std::hypot(c.second.x - cx, c.second.y - cy);
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  Rng rng(7);
  int best_returns = -1;
  const size_t stride = std::max<size_t>(1, candidates.size() / 2000);
  for (size_t k = 0; k < candidates.size(); k += stride) {
    const Pose2 before = candidates[k].second;
    const Pose2 now = before * kOdomStep;
    int ni, nj;
    map.worldToCell(now.x, now.y, &ni, &nj);
    if (!map.inBounds(ni, nj) || !map.isFree(ni, nj) || field.distanceAt(now.x, now.y) < 0.5) continue;
    LaserScan scan = SimulateScan(map, now, &rng);
    const int returns = CountReturns(scan);
    if (returns > best_returns) {
      best_returns = returns;
      scene->pose_before = before;
      scene->pose_now = now;
      scene->scan = std::move(scan);
    }
    if (best_returns == kScanBeams) break;
  }
  return best_returns > 0;
}

std::string DefaultMapPath() {
  // The case map of the intel log (Kümmerle et al. 2009 benchmark), looked up
  // as the tests do: ../shared/data relative to the project root.
  std::vector<std::string> candidates;
  const std::string ws = WorkspaceOfExecutable();
  char resolved[4096];
  if (realpath((ws + "/src/tag_amcl").c_str(), resolved)) {
    candidates.push_back(std::string(resolved) + "/../shared/data/benchmark2d/intel/map.yaml");
  }
  candidates.push_back("../shared/data/benchmark2d/intel/map.yaml");
  candidates.push_back("/work/shared/data/benchmark2d/intel/map.yaml");
  for (const auto& c : candidates) {
    if (FileExists(c)) return c;
  }
  return "";
}

bool BuildScene(const std::string& map_arg, bool force_generated, Scene* scene) {
  scene->params = ReferenceParams();
  std::string path = force_generated ? "" : (map_arg.empty() ? DefaultMapPath() : map_arg);
  if (!path.empty()) {
    try {
      scene->map = std::make_shared<OccupancyMap>(LoadMapFromYaml(path));
      char resolved[4096];
      const std::string shown = realpath(path.c_str(), resolved) ? resolved : path;
      scene->map_description = shown + " (real map), " + Describe(*scene->map);
    } catch (const std::exception& e) {
      std::printf("  map %s could not be loaded (%s); using the generated map\n", path.c_str(), e.what());
      path.clear();
    }
  }
  if (path.empty()) {
    scene->map = std::make_shared<OccupancyMap>(GenerateOfficeMap(40.0, 40.0, 0.05, 1));
    scene->map_description =
        std::string("GENERATED 40 m x 40 m office (") +
        (force_generated ? "--generated-map" : "benchmark2d/intel/map.yaml not found") + "), " +
        Describe(*scene->map);
  }
  scene->field = std::make_unique<LikelihoodField>(*scene->map, scene->params.laser.likelihood_max_dist);
  return ChooseTruePose(scene);
}

// ---------------------------------------------------------------------------
// Section "update": one full filter update, and each part.

struct UpdateResult {
  Stats total, motion, sensor, resample;
  int beams = 0;
  double neff_fraction = 0.0;  // N_eff / N after the measurement (median rep)
  double mean_error = 0.0;     // m, mean of the resampled set vs the true pose
  size_t final_size = 0;
};

// The particle filter as the Localizer drives it, on one scene. Each
// repetition starts from a fresh tracking cloud (Gaussian 0.2 m / 0.1 rad
// around the true pose before the step; untimed), then times applyMotion
// (odometry step), applyMeasurement (the scan from the true pose after the
// step) and resample. min_particles = max_particles = N, so KLD keeps N.
class UpdateBench {
 public:
  UpdateBench(const Scene& scene, LaserModelType type, int n, int max_beams, uint64_t seed = 42)
      : scene_(scene), n_(n), rng_(seed) {
    laser_ = scene.params.laser;
    laser_.type = type;
    laser_.beams.max_beams = max_beams;
    sensor_ = CreateSensorModel(laser_, *scene.map, *scene.field);
    motion_ = CreateMotionModel(scene.params.motion);
    BeamSelectionParams selection = laser_.beams;
    selection.keep_max_range = sensor_->usesMaxRangeReadings();
    SelectBeams(scene.scan, selection, &beams_);
    ParticleFilterParams fp = scene.params.filter;
    fp.min_particles = fp.max_particles = n;
    filter_ = std::make_unique<ParticleFilter>(fp, *scene.map, &rng_);
    covariance_.setZero();
    covariance_(0, 0) = covariance_(1, 1) = kSpreadXY * kSpreadXY;
    covariance_(2, 2) = kSpreadYaw * kSpreadYaw;
  }

  int beams() const { return static_cast<int>(beams_.size()); }
  ParticleFilter& filter() { return *filter_; }
  SensorModel* sensor() { return sensor_.get(); }
  const SelectedBeams& selectedBeams() const { return beams_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  Rng* rng() { return &rng_; }

  void init() { filter_->initGaussian(scene_.pose_before, covariance_, n_); }
  void motion() { filter_->applyMotion(*motion_, kOdomBefore, kOdomBefore * kOdomStep); }
  void measure() { filter_->applyMeasurement(sensor_.get(), beams_); }
  void resample() { filter_->resample(); }

  UpdateResult run(int reps, int warmup) {
    std::vector<double> total, motion_ms, sensor_ms, resample_ms, neff;
    UpdateResult result;
    result.beams = beams();
    for (int r = 0; r < warmup + reps; ++r) {
      init();
      const auto t0 = Clock::now();
      motion();
      const auto t1 = Clock::now();
      measure();
      const auto t2 = Clock::now();
      const double n_eff = EffectiveSampleSize(filter_->particles());
      const auto t3 = Clock::now();
      resample();
      const auto t4 = Clock::now();
      if (r < warmup) continue;
      motion_ms.push_back(MsSince(t0, t1));
      sensor_ms.push_back(MsSince(t1, t2));
      resample_ms.push_back(MsSince(t3, t4));
      total.push_back(MsSince(t0, t2) + MsSince(t3, t4));
      neff.push_back(n_eff / n_);
    }
    result.total = Summarize(total);
    result.motion = Summarize(motion_ms);
    result.sensor = Summarize(sensor_ms);
    result.resample = Summarize(resample_ms);
    std::sort(neff.begin(), neff.end());
    result.neff_fraction = neff.empty() ? 0.0 : neff[neff.size() / 2];
    const ParticleSet& ps = filter_->particles();
    double mx = 0.0, my = 0.0;
    for (size_t i = 0; i < ps.size(); ++i) {
      mx += ps.x()[i];
      my += ps.y()[i];
    }
    result.final_size = ps.size();
    if (ps.size()) {
      mx /= ps.size();
      my /= ps.size();
    }
    result.mean_error = std::hypot(mx - scene_.pose_now.x, my - scene_.pose_now.y);
    return result;
  }

 private:
  const Scene& scene_;
  const int n_;
  Rng rng_;
  LaserModelParams laser_;
  std::unique_ptr<SensorModel> sensor_;
  std::unique_ptr<MotionModel> motion_;
  SelectedBeams beams_;
  std::unique_ptr<ParticleFilter> filter_;
  Eigen::Matrix3d covariance_;
};

int RepsFor(int n, int beams, bool quick) {
  const double work = static_cast<double>(n) * beams;
  int reps = work <= 5000.0 * 541 ? 200 : 60;
  if (quick) reps = std::max(10, reps / 10);
  return reps;
}

const char* PassFail(bool ok) { return ok ? "PASS" : "FAIL"; }

void PrintUpdateHeader() {
  std::printf("  %-22s %6s %5s %4s | %-17s | %-17s | %-17s | %-17s | %8s %6s\n", "model", "N",
              "beams", "reps", "update med/p95 ms", "motion med/p95", "sensor med/p95",
              "resample med/p95", "ns/(N*b)", "Neff/N");
}

void PrintUpdateRow(const char* model, int n, const UpdateResult& r, const char* verdict) {
  auto pair = [](const Stats& s) {
    static char buf[4][32];
    static int k = 0;
    k = (k + 1) % 4;
    std::snprintf(buf[k], sizeof(buf[k]), "%7.3f / %7.3f", s.median, s.p95);
    return buf[k];
  };
  const double ns_per = 1e6 * r.sensor.median / (static_cast<double>(n) * std::max(1, r.beams));
  std::printf("  %-22s %6d %5d %4d | %s | %s | %s | %s | %8.2f %6.3f %s\n", model, n, r.beams,
              r.total.reps, pair(r.total), pair(r.motion), pair(r.sensor), pair(r.resample), ns_per,
              r.neff_fraction, verdict);
}

void UpdateSection(const Scene& scene, bool quick) {
  std::printf("\n== update: ParticleFilter applyMotion + applyMeasurement + resample, likelihood_field ==\n");
  std::printf("  true pose (%.2f, %.2f, %.2f) -> (%.2f, %.2f, %.2f) after odometry step (%.2f m, %.2f rad);"
              " scan %d/%d returns\n",
              scene.pose_before.x, scene.pose_before.y, scene.pose_before.yaw, scene.pose_now.x,
              scene.pose_now.y, scene.pose_now.yaw, kOdomStep.x, kOdomStep.yaw, CountReturns(scene.scan),
              kScanBeams);
  std::printf("  cloud N(true pose, sigma %.2f m / %.2f rad) re-drawn before each rep (untimed);"
              " min_particles = max_particles = N (KLD keeps N); %s, alpha1-4 %.2f;"
              " sigma_hit %.2f, z_hit %.2f, z_rand %.2f, max_dist %.1f m; recovery off\n",
              kSpreadXY, kSpreadYaw, ToString(scene.params.motion.type).c_str(), scene.params.motion.alpha1,
              scene.params.laser.sigma_hit, scene.params.laser.z_hit, scene.params.laser.z_rand,
              scene.params.laser.likelihood_max_dist);
  std::printf("  update = motion + sensor + resample; ns/(N*b) = sensor median per particle-beam\n");
  PrintUpdateHeader();
  const int sizes[] = {500, 2000, 5000, 20000};
  const int beams[] = {60, 180, 541};
  for (int n : sizes) {
    for (int b : beams) {
      UpdateBench bench(scene, LaserModelType::kLikelihoodField, n, b);
      const UpdateResult r = bench.run(RepsFor(n, b, quick), quick ? 2 : 5);
      std::string verdict;
      if (n == 2000 && b == 60) verdict = std::string("target <= 0.25 ms: ") + PassFail(r.total.median <= 0.25);
      if (n == 5000 && b == 541) verdict = std::string("target <= 5 ms: ") + PassFail(r.total.median <= 5.0);
      PrintUpdateRow("likelihood_field", n, r, verdict.c_str());
      if (r.final_size != static_cast<size_t>(n)) std::printf("  !! resampled set has %zu particles\n", r.final_size);
      if (n == 2000 && b == 60) {
        std::printf("  (sanity 2000 x 60: mean of the resampled set %.3f m from the true pose)\n", r.mean_error);
      }
    }
  }
}

// ---------------------------------------------------------------------------
// Section "models".

void ModelsSection(const Scene& scene, bool quick) {
  std::printf("\n== models: sensor models compared at N = 2000, 60 beams (same scene) ==\n");
  PrintUpdateHeader();
  const std::pair<LaserModelType, const char*> models[] = {
      {LaserModelType::kLikelihoodField, "likelihood_field"},
      {LaserModelType::kLikelihoodFieldProb, "likelihood_field_prob"},
      {LaserModelType::kBeam, "beam"}};
  for (const auto& [type, name] : models) {
    UpdateBench bench(scene, type, 2000, 60);
    const UpdateResult r = bench.run(quick ? 20 : 200, quick ? 2 : 5);
    PrintUpdateRow(name, 2000, r, "");
  }
}

// ---------------------------------------------------------------------------
// Section "parts": what the three parts of an update are made of.

void PartsFor(const Scene& scene, int n, int b, bool quick) {
  const int reps = quick ? 20 : (n * b > 2000 * 60 ? 100 : 300);
  UpdateBench bench(scene, LaserModelType::kLikelihoodField, n, b);
  std::vector<double> ll(n);
  bench.init();
  bench.motion();
  const ParticleSet cloud = bench.filter().particles();  // after motion
  std::printf("  -- N = %d, %d beams (median / p95 ms over %d reps)\n", n, bench.beams(), reps);
  auto row = [](const char* what, const Stats& s, const char* note) {
    std::printf("     %-52s %8.4f / %8.4f  %s\n", what, s.median, s.p95, note);
  };

  // Motion: the Gaussian draws alone, sin+cos alone, and the whole model.
  Rng rng(3);
  const Stats gauss = TimeIt(reps, 5, [&] {
    double acc = 0.0;
    for (int i = 0; i < 3 * n; ++i) acc += rng.gaussian(0.05);
    DoNotOptimize(acc);
  });
  const Stats sincos = TimeIt(reps, 5, [&] {
    double acc = 0.0;
    const double* yaw = cloud.yaw();
    for (int i = 0; i < n; ++i) acc += std::cos(yaw[i] + 0.01) + std::sin(yaw[i] + 0.01);
    DoNotOptimize(acc);
  });
  const Stats motion = TimeIt(reps, 5, [&] {
    bench.filter().mutableParticles() = cloud;
    bench.motion();
  });
  MotionModelParams omni_params = scene.params.motion;
  omni_params.type = MotionModelType::kOmniCorrected;
  const std::unique_ptr<MotionModel> omni = CreateMotionModel(omni_params);
  const Stats omni_motion = TimeIt(reps, 5, [&] {
    bench.filter().mutableParticles() = cloud;
    bench.filter().applyMotion(*omni, kOdomBefore, kOdomBefore * kOdomStep);
  });
  const Stats copy_only = TimeIt(reps, 5, [&] { bench.filter().mutableParticles() = cloud; });
  row("motion: DifferentialMotionModel::apply (diff-corrected)", motion, "(incl. a copy of the set, below)");
  row("  copy of the particle set (bench overhead)", copy_only, "");
  row("  3N Rng::gaussian draws alone (ziggurat)", gauss, "");
  row("  N std::sin + std::cos alone", sincos, "");
  row("motion: OmniMotionModel::apply (omni-corrected, Robotino)", omni_motion, "(incl. the copy above)");

  // Sensor: the model's loop alone vs the filter's weight update around it.
  const Stats model = TimeIt(reps, 5, [&] {
    bench.sensor()->computeLogLikelihood(bench.selectedBeams(), cloud, ll.data());
    DoNotOptimize(ll[0]);
  });
  const Stats measure = TimeIt(reps, 5, [&] {
    bench.filter().mutableParticles() = cloud;
    bench.measure();
  });
  row("sensor: ParticleFilter::applyMeasurement", measure, "(incl. the copy above)");
  row("  LikelihoodFieldModel::computeLogLikelihood alone", model, "");
  {
    char note[64];
    std::snprintf(note, sizeof(note), "= %.2f ns per particle-beam",
                  1e6 * model.median / (static_cast<double>(n) * bench.beams()));
    row("  ", model, note);
  }

  // Resampling: systematic alone, KLD bins alone, the whole resample().
  bench.measure();
  const ParticleSet weighted = bench.filter().particles();
  ParticleSet out(n);
  PoseBins bins;
  const Stats systematic = TimeIt(reps, 5, [&] { SystematicResample(weighted, n, 0.37, &out); });
  SystematicResample(weighted, n, 0.37, &out);
  int n_bins = 0;
  const Stats binning = TimeIt(reps, 5, [&] {
    bins.reset(n);
    for (int i = 0; i < n; ++i) bins.insert(out.x()[i], out.y()[i], out.yaw()[i]);
    n_bins = bins.count();
  });
  const Stats resample = TimeIt(reps, 5, [&] {
    bench.filter().mutableParticles() = weighted;
    bench.resample();
  });
  row("resample: ParticleFilter::resample (KLD, min = max = N)", resample, "(incl. the copy above)");
  row("  SystematicResample alone", systematic, "");
  char note[96];
  std::snprintf(note, sizeof(note), "(%d bins occupied)", n_bins);
  row("  PoseBins reset + N inserts (KLD bin count) alone", binning, note);

  // What the Localizer also does on each update, outside the three parts.
  const Stats clusters = TimeIt(reps, 5, [&] {
    auto c = bench.filter().clusters();
    DoNotOptimize(c.size());
  });
  row("estimate: ParticleFilter::clusters() (Localizer, every update)", clusters, "");
  SelectedBeams selected;
  BeamSelectionParams selection = scene.params.laser.beams;
  selection.max_beams = b;
  const Stats select = TimeIt(reps, 5, [&] { SelectBeams(scene.scan, selection, &selected); });
  row("scan: SelectBeams (541 readings -> beams)", select, "");

  // The KLD bound this cloud would get with adaptive sizing (for reference).
  const int bound = KldSampleBound(n_bins, scene.params.filter.kld_err, scene.params.filter.kld_z, 1,
                                   10000000);
  std::printf("     KLD bound for %d bins (kld_err %.2f, kld_z %.2f): %d particles"
              " (the timing above keeps N fixed)\n",
              n_bins, scene.params.filter.kld_err, scene.params.filter.kld_z, bound);
}

void PartsSection(const Scene& scene, bool quick) {
  std::printf("\n== parts: what motion, sensor and resampling are made of (likelihood_field) ==\n");
  PartsFor(scene, 2000, 60, quick);
  PartsFor(scene, 5000, 541, quick);
}

// ---------------------------------------------------------------------------
// Section "memory".

// Heap bytes in use (arena + mmapped blocks).
size_t HeapInUse() {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
#else
  // glibc < 2.33 (Ubuntu 20.04's and Debian 11's 2.31) has no mallinfo2;
  // mallinfo's int fields (read unsigned) wrap at 4 GiB, far above what the benchmark uses.
  const struct mallinfo mi = mallinfo();
  return static_cast<size_t>(static_cast<unsigned int>(mi.uordblks)) +
         static_cast<size_t>(static_cast<unsigned int>(mi.hblkhd));
#endif
}

long StatusKb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t len = std::strlen(key);
  while (std::getline(in, line)) {
    if (line.compare(0, len, key) == 0) return std::atol(line.c_str() + len);
  }
  return -1;
}

// Resets VmHWM (peak RSS) to the current RSS; false when the kernel refuses.
bool ResetPeakRss() {
  std::ofstream out("/proc/self/clear_refs");
  if (!out) return false;
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

void MemoryFor(const std::string& label, std::shared_ptr<const OccupancyMap> map) {
  const double cells = static_cast<double>(map->width()) * map->height();
  const MapCensus census = Census(*map);
  std::printf("  -- %s: %s\n", label.c_str(), Describe(*map).c_str());

  size_t h0 = HeapInUse();
  auto field = std::make_unique<LikelihoodField>(*map, 2.0);
  const size_t field_heap = HeapInUse() - h0;
  std::printf("     LikelihoodField::bytesPerCell()                 %6.2f B/cell   target <= 4: %s\n",
              static_cast<double>(field->bytesPerCell()), PassFail(field->bytesPerCell() <= 4));
  std::printf("     LikelihoodField heap after construction          %6.2f B/cell\n", field_heap / cells);
  field.reset();

  LocalizerParams params = ReferenceParams();
  params.filter.min_particles = 500;
  params.filter.max_particles = 5000;  // amcl's default maximum
  const bool peak_ok = ResetPeakRss();
  const long rss0 = StatusKb("VmRSS:");
  h0 = HeapInUse();
  auto localizer = std::make_unique<Localizer>(params, map);
  const size_t localizer_heap = HeapInUse() - h0;
  const long hwm = StatusKb("VmHWM:");
  const double particles_bytes = 5000.0 * (2 * 4 * sizeof(double) + sizeof(double));
  std::printf("     Localizer (max_particles 5000) heap              %6.2f B/cell   (%.1f MB)  "
              "<= 4: %s\n",
              localizer_heap / cells, localizer_heap / 1e6, PassFail(localizer_heap / cells <= 4.0));
  // The free-space index is run-length (one pair of uint32 per horizontal
  // run of free cells, FreeSpaceSampler).
  size_t runs = 0;
  for (int j = 0; j < map->height(); ++j) {
    bool in_run = false;
    for (int i = 0; i < map->width(); ++i) {
      const bool f = map->isFree(i, j);
      runs += f && !in_run ? 1 : 0;
      in_run = f;
    }
  }
  std::printf("       accounted: field 2.00 + free-space runs %.3f (%zu runs x 8 B, %.1f %% free cells)"
              " + particles/bins %.3f B/cell\n",
              8.0 * runs / cells, runs, 100.0 * census.free, particles_bytes / cells);
  std::printf("       + the OccupancyMap the Localizer shares (int8 cells): %.2f B/cell -> %.2f B/cell"
              " with the map\n",
              1.0, localizer_heap / cells + 1.0);
  if (peak_ok && rss0 > 0 && hwm > 0) {
    std::printf("       peak RSS growth while constructing (OpenCV temporaries): %.2f B/cell\n",
                (hwm - rss0) * 1024.0 / cells);
  } else {
    std::printf("       peak RSS growth: not measurable (/proc/self/clear_refs refused)\n");
  }
}

void MemorySection(const Scene& scene) {
  std::printf("\n== memory: bytes per map cell ==\n");
  // Fixed mmap threshold: every large block is mmapped and unmapped when
  // freed, so RSS (and its peak) follows what is really allocated.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  mallopt(M_TRIM_THRESHOLD, 128 * 1024);
  MemoryFor("benchmark map", scene.map);
  MemoryFor("generated 100 m x 100 m office",
            std::make_shared<OccupancyMap>(GenerateOfficeMap(100.0, 100.0, 0.05, 2)));
}

// ---------------------------------------------------------------------------
// Section "build".

void BuildSection(const Scene& scene, bool quick) {
  std::printf("\n== build: LikelihoodField construction, generated 100 m x 100 m office at 0.05 m ==\n");
  const auto t0 = Clock::now();
  auto map = std::make_shared<OccupancyMap>(GenerateOfficeMap(100.0, 100.0, 0.05, 2));
  std::printf("  map: %s (generated in %.0f ms)\n", Describe(*map).c_str(), MsSince(t0, Clock::now()));
  const int runs = quick ? 3 : 7;
  const double max_dist = scene.params.laser.likelihood_max_dist;
  cv::setNumThreads(1);
  const Stats field = TimeIt(runs, 1, [&] {
    LikelihoodField f(*map, max_dist);
    DoNotOptimize(f.data());
  });
  // Its stages, replicated here: occupancy -> mask, OpenCV's exact EDT, quantise.
  cv::Mat mask(map->height(), map->width(), CV_8U), dist;
  const Stats masking = TimeIt(runs, 1, [&] {
    for (int j = 0; j < map->height(); ++j) {
      uint8_t* row = mask.ptr<uint8_t>(j);
      for (int i = 0; i < map->width(); ++i) row[i] = map->isOccupied(i, j) ? 0 : 255;
    }
  });
  const Stats edt = TimeIt(runs, 1, [&] {
    cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  });
  std::vector<uint16_t> codes(static_cast<size_t>(map->width()) * map->height());
  const Stats quantise = TimeIt(runs, 1, [&] {
    const double q_per_cell = map->resolution() / LikelihoodField::kQuantumMetres;
    const uint16_t max_code = static_cast<uint16_t>(std::lround(max_dist / LikelihoodField::kQuantumMetres));
    for (int j = 0; j < map->height(); ++j) {
      const float* row = dist.ptr<float>(j);
      uint16_t* out = &codes[static_cast<size_t>(j) * map->width()];
      for (int i = 0; i < map->width(); ++i) {
        out[i] = static_cast<uint16_t>(std::lround(std::min<double>(row[i] * q_per_cell, max_code)));
      }
    }
  });
  // The same without the libm call: q >= 0, so truncating q + 0.5 rounds
  // half away from zero exactly like lround.
  std::vector<uint16_t> codes_fast(codes.size());
  const Stats quantise_fast = TimeIt(runs, 1, [&] {
    const double q_per_cell = map->resolution() / LikelihoodField::kQuantumMetres;
    const double max_code = static_cast<double>(std::lround(max_dist / LikelihoodField::kQuantumMetres));
    for (int j = 0; j < map->height(); ++j) {
      const float* row = dist.ptr<float>(j);
      uint16_t* out = &codes_fast[static_cast<size_t>(j) * map->width()];
      for (int i = 0; i < map->width(); ++i) {
        out[i] = static_cast<uint16_t>(std::min<double>(row[i] * q_per_cell, max_code) + 0.5);
      }
    }
  });
  size_t mismatches = 0;
  for (size_t k = 0; k < codes.size(); ++k) mismatches += codes[k] != codes_fast[k] ? 1 : 0;
  const Stats edt3 = TimeIt(runs, 1, [&] {
    cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_5, CV_32F);
  });
  char title[128];
  std::printf("  %-62s %9s %9s\n", "", "median ms", "p95 ms");
  auto row = [](const char* what, const Stats& s) {
    std::printf("  %-62s %9.1f %9.1f\n", what, s.median, s.p95);
  };
  std::snprintf(title, sizeof(title), "LikelihoodField(map, %.1f m), 1 thread, %d runs", max_dist, runs);
  row(title, field);
  row("  occupancy -> CV_8U mask (replicated)", masking);
  row("  cv::distanceTransform DIST_L2 / DIST_MASK_PRECISE (replicated)", edt);
  row("  clip + lround to uint16 mm (replicated)", quantise);
  std::snprintf(title, sizeof(title), "  (prototype: same clip, truncate(q + 0.5) for lround; %zu differ)", mismatches);
  row(title, quantise_fast);
  row("  (for reference: DIST_MASK_5, approximate, 1 thread)", edt3);
  cv::setNumThreads(-1);
  const Stats field_mt = TimeIt(std::max(3, runs / 2), 1, [&] {
    LikelihoodField f(*map, max_dist);
    DoNotOptimize(f.data());
  });
  std::snprintf(title, sizeof(title), "LikelihoodField with OpenCV's default %d threads", cv::getNumThreads());
  row(title, field_mt);
  cv::setNumThreads(1);
  LocalizerParams params = ReferenceParams();
  params.filter.max_particles = 5000;
  const Stats localizer = TimeIt(3, 0, [&] {
    Localizer l(params, map);
    DoNotOptimize(l.likelihoodField().data());
  });
  row("Localizer construction (field + free-space index + filter), 1 thread", localizer);
}

// ---------------------------------------------------------------------------
int Profile(const Scene& scene, const std::string& spec, int reps) {
  int n = 0, b = 0;
  char model[64] = "likelihood_field";
  if (std::sscanf(spec.c_str(), "%d:%d:%63s", &n, &b, model) < 2 || n <= 0 || b <= 0) {
    std::fprintf(stderr, "--profile wants N:BEAMS[:MODEL], got '%s'\n", spec.c_str());
    return 2;
  }
  LaserModelType type;
  if (!ParseLaserModelType(model, &type)) {
    std::fprintf(stderr, "unknown model '%s'\n", model);
    return 2;
  }
  UpdateBench bench(scene, type, n, b);
  bench.init();
  const ParticleSet cloud = bench.filter().particles();
  if (reps <= 0) reps = std::max(50, static_cast<int>(2e9 / (static_cast<double>(n) * (b + 40) * 2.0)));
  std::printf("profile: %s, N = %d, %d beams, %d updates\n", model, n, bench.beams(), reps);
  std::vector<double> samples;
  samples.reserve(reps);
  for (int r = 0; r < reps; ++r) {
    bench.filter().mutableParticles() = cloud;
    const auto t0 = Clock::now();
    bench.motion();
    bench.measure();
    bench.resample();
    samples.push_back(MsSince(t0, Clock::now()));
  }
  const Stats s = Summarize(samples);
  std::printf("update median %.4f ms, p95 %.4f ms\n", s.median, s.p95);
  return 0;
}

}  // namespace
}  // namespace bench
}  // namespace tag_amcl

int main(int argc, char** argv) {
  using namespace tag_amcl::bench;
  std::string map_arg, profile_spec;
  std::set<std::string> sections;
  bool quick = false, generated = false;
  int reps = 0, cpu = -1;
  tag_amcl::CommandLine args(argc, argv);
  try {
    while (args.next()) {
      if (args.is("--map")) map_arg = args.value();
      else if (args.is("--generated-map")) generated = true;
      else if (args.is("--quick")) quick = true;
      else if (args.is("--profile")) profile_spec = args.value();
      else if (args.is("--reps")) reps = std::atoi(args.value().c_str());
      else if (args.is("--cpu")) cpu = std::atoi(args.value().c_str());
      else if (args.is("--write-maps")) {
        const std::string dir = args.value();
        const bool ok = WriteMapImage(GenerateOfficeMap(40.0, 40.0, 0.05, 1), dir + "/office_40m.png") &&
                        WriteMapImage(GenerateOfficeMap(100.0, 100.0, 0.05, 2), dir + "/office_100m.png");
        std::printf("%s %s/office_40m.png and office_100m.png\n", ok ? "wrote" : "could not write", dir.c_str());
        return ok ? 0 : 1;
      } else if (args.is("--sections")) {
        std::stringstream ss(args.value());
        std::string item;
        while (std::getline(ss, item, ',')) sections.insert(item);
      } else if (args.isHelp()) {
        std::printf("usage: filter_bench [--sections update,models,parts,memory,build]\n"
                    "                    [--map MAP.yaml | --generated-map] [--quick] [--cpu K]\n"
                    "       filter_bench --profile N:BEAMS[:MODEL] [--reps R]\n"
                    "       filter_bench --write-maps DIR   (PNG of the generated maps)\n");
        return 0;
      } else {
        std::fprintf(stderr, "unknown argument '%s' (try --help)\n", args.option().c_str());
        return 2;
      }
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  if (sections.empty()) sections = {"update", "models", "parts", "memory", "build"};
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof(set), &set) != 0) std::perror("sched_setaffinity");
  }
  cv::setNumThreads(1);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // line-buffered: progress shows through tee

  Scene scene;
  if (!BuildScene(map_arg, generated, &scene)) {
    std::fprintf(stderr, "no free pose with a full scan found in the map\n");
    return 1;
  }
  if (!profile_spec.empty()) return Profile(scene, profile_spec, reps);

  PrintHeader(scene.map_description);
  if (cpu >= 0) std::printf("  pinned to CPU  : %d\n", cpu);
  const auto t0 = Clock::now();
  if (sections.count("update")) UpdateSection(scene, quick);
  if (sections.count("models")) ModelsSection(scene, quick);
  if (sections.count("parts")) PartsSection(scene, quick);
  if (sections.count("memory")) MemorySection(scene);
  if (sections.count("build")) BuildSection(scene, quick);
  std::printf("\nload average at the end: %s; total %.1f s\n", LoadAverage().c_str(),
              MsSince(t0, Clock::now()) / 1000.0);
  return 0;
}
