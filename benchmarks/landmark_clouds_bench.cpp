// Cost of the landmark plugin's ~<name>/lines and ~<name>/points clouds
// (built only while subscribed): what an update of the plugin sees on a
// real building, median / p95. Sizes from the Intel and ACES logs
// (docs/features.md: 4.4 lines of >= 0.5 m per scan) and the simulated
// corridor (up to ~10 point landmarks per update), with longer lines than
// either (8 lines of 4 m) so that the figure is an upper bound.
// Usage: landmark_clouds_bench [--quick]
#include <cstring>
#include <iostream>
#include <random>

#include "bench_support.h"
#include "tag_amcl/ros/landmark_clouds.h"

int main(int argc, char** argv) {
  using namespace tag_amcl;
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> coordinate(-6.0, 6.0), angle(-M_PI, M_PI);
  std::vector<LineSegment> lines(8);
  for (LineSegment& line : lines) {
    line.start = Eigen::Vector2d(coordinate(rng), coordinate(rng));
    const double a = angle(rng);
    line.end = line.start + 4.0 * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  std::vector<PointLandmark> points(10);
  for (PointLandmark& point : points) {
    point.position = Eigen::Vector2d(coordinate(rng), coordinate(rng));
    point.covariance << 4e-4, 1e-4, 1e-4, 9e-4;
  }
  const Pose2 pose(12.3, 17.8, 0.4);
  size_t drawn = 0;
  const int reps = quick ? 200 : 5000;
  const bench::Stats line_stats = bench::TimeIt(reps, 100, [&] {
    drawn += LineCloud(lines, pose, "map", ros::Time(1.0)).width;
  });
  const bench::Stats point_stats = bench::TimeIt(reps, 100, [&] {
    drawn += PointLandmarkCloud(points, pose, "map", ros::Time(1.0)).width;
  });
  std::cout << "machine: " << bench::CpuModel() << ", load " << bench::LoadAverage() << "\n"
            << "lines cloud, 8 lines of 4 m (" << LineCloud(lines, pose, "map", ros::Time(1.0)).width
            << " points): median " << line_stats.median << " ms, p95 " << line_stats.p95 << " ms\n"
            << "points cloud, 10 point landmarks: median " << point_stats.median << " ms, p95 " << point_stats.p95
            << " ms (" << reps << " reps each; target: both together <= 0.1 ms: "
            << (line_stats.median + point_stats.median <= 0.1 ? "PASS" : "FAIL") << ")\n";
  return drawn > 0 ? 0 : 1;
}
