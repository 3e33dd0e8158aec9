#pragma once
// What the benchmarks that read the package's files or simulate scans on a
// map share (bench_support.h is the timing alone). Header-only.

#include <limits.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "tag_amcl/camera/omni_camera_model.h"
#include "tag_amcl/common/pose2.h"
#include "tag_amcl/common/random.h"
#include "tag_amcl/filter/laser_scan.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/map/occupancy_map.h"
#include "tag_amcl/sim/laser_simulator.h"
#include "tag_amcl/sim/omni_camera_renderer.h"
#include "tag_amcl/sim/scenario_loader.h"
#include "tag_amcl/sim/world.h"

namespace tag_amcl {
namespace bench {

// The repository of <workspace>/devel/lib/tag_amcl/<program>: where the
// workspace's package.xml really is (scripts/build.sh's workspace holds
// links to the repository's entries, and the repository's ../shared has the
// data); "." when it cannot be found.
inline std::string PackageDirOfExecutable() {
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n <= 0) return ".";
  std::string path(exe, static_cast<size_t>(n));
  for (int up = 0; up < 4; ++up) path = path.substr(0, path.find_last_of('/'));
  char resolved[PATH_MAX];
  if (!realpath((path + "/src/tag_amcl/package.xml").c_str(), resolved)) return ".";
  const std::string package_xml(resolved);
  return package_xml.substr(0, package_xml.find_last_of('/'));
}

// The mean of the centres of the map's free cells in *cx, *cy (0, 0 when
// none is free); returns how many are free.
inline size_t FreeCellCentroid(const OccupancyMap& map, double* cx, double* cy) {
  double sum_x = 0.0, sum_y = 0.0;
  size_t n = 0;
  for (int j = 0; j < map.height(); ++j) {
    for (int i = 0; i < map.width(); ++i) {
      if (!map.isFree(i, j)) continue;
      double wx, wy;
      map.cellCenter(i, j, &wx, &wy);
      sum_x += wx;
      sum_y += wy;
      ++n;
    }
  }
  *cx = sum_x / std::max<size_t>(n, 1);
  *cy = sum_y / std::max<size_t>(n, 1);
  return n;
}

// First occupied cell along the ray, by steps of a quarter cell; range_max
// (no return) when the ray leaves the map or travels range_max.
inline double CastRay(const OccupancyMap& map, double x, double y, double angle, double range_max) {
  const double step = 0.25 * map.resolution();
  const double c = std::cos(angle), s = std::sin(angle);
  for (double t = 0.0; t < range_max; t += step) {
    int i, j;
    map.worldToCell(x + c * t, y + s * t, &i, &j);
    if (!map.inBounds(i, j)) return range_max;
    if (map.isOccupied(i, j)) return t;
  }
  return range_max;
}

// The corridor scenario (<root>/scenarios/corridor.yaml): its world, laser
// and omnicamera (the model, a renderer, the mount in base_link), from which
// features_bench and pcl_comparison_bench simulate their inputs.
struct CorridorRig {
  explicit CorridorRig(const std::string& root)
      : scenario(LoadScenario(root + "/scenarios/corridor.yaml")),
        world(scenario.world, LoadMapFromYaml(scenario.world.map_yaml)),
        laser(scenario.laser, world),
        omni_model(scenario.omnicam.calibration),
        renderer(scenario.omnicam.render, scenario.omnicam.calibration,
                 scenario.omnicam.omnicam_in_base.toIsometry(), world),
        omnicam_in_base(scenario.omnicam.omnicam_in_base.x, scenario.omnicam.omnicam_in_base.y,
                        scenario.omnicam.omnicam_in_base.yaw) {}
  CorridorRig(const CorridorRig&) = delete;  // the sensors refer to world
  CorridorRig& operator=(const CorridorRig&) = delete;

  // The laser's scan with base_link at `base_in_map` (its noise from rng).
  LaserScan scanAt(const Pose2& base_in_map, Rng* rng) const {
    LaserScan s;
    laser.scan(base_in_map, rng, &s.ranges);
    s.angle_min = scenario.laser.angle_min;
    s.angle_increment = scenario.laser.angle_increment;
    s.range_min = scenario.laser.range_min;
    s.range_max = scenario.laser.range_max;
    s.laser_in_base = laser.laserInBase();
    return s;
  }

  const Scenario scenario;
  const World world;
  const LaserSimulator laser;
  const OmniCameraModel omni_model;
  OmniCameraRenderer renderer;
  const Pose2 omnicam_in_base;
};

}  // namespace bench
}  // namespace tag_amcl
