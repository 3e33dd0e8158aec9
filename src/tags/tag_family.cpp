#include "tag_amcl/tags/tag_family.h"

#include <apriltag/apriltag.h>
// The family headers of older libapriltag (Debian 11's 0.10) lack the
// extern "C" guard that apriltag.h has.
extern "C" {
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagStandard41h12.h>
}

#include <algorithm>
#include <stdexcept>

namespace tag_amcl {
namespace {

struct FamilyEntry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

const FamilyEntry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy},
};

}  // namespace

const std::vector<std::string>& TagFamily::KnownNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const FamilyEntry& e : kFamilies) out.push_back(e.name);
    return out;
  }();
  return names;
}

bool TagFamily::IsKnown(const std::string& name) {
  const auto& names = KnownNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

TagFamily::TagFamily(const std::string& name) : name_(name) {
  for (const FamilyEntry& e : kFamilies) {
    if (name == e.name) {
      family_ = e.create();
      destroy_ = e.destroy;
      return;
    }
  }
  std::string known;
  for (const std::string& n : KnownNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown AprilTag family '" + name + "' (known: " + known + ")");
}

TagFamily::~TagFamily() {
  if (family_ && destroy_) destroy_(family_);
}

int TagFamily::codeCount() const { return static_cast<int>(family_->ncodes); }

TagPattern TagFamily::pattern(int id) const {
  if (id < 0 || id >= codeCount()) {
    throw std::out_of_range("tag id " + std::to_string(id) + " is not in " + name_ + " (0.." +
                            std::to_string(codeCount() - 1) + ")");
  }
  const apriltag_family_t& f = *family_;
  TagPattern p;
  p.family = name_;
  p.id = id;
  p.total_width = f.total_width;
  p.width_at_border = f.width_at_border;
  const int n = f.total_width;
  p.cells.assign(static_cast<size_t>(n) * n, 0);
  // The layout of apriltag_to_image() (apriltag.c, 3.x): a one-cell white
  // ring just outside the black border (for the classic families this is
  // the outermost ring), then the code bits at bit_x/bit_y inside the border,
  // most significant bit first. Everything else stays black.
  const int white_width = f.width_at_border + (f.reversed_border ? 0 : 2);
  const int white_start = (n - white_width) / 2;
  auto set = [&](int col, int row) {
    if (col >= 0 && row >= 0 && col < n && row < n) p.cells[static_cast<size_t>(row) * n + col] = 1;
  };
  for (int i = 0; i < white_width - 1; ++i) {
    set(white_start + i, white_start);                      // top row
    set(n - 1 - white_start, white_start + i);              // right column
    set(white_start + i + 1, n - 1 - white_start);          // bottom row
    set(white_start, white_start + 1 + i);                  // left column
  }
  const int border_start = (n - f.width_at_border) / 2;
  const uint64_t code = f.codes[id];
  for (uint32_t i = 0; i < f.nbits; ++i) {
    if (code & (uint64_t(1) << (f.nbits - i - 1))) {
      set(static_cast<int>(f.bit_x[i]) + border_start, static_cast<int>(f.bit_y[i]) + border_start);
    }
  }
  return p;
}

}  // namespace tag_amcl
