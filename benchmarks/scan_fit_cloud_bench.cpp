// Cost of tag_amcl_node's ~scan_fit cloud (built only while subscribed): a
// 541-beam scan (the S300's) on a 40 m x 40 m map at 0.05 m, median / p95.
// Usage: scan_fit_cloud_bench [--quick]
#include <cstring>
#include <iostream>
#include <random>

#include "bench_support.h"
#include "tag_amcl/ros/scan_fit_cloud.h"

int main(int argc, char** argv) {
  using namespace tag_amcl;
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const int side = 800;  // cells
  std::vector<int8_t> cells(static_cast<size_t>(side) * side, 0);
  for (int k = 0; k < side; ++k) {  // the outer walls and a grid of walls every 5 m
    for (int wall = 0; wall < side; wall += 100) {
      cells[static_cast<size_t>(wall) * side + k] = 100;
      cells[static_cast<size_t>(k) * side + wall] = 100;
    }
  }
  const OccupancyMap map(side, side, 0.05, Pose2(), cells);
  const LikelihoodField field(map, 2.0);
  LaserScan scan;
  scan.angle_min = -135.0 * M_PI / 180.0;
  scan.angle_increment = 0.5 * M_PI / 180.0;
  scan.range_min = 0.1;
  scan.range_max = 29.0;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> range(0.5f, 12.0f);
  for (int i = 0; i < 541; ++i) scan.ranges.push_back(range(rng));
  const Pose2 pose(12.3, 17.8, 0.4);
  size_t points = 0;
  const bench::Stats stats = bench::TimeIt(quick ? 200 : 5000, 100, [&] {
    points += ScanFitCloud(scan, pose, field, "map", ros::Time(1.0)).width;
  });
  std::cout << "machine: " << bench::CpuModel() << ", load " << bench::LoadAverage() << "\n"
            << "scan_fit cloud, 541 beams: median " << stats.median << " ms, p95 " << stats.p95 << " ms ("
            << stats.reps << " reps; target median <= 0.1 ms: " << (stats.median <= 0.1 ? "PASS" : "FAIL") << ")\n";
  return points > 0 ? 0 : 1;
}
