#pragma once
// RAII owner of one libapriltag family (apriltag_family_t from its
// tagXXX_create(), released by the matching tagXXX_destroy()). The simulator
// draws tag patterns from the family's own code table, so what it renders is
// what the real detector decodes.

#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/tags/tag_pattern.h"

struct apriltag_family;

namespace tag_amcl {

class TagFamily {
 public:
  // `name` as libapriltag spells it (tag36h11, tag25h9, tag16h5,
  // tagStandard41h12, tagCircle21h7); throws std::invalid_argument naming the
  // known families for any other name.
  explicit TagFamily(const std::string& name);
  ~TagFamily();
  TagFamily(const TagFamily&) = delete;
  TagFamily& operator=(const TagFamily&) = delete;

  const std::string& name() const { return name_; }
  int codeCount() const;
  // Throws std::out_of_range for an id outside [0, codeCount()).
  TagPattern pattern(int id) const;

  // The family's libapriltag struct; this object still owns it.
  const apriltag_family* raw() const { return family_; }

  static const std::vector<std::string>& KnownNames();
  static bool IsKnown(const std::string& name);

 private:
  std::string name_;
  apriltag_family* family_ = nullptr;
  void (*destroy_)(apriltag_family*) = nullptr;
};

}  // namespace tag_amcl
