#pragma once
// Small synthetic worlds shared by the sensor-model, filter and localizer
// tests. Sizes in cells; everything outside the drawn obstacles is free.

#include <vector>

#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {
namespace testing {

// Marks cells [i0, i1] x [j0, j1] (inclusive) with `value`.
inline void FillCells(int width, std::vector<int8_t>* cells, int i0, int j0, int i1, int j1,
                      int8_t value = 100) {
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) (*cells)[static_cast<size_t>(j) * width + i] = value;
}

// A 6 m x 4 m room at 0.1 m (60 x 40 cells) with a one-cell wall all round,
// a 0.5 m square pillar at cells [20, 24] x [10, 14] and a wall stub at
// cells [45, 45] x [25, 39]. Not symmetric, so every pose is unique.
inline OccupancyMap RoomMap(const Pose2& origin = Pose2()) {
  const int w = 60, h = 40;
  std::vector<int8_t> cells(static_cast<size_t>(w) * h, 0);
  FillCells(w, &cells, 0, 0, w - 1, 0);
  FillCells(w, &cells, 0, h - 1, w - 1, h - 1);
  FillCells(w, &cells, 0, 0, 0, h - 1);
  FillCells(w, &cells, w - 1, 0, w - 1, h - 1);
  FillCells(w, &cells, 20, 10, 24, 14);
  FillCells(w, &cells, 45, 25, 45, 39);
  return OccupancyMap(w, h, 0.1, origin, std::move(cells));
}

// A 14 m x 4 m corridor at 0.05 m (280 x 80 cells) with walls, and along it
// pillars and alcoves at irregular spacing so that no two stretches look
// alike. The corridor's free centre line is y = 2.0 m.
inline OccupancyMap CorridorMap() {
  const int w = 280, h = 80;
  std::vector<int8_t> cells(static_cast<size_t>(w) * h, 0);
  FillCells(w, &cells, 0, 0, w - 1, 1);
  FillCells(w, &cells, 0, h - 2, w - 1, h - 1);
  FillCells(w, &cells, 0, 0, 1, h - 1);
  FillCells(w, &cells, w - 2, 0, w - 1, h - 1);
  // Pillars (x, y in cells).
  FillCells(w, &cells, 40, 10, 45, 15);    // (2.0-2.3, 0.5-0.8)
  FillCells(w, &cells, 95, 60, 99, 69);    // (4.75-5.0, 3.0-3.5)
  FillCells(w, &cells, 150, 8, 162, 12);   // (7.5-8.1, 0.4-0.6)
  FillCells(w, &cells, 205, 55, 210, 60);  // (10.25-10.5, 2.75-3.0)
  FillCells(w, &cells, 240, 15, 243, 30);  // (12.0-12.15, 0.75-1.5)
  // A cross wall with a door at x = 6 m (door y in [1.2, 2.8]).
  FillCells(w, &cells, 120, 2, 121, 23);
  FillCells(w, &cells, 120, 57, 121, 77);
  return OccupancyMap(w, h, 0.05, Pose2(), std::move(cells));
}

}  // namespace testing
}  // namespace tag_amcl
