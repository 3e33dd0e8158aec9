// tag_amcl_line_check: laser lines (features/hough_line_extractor.h) on the
// real scans of a benchmark2d case (Kümmerle et al. 2009 logs), each scan at
// the case's reference pose, checked against the case's map: how far the
// points of the extracted lines lie from the map's occupied cells.
//
// Reference poses: the rows of the case's gmapping_dense.csv with
// dt_to_corrected_scan == 0, i.e. the GMapping-corrected poses themselves
// (the other rows are bridged by raw odometry and are not a reference). Beam
// angles: the case's CARMEN increment (case.yaml notes: the corrected poses
// and the map fit it, not the bag's); laser mount: case.yaml laser_tf_in_base.
//
// For every extracted line, its inlier points are projected onto the line
// (the "line points"), moved into the map with the reference pose, and
// their distance to the nearest occupied cell is measured twice: to the
// cell's centre (what a likelihood field stores; a point exactly on a wall
// face is half a cell, 2.5 cm, from it) and to the cell's square (0 on the
// face). The raw scan points are measured the same way as a baseline: the
// part of the distance that is the reference pose's and the map's own.
//
// Then the lines are compared with the feature map built from the same
// occupancy map (features/feature_map_builder.h): each scan line, placed in
// the map, is matched with the map line of the same orientation (within 3
// deg) nearest to its points, and the signed perpendicular distance of its
// points to that map line is reported (> 0: behind the map's wall, i.e. the
// laser hits lie deeper than the map line), for the map lines on the cell
// faces (face_offset 0.5) and on the cell centres (0).
//
// Usage: tag_amcl_line_check --case DIR [--case DIR ...] [--max-range M] [--csv FILE]

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/common/command_line.h"
#include "tag_amcl/common/yaml_file.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/hough_line_extractor.h"
#include "tag_amcl/features/line_point_set.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/map/occupancy_map.h"
#include "tag_amcl/ros/msg_conversion.h"

namespace {

using tag_amcl::Pose2;

struct CaseInfo {
  std::string dir, name, bag, map, scan_topic;
  double angle_increment = 0.0;  // CARMEN
  Pose2 laser_in_base;
};

[[noreturn]] void Fail(const std::string& what) { throw std::runtime_error(what); }

CaseInfo ReadCase(const std::string& dir) {
  const std::string path = dir + "/case.yaml";
  YAML::Node root;
  std::string why;
  if (!tag_amcl::ReadYamlMapping(path, &root, &why)) Fail(path + ": " + why);
  CaseInfo c;
  c.dir = dir;
  try {
    c.name = root["name"].as<std::string>();
    c.bag = dir + "/" + root["bag"].as<std::string>();
    c.map = dir + "/" + root["map"].as<std::string>();
    c.scan_topic = root["scan_topic"] ? root["scan_topic"].as<std::string>() : "/scan";
    c.angle_increment = root["scan_angle_increment_carmen"].as<double>();
    const YAML::Node mount = root["laser_tf_in_base"];
    if (!mount || !mount.IsSequence() || mount.size() != 3) Fail(path + ": laser_tf_in_base must be [x, y, yaw]");
    c.laser_in_base = Pose2(mount[0].as<double>(), mount[1].as<double>(), mount[2].as<double>());
  } catch (const YAML::Exception& e) {
    Fail(path + ": missing or mistyped field (name, bag, map, scan_angle_increment_carmen, laser_tf_in_base): " +
         e.what());
  }
  return c;
}

// Stamp (microseconds) -> reference pose of base_link in the map.
std::map<long long, Pose2> ReadReferencePoses(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) Fail(csv_path + ": file does not exist or cannot be read");
  std::string line;
  std::getline(in, line);
  if (line.rfind("stamp,x,y,yaw,dt_to_corrected_scan", 0) != 0) {
    Fail(csv_path + ": header must be stamp,x,y,yaw,dt_to_corrected_scan");
  }
  std::map<long long, Pose2> poses;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    double v[5];
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4]) != 5) {
      Fail(csv_path + ": row " + std::to_string(row) + " is not five numbers");
    }
    if (v[4] == 0.0) poses[std::llround(v[0] * 1e6)] = Pose2(v[1], v[2], v[3]);
  }
  return poses;
}

// Distances from a map point to the nearest occupied cell: to its centre and
// to its square; `search` metres is the largest distance looked for.
struct CellDistance {
  double to_centre, to_square;
};

CellDistance NearestOccupied(const tag_amcl::OccupancyMap& map, double x, double y, double search) {
  int ci, cj;
  map.worldToCell(x, y, &ci, &cj);
  const double res = map.resolution(), half = 0.5 * res;
  const int reach = static_cast<int>(std::ceil(search / res));
  CellDistance best{search, search};
  for (int j = cj - reach; j <= cj + reach; ++j) {
    for (int i = ci - reach; i <= ci + reach; ++i) {
      if (!map.inBounds(i, j) || !map.isOccupied(i, j)) continue;
      double cx, cy;
      map.cellCenter(i, j, &cx, &cy);
      // In the grid's axes (the origin may be rotated).
      const double c = std::cos(map.origin().yaw), s = std::sin(map.origin().yaw);
      const double dx = c * (x - cx) + s * (y - cy), dy = -s * (x - cx) + c * (y - cy);
      best.to_centre = std::min(best.to_centre, std::hypot(dx, dy));
      best.to_square =
          std::min(best.to_square, std::hypot(std::max(std::fabs(dx) - half, 0.0), std::max(std::fabs(dy) - half, 0.0)));
    }
  }
  return best;
}

// Against one feature map: signed distances of the line points to the
// matched map line, and how many scan lines found one.
struct MapLineAgreement {
  double face_offset = 0.5;
  tag_amcl::FeatureMap map;
  std::vector<double> signed_distance;
  long long matched = 0, lines = 0;
};

// The map line matching a scan line already in the map frame, and the
// signed distances of `line_points` (map frame) to it; false if none.
bool MatchMapLine(const tag_amcl::FeatureMap& map, const tag_amcl::LineSegment& line,
                  const std::vector<Eigen::Vector2d>& line_points, std::vector<double>* distances) {
  int i, j;
  const Eigen::Vector2d mid = line.midpoint();
  if (!map.cellOf(mid.x(), mid.y(), &i, &j)) return false;
  int best = -1;
  double best_mean = 0.3;  // m, beyond this it is another wall
  for (const int k : map.lineCandidates(map.cellIndex(i, j))) {
    const tag_amcl::LineSegment& m = map.lines()[k];
    if (std::fabs(tag_amcl::AngleDiff(m.alpha, line.alpha)) > 3.0 * M_PI / 180.0) continue;
    double sum = 0.0;
    for (const Eigen::Vector2d& p : line_points) sum += std::fabs(m.signedDistance(p));
    const double mean = sum / line_points.size();
    if (mean < best_mean) {
      best_mean = mean;
      best = k;
    }
  }
  if (best < 0) return false;
  for (const Eigen::Vector2d& p : line_points) distances->push_back(map.lines()[best].signedDistance(p));
  return true;
}

struct Summary {
  std::vector<double> line_centre, line_square, raw_centre, raw_square, extract_ms;
  long long scans = 0, lines = 0, valid_points = 0, line_points = 0;
  size_t beams = 0;
};

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / v.size();
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
}

void RunCase(const CaseInfo& c, double max_range, std::ofstream* csv) {
  const tag_amcl::OccupancyMap map = tag_amcl::LoadMapFromYaml(c.map);
  const std::map<long long, Pose2> poses = ReadReferencePoses(c.dir + "/gmapping_dense.csv");
  rosbag::Bag bag;
  try {
    bag.open(c.bag, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    Fail("cannot open bag " + c.bag + ": " + e.what());
  }
  geometry_msgs::Transform mount = tag_amcl::ToTransformMsg(c.laser_in_base);
  tag_amcl::ScanPointParams point_params;
  point_params.max_range = max_range;
  tag_amcl::HoughLineExtractorParams line_params;  // the defaults the plugin uses
  tag_amcl::HoughLineExtractor extractor(line_params);
  tag_amcl::LinePointSet points;
  std::vector<tag_amcl::LineSegment> lines;
  std::vector<std::vector<int>> inliers;
  Summary s;
  std::vector<MapLineAgreement> agreements(2);
  agreements[1].face_offset = 0.0;
  for (MapLineAgreement& a : agreements) {
    tag_amcl::FeatureMapBuildParams build;
    build.face_offset = a.face_offset;
    a.map = tag_amcl::BuildFeatureMap(map, build);
  }
  std::vector<Eigen::Vector2d> line_points_in_map;
  const double search = 1.0;  // m
  rosbag::View view(bag, rosbag::TopicQuery(c.scan_topic));
  for (const rosbag::MessageInstance& m : view) {
    const sensor_msgs::LaserScan::ConstPtr msg = m.instantiate<sensor_msgs::LaserScan>();
    if (!msg) continue;
    const auto it = poses.find(std::llround(msg->header.stamp.toSec() * 1e6));
    if (it == poses.end()) continue;
    const Pose2& base_in_map = it->second;
    tag_amcl::LaserScan scan;
    if (!tag_amcl::ToCoreScan(*msg, mount, c.angle_increment, &scan)) Fail("laser tilted out of the plane");
    const auto t0 = std::chrono::steady_clock::now();
    tag_amcl::ScanToLinePoints(scan, point_params, &points);
    extractor.extract(points, &lines, &inliers);
    s.extract_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ++s.scans;
    s.beams = msg->ranges.size();
    s.lines += static_cast<long long>(lines.size());
    s.valid_points += static_cast<long long>(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      double x, y;
      base_in_map.transformPoint(points.x[i], points.y[i], &x, &y);
      const CellDistance d = NearestOccupied(map, x, y, search);
      s.raw_centre.push_back(d.to_centre);
      s.raw_square.push_back(d.to_square);
    }
    for (size_t k = 0; k < lines.size(); ++k) {
      const tag_amcl::LineSegment& l = lines[k];
      double sum_square = 0.0;
      line_points_in_map.clear();
      for (int i : inliers[k]) {
        // The inlier projected onto its line: a point of the extracted line.
        const Eigen::Vector2d p(points.x[i], points.y[i]);
        const Eigen::Vector2d on_line = p - l.signedDistance(p) * l.normal();
        double x, y;
        base_in_map.transformPoint(on_line.x(), on_line.y(), &x, &y);
        const CellDistance d = NearestOccupied(map, x, y, search);
        s.line_centre.push_back(d.to_centre);
        s.line_square.push_back(d.to_square);
        sum_square += d.to_square;
        ++s.line_points;
        line_points_in_map.emplace_back(x, y);
      }
      const tag_amcl::LineSegment line_in_map = tag_amcl::TransformLine(l, base_in_map);
      for (MapLineAgreement& a : agreements) {
        ++a.lines;
        if (MatchMapLine(a.map, line_in_map, line_points_in_map, &a.signed_distance)) ++a.matched;
      }
      if (csv) {
        *csv << c.name << "," << std::fixed << msg->header.stamp.toSec() << "," << k << "," << l.alpha << "," << l.c
             << "," << l.length() << "," << l.inlier_count << "," << l.rms_residual << ","
             << std::sqrt(l.var_alpha) << "," << std::sqrt(l.var_c) << "," << sum_square / inliers[k].size() << "\n";
      }
    }
  }
  if (s.scans == 0) Fail(c.bag + ": no scan matches a reference stamp of " + c.dir + "/gmapping_dense.csv");
  std::printf("case %s: %lld scans at their GMapping-corrected pose, map %s (%.3f m cells)\n", c.name.c_str(), s.scans,
              c.map.c_str(), map.resolution());
  std::printf("  lines per scan            %.2f (%lld lines)\n", static_cast<double>(s.lines) / s.scans, s.lines);
  std::printf("  points on lines           %.1f %% of %lld valid returns within %.0f m\n",
              100.0 * s.line_points / std::max(1LL, s.valid_points), s.valid_points, max_range);
  std::printf("  line points -> nearest occupied cell: to its face mean %.4f m, median %.4f, p90 %.4f; "
              "to its centre mean %.4f m, median %.4f\n",
              Mean(s.line_square), Quantile(s.line_square, 0.5), Quantile(s.line_square, 0.9), Mean(s.line_centre),
              Quantile(s.line_centre, 0.5));
  std::printf("  raw scan points (baseline):           to its face mean %.4f m, median %.4f, p90 %.4f; "
              "to its centre mean %.4f m, median %.4f\n",
              Mean(s.raw_square), Quantile(s.raw_square, 0.5), Quantile(s.raw_square, 0.9), Mean(s.raw_centre),
              Quantile(s.raw_centre, 0.5));
  for (const MapLineAgreement& a : agreements) {
    std::vector<double> magnitude;
    for (double d : a.signed_distance) magnitude.push_back(std::fabs(d));
    std::printf("  vs the map's lines (face_offset %.1f, %zu map lines): %.1f %% of scan lines matched; line points "
                "signed mean %+.4f m, mean |d| %.4f m, median |d| %.4f m\n",
                a.face_offset, a.map.lines().size(), 100.0 * a.matched / std::max(1LL, a.lines),
                Mean(a.signed_distance), Mean(magnitude), Quantile(magnitude, 0.5));
  }
  std::printf("  extraction per scan (%zu beams): median %.3f ms, p95 %.3f ms\n",
              s.beams, Quantile(s.extract_ms, 0.5), Quantile(s.extract_ms, 0.95));
}

void Usage() {
  std::cerr << "usage: tag_amcl_line_check --case DIR [--case DIR ...] [--max-range M] [--csv FILE]\n"
               "DIR is a benchmark2d case (case.yaml, the bag, map.yaml, gmapping_dense.csv).\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> cases;
  double max_range = 10.0;
  std::string csv_path;
  auto option = [&](tag_amcl::CommandLine& args) {
    if (args.is("--case")) cases.push_back(args.value());
    else if (args.is("--max-range")) max_range = std::atof(args.value().c_str());
    else if (args.is("--csv")) csv_path = args.value();
    else return false;
    return true;
  };
  const std::optional<int> status = tag_amcl::ReadCommandLine(argc, argv, "tag_amcl_line_check", Usage, option);
  if (status) return *status;
  if (cases.empty() || !(max_range > 0.0)) {
    Usage();
    return 2;
  }
  try {
    std::unique_ptr<std::ofstream> csv;
    if (!csv_path.empty()) {
      csv = std::make_unique<std::ofstream>(csv_path);
      if (!*csv) throw std::runtime_error("cannot write " + csv_path);
      *csv << "case,stamp,line,alpha,c,length,inliers,rms_residual,sd_alpha,sd_c,mean_face_distance\n";
    }
    for (const std::string& dir : cases) RunCase(ReadCase(dir), max_range, csv.get());
  } catch (const std::exception& e) {
    std::cerr << "tag_amcl_line_check: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
