#include "tag_amcl/features/feature_map_io.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/yaml_file.h"

namespace tag_amcl {
namespace {

constexpr const char* kFormat = "tag_amcl_feature_map";
constexpr int kVersion = 1;
// Endpoints further than this from their line mean the entry is inconsistent.
constexpr double kEndpointTolerance = 0.01;  // m

std::string G(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.15g", v);
  return buffer;
}

class Reader {
 public:
  explicit Reader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw FeatureMapError("feature map " + file_ + ": " + (where.empty() ? "" : where + ": ") + what);
  }

  double number(const YAML::Node& node, const std::string& where, const std::string& key, bool required,
                double fallback = 0.0) const {
    const YAML::Node v = node[key];
    if (!v) {
      if (required) fail(where, "missing field '" + key + "'");
      return fallback;
    }
    double out = 0.0;
    try {
      out = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(where, "field '" + key + "' must be a number");
    }
    if (!std::isfinite(out)) fail(where, "field '" + key + "' must be finite");
    return out;
  }

  int integer(const YAML::Node& node, const std::string& where, const std::string& key, bool required,
              int fallback = 0) const {
    const YAML::Node v = node[key];
    if (!v) {
      if (required) fail(where, "missing field '" + key + "'");
      return fallback;
    }
    try {
      return v.as<int>();
    } catch (const YAML::Exception&) {
      fail(where, "field '" + key + "' must be an integer");
    }
  }

  // A sequence of exactly n numbers.
  std::vector<double> numbers(const YAML::Node& node, const std::string& where, const std::string& key,
                              size_t n) const {
    const YAML::Node v = node[key];
    if (!v) fail(where, "missing field '" + key + "'");
    if (!v.IsSequence() || v.size() != n) fail(where, "field '" + key + "' must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (size_t k = 0; k < n; ++k) {
      try {
        out.push_back(v[k].as<double>());
      } catch (const YAML::Exception&) {
        fail(where, "field '" + key + "' must be a list of " + std::to_string(n) + " numbers");
      }
      if (!std::isfinite(out.back())) fail(where, "field '" + key + "' must be finite");
    }
    return out;
  }

  const YAML::Node mapping(const YAML::Node& node, const std::string& where) const {
    if (!node.IsMap()) fail(where, "must be a mapping");
    return node;
  }

 private:
  std::string file_;
};

}  // namespace

void SaveFeatureMap(const FeatureMap& map, const std::string& yaml_path) {
  std::ofstream out(yaml_path);
  if (!out) throw FeatureMapError("feature map " + yaml_path + ": cannot be written");
  const FeatureGrid& g = map.grid();
  out << "# tag_amcl feature map (docs/features.md): walls as oriented lines\n"
         "# x cos(alpha) + y sin(alpha) = c (normal from the free side into the wall)\n"
         "# and landmark points, in the map frame.\n";
  out << "format: " << kFormat << "\nversion: " << kVersion << "\n";
  out << "grid: {origin: [" << G(g.origin.x) << ", " << G(g.origin.y) << ", " << G(g.origin.yaw)
      << "], cell_size: " << G(g.cell_size) << ", width: " << g.width << ", height: " << g.height
      << ", neighbourhood: " << g.neighbourhood << "}\n";
  out << "lines:" << (map.lines().empty() ? " []" : "") << "\n";
  for (const LineSegment& l : map.lines()) {
    out << "  - {alpha: " << G(l.alpha) << ", c: " << G(l.c) << ", start: [" << G(l.start.x()) << ", "
        << G(l.start.y()) << "], end: [" << G(l.end.x()) << ", " << G(l.end.y()) << "], inliers: " << l.inlier_count
        << ", var_alpha: " << G(l.var_alpha) << ", var_c: " << G(l.var_c) << ", cov_alpha_c: " << G(l.cov_alpha_c)
        << "}\n";
  }
  out << "points:" << (map.points().empty() ? " []" : "") << "\n";
  for (const MapPoint& p : map.points()) {
    out << "  - {x: " << G(p.position.x()) << ", y: " << G(p.position.y()) << ", kind: " << ToString(p.kind)
        << "}\n";
  }
  out.flush();
  if (!out) throw FeatureMapError("feature map " + yaml_path + ": writing failed");
}

FeatureMap LoadFeatureMap(const std::string& yaml_path) {
  const Reader r(yaml_path);
  YAML::Node root;
  std::string why;
  if (!ReadYamlMapping(yaml_path, &root, &why)) r.fail("", why);
  try {
    if (!root["format"] || root["format"].as<std::string>() != kFormat) {
      r.fail("", std::string("field 'format' must be ") + kFormat);
    }
  } catch (const YAML::Exception&) {
    r.fail("", std::string("field 'format' must be ") + kFormat);
  }
  const int version = r.integer(root, "", "version", true);
  if (version != kVersion) r.fail("", "version " + std::to_string(version) + " is not supported (only " +
                                       std::to_string(kVersion) + ")");
  if (!root["grid"]) r.fail("", "missing field 'grid'");
  const YAML::Node grid_node = r.mapping(root["grid"], "grid");
  FeatureGrid grid;
  const std::vector<double> origin = r.numbers(grid_node, "grid", "origin", 3);
  grid.origin = Pose2(origin[0], origin[1], origin[2]);
  grid.cell_size = r.number(grid_node, "grid", "cell_size", true);
  grid.width = r.integer(grid_node, "grid", "width", true);
  grid.height = r.integer(grid_node, "grid", "height", true);
  grid.neighbourhood = r.integer(grid_node, "grid", "neighbourhood", false, 1);
  const std::vector<std::string> grid_errors = ValidateFeatureGrid(grid);
  if (!grid_errors.empty()) r.fail("", grid_errors.front());

  std::vector<LineSegment> lines;
  if (root["lines"]) {
    if (!root["lines"].IsSequence()) r.fail("", "field 'lines' must be a list");
    for (size_t k = 0; k < root["lines"].size(); ++k) {
      const std::string where = "lines[" + std::to_string(k) + "]";
      const YAML::Node n = r.mapping(root["lines"][k], where);
      LineSegment l;
      l.alpha = NormalizeAngle(r.number(n, where, "alpha", true));
      l.c = r.number(n, where, "c", true);
      const std::vector<double> s = r.numbers(n, where, "start", 2), e = r.numbers(n, where, "end", 2);
      l.start = Eigen::Vector2d(s[0], s[1]);
      l.end = Eigen::Vector2d(e[0], e[1]);
      l.inlier_count = r.integer(n, where, "inliers", false, 0);
      l.var_alpha = r.number(n, where, "var_alpha", false);
      l.var_c = r.number(n, where, "var_c", false);
      l.cov_alpha_c = r.number(n, where, "cov_alpha_c", false);
      if (l.var_alpha < 0.0 || l.var_c < 0.0) r.fail(where, "variances must be >= 0");
      for (const auto& [name, p] : {std::make_pair("start", l.start), std::make_pair("end", l.end)}) {
        const double off = std::fabs(l.signedDistance(p));
        if (off > kEndpointTolerance) {
          r.fail(where, std::string(name) + " is " + FormatNumber(off) + " m off the line alpha/c (at most " +
                            FormatNumber(kEndpointTolerance) + ")");
        }
      }
      lines.push_back(l);
    }
  }
  std::vector<MapPoint> points;
  if (root["points"]) {
    if (!root["points"].IsSequence()) r.fail("", "field 'points' must be a list");
    for (size_t k = 0; k < root["points"].size(); ++k) {
      const std::string where = "points[" + std::to_string(k) + "]";
      const YAML::Node n = r.mapping(root["points"][k], where);
      MapPoint p;
      p.position = Eigen::Vector2d(r.number(n, where, "x", true), r.number(n, where, "y", true));
      std::string kind = "vertical_edge";
      if (n["kind"]) {
        try {
          kind = n["kind"].as<std::string>();
        } catch (const YAML::Exception&) {
          r.fail(where, "field 'kind' must be a string");
        }
      }
      if (!ParseMapPointKind(kind, &p.kind)) {
        r.fail(where, "kind '" + kind + "' must be corner, line_end or vertical_edge");
      }
      points.push_back(p);
    }
  }
  return FeatureMap(grid, std::move(lines), std::move(points));
}

}  // namespace tag_amcl
