#pragma once
// Noise-free tag observations for the solver tests: a map entry seen from a
// known robot pose.

#include <cmath>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/tags/tag_map.h"
#include "tag_amcl/tags/tag_observation.h"

namespace tag_amcl {
namespace testing {

inline TagMapEntry MapTag(int id, double x, double y, double yaw = 0.0) {
  TagMapEntry e;
  e.id = id;
  e.size = 0.16;
  e.x = x;
  e.y = y;
  e.z = 0.45;
  e.yaw = yaw;
  return e;
}

// What a perfect detector reports for `tag` seen from `base_in_map`.
inline TagObservation Observe(const TagMapEntry& tag, const Pose2& base_in_map) {
  const Pose2 tag_in_base = base_in_map.inverse() * tag.poseInMap();
  TagObservation o;
  o.id = tag.id;
  o.family = tag.family;
  o.position_in_base = {tag_in_base.x, tag_in_base.y};
  o.normal_yaw_in_base = tag_in_base.yaw;
  return o;
}

}  // namespace testing
}  // namespace tag_amcl
