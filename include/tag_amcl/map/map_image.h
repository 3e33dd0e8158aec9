#pragma once
// The pixels of a map image (map_server's `image:`), decoded without OpenCV's
// imgcodecs: that module pulls GDAL and about a hundred more shared
// libraries into every program linking it, the filter node included
// (docs/node_cost.md). PGM/PPM/PBM (P1-P6, up to 8 bits) are read here, PNG through
// libpng. The result is what cv::imread(IMREAD_UNCHANGED) followed by
// cvtColor(BGR[A]2GRAY) gave (the same gray weights; a maxval below 255
// scales text PNM but not binary, as OpenCV does), so every map loads cell
// for cell as before (map_image_test).

#include <cstdint>
#include <string>
#include <vector>

namespace tag_amcl {

struct MapImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> gray;   // row-major, width * height
  std::vector<uint8_t> alpha;  // same size, or empty: opaque
};

// Throws std::runtime_error with the reason (not the path: the caller names it)
// when the file is neither PNM nor PNG, is truncated, malformed, or has more
// than 8 bits per channel.
MapImage ReadMapImage(const std::string& path);

}  // namespace tag_amcl
