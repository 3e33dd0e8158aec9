#pragma once
// The printed pattern of one AprilTag, cell by cell, exactly as libapriltag's
// apriltag_to_image() lays it out from the family's code table: a square of
// total_width x total_width cells, row 0 at the top as printed, 1 = white,
// 0 = black. For the classic families (tag36h11: total_width 10,
// width_at_border 8) the outermost ring is the white border the detector
// needs around the black one.
//
// Size convention (AprilTag's README): a tag's `size` is the edge of the
// detection square, the width_at_border cells between the black border's
// outer corners; the printed square is total_width / width_at_border times
// larger (1.25 for tag36h11).

#include <cstdint>
#include <string>
#include <vector>

namespace tag_amcl {

struct TagPattern {
  std::string family;
  int id = 0;
  int total_width = 0;      // cells per side of the printed square
  int width_at_border = 0;  // cells per side of the detection square
  std::vector<uint8_t> cells;  // row-major, total_width^2, 1 white / 0 black

  uint8_t at(int col, int row) const { return cells[static_cast<size_t>(row) * total_width + col]; }
  // Printed square edge / detection square edge.
  double printedScale() const {
    return width_at_border > 0 ? static_cast<double>(total_width) / width_at_border : 0.0;
  }
};

}  // namespace tag_amcl
