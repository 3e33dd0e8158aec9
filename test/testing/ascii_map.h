#pragma once
// Builds an OccupancyMap from a picture, drawn as an image is stored: the
// first string is the TOP row of the map (highest j), as row 0 of a PGM.
//
//   '#' occupied (100)   '.' or ' ' free (0)   '?' unknown (-1)
//   '0'..'9' graded occupancy 10 * digit (e.g. '5' = 50, neither free nor occupied)
//
//   OccupancyMap map = MapFromAscii({"####",
//                                    "#..#",
//                                    "####"}, 0.1);

#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {
namespace testing {

inline OccupancyMap MapFromAscii(const std::vector<std::string>& rows, double resolution,
                                 const Pose2& origin = Pose2()) {
  const int height = static_cast<int>(rows.size());
  const int width = height > 0 ? static_cast<int>(rows[0].size()) : 0;
  std::vector<int8_t> cells(static_cast<size_t>(width) * height, -1);
  for (int row = 0; row < height; ++row) {
    if (static_cast<int>(rows[row].size()) != width) {
      throw std::invalid_argument("MapFromAscii: row " + std::to_string(row) + " has " +
                                  std::to_string(rows[row].size()) + " characters, expected " +
                                  std::to_string(width));
    }
    const int j = height - 1 - row;
    for (int i = 0; i < width; ++i) {
      const char c = rows[row][i];
      int8_t v;
      if (c == '#') v = 100;
      else if (c == '.' || c == ' ') v = 0;
      else if (c == '?') v = -1;
      else if (c >= '0' && c <= '9') v = static_cast<int8_t>(10 * (c - '0'));
      else throw std::invalid_argument(std::string("MapFromAscii: unknown character '") + c + "'");
      cells[static_cast<size_t>(j) * width + i] = v;
    }
  }
  return OccupancyMap(width, height, resolution, origin, std::move(cells));
}

// A width x height map filled with one value.
inline OccupancyMap UniformMap(int width, int height, double resolution, int8_t value,
                               const Pose2& origin = Pose2()) {
  return OccupancyMap(width, height, resolution, origin,
                      std::vector<int8_t>(static_cast<size_t>(width) * height, value));
}

// A free rectangle of `width` x `height` cells surrounded by a one-cell
// occupied border (the border is part of the map).
inline OccupancyMap BoxMap(int width, int height, double resolution, const Pose2& origin = Pose2()) {
  std::vector<int8_t> cells(static_cast<size_t>(width) * height, 0);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      if (i == 0 || j == 0 || i == width - 1 || j == height - 1) {
        cells[static_cast<size_t>(j) * width + i] = 100;
      }
    }
  }
  return OccupancyMap(width, height, resolution, origin, std::move(cells));
}

}  // namespace testing
}  // namespace tag_amcl
