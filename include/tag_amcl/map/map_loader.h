#pragma once
// Loads a map in map_server's format: a YAML file naming an image (PGM, PNG,
// ...) plus resolution, origin [x, y, yaw], negate, occupied_thresh,
// free_thresh and mode (trinary | scale | raw), with map_server's semantics.

#include <stdexcept>
#include <string>

#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

// Thrown with one readable line naming the file and the offending field.
class MapLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Limits a map must keep: resolutions outside them are typos (the likelihood
// field's distances are in cells), and a map of more cells does not fit in
// memory with its likelihood field (10000 x 10000 cells: 500 m square at 5 cm).
constexpr double kMinMapResolution = 0.001;  // m / cell
constexpr double kMaxMapResolution = 10.0;   // m / cell
constexpr double kMaxMapCells = 1e8;

struct MapMetadata {
  std::string image;          // path as written in the YAML
  double resolution = 0.0;    // m / cell
  Pose2 origin;               // pose of the lower-left pixel in the map frame
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  // trinary | scale | raw
};

// Parses and validates the YAML only (no image read).
MapMetadata LoadMapMetadata(const std::string& yaml_path);

// Parses the YAML and converts the image into an OccupancyMap.
OccupancyMap LoadMapFromYaml(const std::string& yaml_path);

// Converts a grayscale image (row 0 = top) with the given metadata.
OccupancyMap MapFromImage(const unsigned char* pixels, int width, int height, int stride,
                          const MapMetadata& meta, bool has_alpha = false,
                          const unsigned char* alpha = nullptr);

}  // namespace tag_amcl
