#pragma once
// The tag map: every AprilTag fixed in the map, keyed by (family, id), with
// its printed size, its pose in the map and the station (machine) it is
// mounted on. Loaded from config/tags/*.yaml by LoadTagMap().

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tag_amcl/common/pose2.h"

namespace tag_amcl {

// The tag families libapriltag 3 ships and this package accepts.
const std::vector<std::string>& KnownTagFamilies();
bool IsKnownTagFamily(const std::string& family);

struct TagMapEntry {
  int id = 0;
  std::string family = "tag36h11";
  double size = 0.0;  // m, edge of the black border (as apriltag measures it), > 0
  double x = 0.0;     // m, tag centre in the map frame
  double y = 0.0;     // m
  double z = 0.0;     // m, height of the tag centre above the floor
  double yaw = 0.0;   // rad, direction of the tag's normal pointing out of its face
  std::string station;  // the machine the tag is mounted on ("" when none)

  // The tag's floor-plane pose in the map (x, y, yaw of the normal).
  Pose2 poseInMap() const { return {x, y, yaw}; }
};

class TagMap {
 public:
  TagMap() = default;

  // Adds `entry`; throws std::invalid_argument when its (family, id) is
  // already in the map.
  void add(const TagMapEntry& entry);

  // The entry of tag `id` of `family`, or nullptr when it is not in the map.
  const TagMapEntry* find(int id, const std::string& family = "tag36h11") const;

  // All entries in the order they were added.
  const std::vector<TagMapEntry>& entries() const { return entries_; }
  size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }

 private:
  std::vector<TagMapEntry> entries_;
  std::map<std::pair<std::string, int>, size_t> index_;
};

// Reads a tag map file:
//
//   tags:
//     - {id: 0, family: tag36h11, size: 0.16, x: 1.0, y: 4.7, z: 0.45,
//        yaw: "0deg", station: M0}
//
// `family` defaults to tag36h11, `z` to 0 and `station` to ""; `yaw` is in
// radians or a string "<degrees>deg". Throws std::runtime_error whose
// message holds one line per problem, each "<path>: <what>" (missing file,
// broken YAML, missing or non-positive size, unknown family, non-finite or
// non-numeric numbers, duplicate ids within a family, unknown keys).
TagMap LoadTagMap(const std::string& yaml_path);

}  // namespace tag_amcl
