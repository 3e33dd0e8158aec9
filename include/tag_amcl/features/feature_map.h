#pragma once
// The feature map: the known map's wall lines and landmark points (map
// frame, metres) with a grid that lists, per cell, the features near it.
// Immutable once built: safe to read from any number of threads.
//
// The dual representation of the second paper (Siemiątkowska §4): a grid
// laid over the known map whose every cell holds the features falling in it
// (the line equations of the walls crossing it and the landmark points
// inside it), next to the feature list itself. Data association is then a
// lookup: a measured feature, placed in the map by a particle's pose, is
// compared only with the features of that cell's neighbourhood, which the
// constructor lists per cell once (contiguous, deduplicated), so the
// per-particle loop reads one short array.
//
// The grid shares the occupancy map's origin (pose of its lower-left corner,
// with its yaw); its cells are `cell_size` wide, typically a block of the
// occupancy map's cells (cell_size = the map's resolution is literally the
// paper's per-cell map).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/features/line_segment.h"

namespace tag_amcl {

enum class MapPointKind {
  kCorner,        // two map lines meet
  kLineEnd,       // a wall ends (door opening, free end)
  kVerticalEdge,  // given from outside: the world's vertical edges, a recorded landmark
};

bool ParseMapPointKind(const std::string& name, MapPointKind* kind);
std::string ToString(MapPointKind kind);

struct MapPoint {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, map frame
  MapPointKind kind = MapPointKind::kCorner;
};

struct FeatureGrid {
  Pose2 origin;            // lower-left corner of cell (0, 0) in the map frame
  double cell_size = 0.5;  // m
  int width = 0, height = 0;  // cells
  int neighbourhood = 1;   // association looks this many cells around (1: 3 x 3)
};

std::vector<std::string> ValidateFeatureGrid(const FeatureGrid& grid, const std::string& prefix = "grid.");

// Indices of features, as a range over a contiguous array.
struct FeatureIndexRange {
  const int* first = nullptr;
  const int* last = nullptr;
  const int* begin() const { return first; }
  const int* end() const { return last; }
  size_t size() const { return static_cast<size_t>(last - first); }
  bool empty() const { return first == last; }
};

class FeatureMap {
 public:
  FeatureMap() = default;
  // Lines and points in the map frame. Throws std::invalid_argument for a
  // bad grid (ValidateFeatureGrid). Features outside the grid are kept in
  // the lists but fall in no cell.
  FeatureMap(const FeatureGrid& grid, std::vector<LineSegment> lines, std::vector<MapPoint> points);

  const FeatureGrid& grid() const { return grid_; }
  const std::vector<LineSegment>& lines() const { return lines_; }
  const std::vector<MapPoint>& points() const { return points_; }
  bool empty() const { return lines_.empty() && points_.empty(); }

  // Cell of a map-frame point; false outside the grid.
  bool cellOf(double x, double y, int* i, int* j) const {
    const double dx = x - grid_.origin.x, dy = y - grid_.origin.y;
    const double gx = (cos_ * dx + sin_ * dy) * inv_cell_, gy = (-sin_ * dx + cos_ * dy) * inv_cell_;
    if (!(gx >= 0.0 && gy >= 0.0 && gx < grid_.width && gy < grid_.height)) return false;
    *i = static_cast<int>(gx);
    *j = static_cast<int>(gy);
    return true;
  }
  int cellIndex(int i, int j) const { return j * grid_.width + i; }
  // What cellOf computes with (for loops that place many points at once).
  double gridCos() const { return cos_; }
  double gridSin() const { return sin_; }
  double gridInvCell() const { return inv_cell_; }

  // What falls in a cell (the paper's per-cell contents).
  FeatureIndexRange linesInCell(int i, int j) const { return Range(line_cells_, cellIndex(i, j)); }
  FeatureIndexRange pointsInCell(int i, int j) const { return Range(point_cells_, cellIndex(i, j)); }
  // What association compares with: the features of the cell's neighbourhood.
  FeatureIndexRange lineCandidates(int cell) const { return Range(line_near_, cell); }
  FeatureIndexRange pointCandidates(int cell) const { return Range(point_near_, cell); }
  // The same candidates' positions, contiguous (pointCandidateX(cell)[q] is
  // the x of pointCandidates(cell).begin()[q]).
  const double* pointCandidateX(int cell) const { return near_point_x_.data() + point_near_.start[cell]; }
  const double* pointCandidateY(int cell) const { return near_point_y_.data() + point_near_.start[cell]; }

  // Line parameters and point positions as flat arrays for the per-particle loop.
  const double* lineAlpha() const { return line_alpha_.data(); }
  const double* lineCos() const { return line_cos_.data(); }
  const double* lineSin() const { return line_sin_.data(); }
  const double* lineC() const { return line_c_.data(); }
  const double* pointX() const { return point_x_.data(); }
  const double* pointY() const { return point_y_.data(); }

 private:
  // Compressed rows: cell k holds ids[start[k] .. start[k + 1]).
  struct CellLists {
    std::vector<int> start;
    std::vector<int> ids;
  };
  static FeatureIndexRange Range(const CellLists& lists, int cell) {
    if (lists.ids.empty()) return {};
    const int* base = lists.ids.data();
    return {base + lists.start[cell], base + lists.start[cell + 1]};
  }
  void index();

  FeatureGrid grid_;
  double cos_ = 1.0, sin_ = 0.0, inv_cell_ = 2.0;
  std::vector<LineSegment> lines_;
  std::vector<MapPoint> points_;
  CellLists line_cells_, point_cells_, line_near_, point_near_;
  std::vector<double> line_alpha_, line_cos_, line_sin_, line_c_, point_x_, point_y_;
  std::vector<double> near_point_x_, near_point_y_;  // parallel to point_near_.ids
};

}  // namespace tag_amcl
