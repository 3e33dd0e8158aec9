#include "tag_amcl/features/feature_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/validation.h"

namespace tag_amcl {
namespace {

using CellId = std::pair<int, int>;  // (cell, feature id)

}  // namespace

bool ParseMapPointKind(const std::string& name, MapPointKind* kind) {
  if (name == "corner") *kind = MapPointKind::kCorner;
  else if (name == "line_end") *kind = MapPointKind::kLineEnd;
  else if (name == "vertical_edge") *kind = MapPointKind::kVerticalEdge;
  else return false;
  return true;
}

std::string ToString(MapPointKind kind) {
  switch (kind) {
    case MapPointKind::kCorner: return "corner";
    case MapPointKind::kLineEnd: return "line_end";
    case MapPointKind::kVerticalEdge: return "vertical_edge";
  }
  return "?";
}

std::vector<std::string> ValidateFeatureGrid(const FeatureGrid& g, const std::string& prefix) {
  std::vector<std::string> errors;
  if (!(g.cell_size > 0.0)) errors.push_back(prefix + "cell_size (" + FormatNumber(g.cell_size) + ") must be > 0");
  if (g.width < 1) errors.push_back(prefix + "width (" + FormatNumber(g.width) + ") must be >= 1");
  if (g.height < 1) errors.push_back(prefix + "height (" + FormatNumber(g.height) + ") must be >= 1");
  if (g.neighbourhood < 0 || g.neighbourhood > 5) {
    errors.push_back(prefix + "neighbourhood (" + FormatNumber(g.neighbourhood) + ") must be in [0, 5]");
  }
  if (!g.origin.isFinite()) errors.push_back(prefix + "origin must be finite");
  if (g.width > 0 && g.height > 0 && static_cast<double>(g.width) * g.height > 5e7) {
    errors.push_back(prefix + "width x height (" + FormatNumber(static_cast<double>(g.width) * g.height) +
                     " cells) must be <= 5e7: use a larger cell_size");
  }
  return errors;
}

FeatureMap::FeatureMap(const FeatureGrid& grid, std::vector<LineSegment> lines, std::vector<MapPoint> points)
    : grid_(grid), lines_(std::move(lines)), points_(std::move(points)) {
  const std::vector<std::string> errors = ValidateFeatureGrid(grid);
  ThrowIfInvalid("", errors);
  cos_ = std::cos(grid_.origin.yaw);
  sin_ = std::sin(grid_.origin.yaw);
  inv_cell_ = 1.0 / grid_.cell_size;
  for (const LineSegment& l : lines_) {
    line_alpha_.push_back(l.alpha);
    line_cos_.push_back(std::cos(l.alpha));
    line_sin_.push_back(std::sin(l.alpha));
    line_c_.push_back(l.c);
  }
  for (const MapPoint& p : points_) {
    point_x_.push_back(p.position.x());
    point_y_.push_back(p.position.y());
  }
  index();
}

void FeatureMap::index() {
  const int cells = grid_.width * grid_.height;
  auto compress = [cells](std::vector<CellId>* pairs, CellLists* out) {
    std::sort(pairs->begin(), pairs->end());
    pairs->erase(std::unique(pairs->begin(), pairs->end()), pairs->end());
    out->start.assign(cells + 1, 0);
    out->ids.clear();
    out->ids.reserve(pairs->size());
    for (const CellId& p : *pairs) {
      ++out->start[p.first + 1];
      out->ids.push_back(p.second);
    }
    for (int k = 0; k < cells; ++k) out->start[k + 1] += out->start[k];
  };
  auto spread = [this](const std::vector<CellId>& pairs) {
    std::vector<CellId> near;
    const int r = grid_.neighbourhood;
    near.reserve(pairs.size() * (2 * r + 1) * (2 * r + 1));
    for (const CellId& p : pairs) {
      const int i = p.first % grid_.width, j = p.first / grid_.width;
      for (int dj = -r; dj <= r; ++dj) {
        for (int di = -r; di <= r; ++di) {
          const int ii = i + di, jj = j + dj;
          if (ii < 0 || jj < 0 || ii >= grid_.width || jj >= grid_.height) continue;
          near.emplace_back(cellIndex(ii, jj), p.second);
        }
      }
    }
    return near;
  };

  // A line falls in every cell its segment crosses (sampled at a quarter cell).
  std::vector<CellId> line_pairs;
  for (size_t id = 0; id < lines_.size(); ++id) {
    const LineSegment& l = lines_[id];
    const double length = l.length();
    const int steps = std::max(1, static_cast<int>(std::ceil(length / (0.25 * grid_.cell_size))));
    for (int s = 0; s <= steps; ++s) {
      const Eigen::Vector2d p = l.start + (l.end - l.start) * (static_cast<double>(s) / steps);
      int i, j;
      if (cellOf(p.x(), p.y(), &i, &j)) line_pairs.emplace_back(cellIndex(i, j), static_cast<int>(id));
    }
  }
  std::vector<CellId> point_pairs;
  for (size_t id = 0; id < points_.size(); ++id) {
    int i, j;
    if (cellOf(points_[id].position.x(), points_[id].position.y(), &i, &j)) {
      point_pairs.emplace_back(cellIndex(i, j), static_cast<int>(id));
    }
  }
  std::vector<CellId> line_near = spread(line_pairs), point_near = spread(point_pairs);
  compress(&line_pairs, &line_cells_);
  compress(&point_pairs, &point_cells_);
  compress(&line_near, &line_near_);
  compress(&point_near, &point_near_);
  // The candidates' positions in list order: the weighting streams them.
  near_point_x_.clear();
  near_point_y_.clear();
  for (const int id : point_near_.ids) {
    near_point_x_.push_back(point_x_[id]);
    near_point_y_.push_back(point_y_[id]);
  }
}

}  // namespace tag_amcl
