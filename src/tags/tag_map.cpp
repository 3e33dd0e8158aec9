#include "tag_amcl/tags/tag_map.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "tag_amcl/common/angles.h"
#include "tag_amcl/common/format_number.h"
#include "tag_amcl/common/yaml_file.h"

namespace tag_amcl {

const std::vector<std::string>& KnownTagFamilies() {
  static const std::vector<std::string> families = {"tag36h11", "tag25h9", "tag16h5",
                                                    "tagStandard41h12"};
  return families;
}

bool IsKnownTagFamily(const std::string& family) {
  const auto& known = KnownTagFamilies();
  return std::find(known.begin(), known.end(), family) != known.end();
}

void TagMap::add(const TagMapEntry& entry) {
  const auto key = std::make_pair(entry.family, entry.id);
  if (index_.count(key)) {
    throw std::invalid_argument("tag id " + std::to_string(entry.id) + " (" + entry.family +
                                ") is already in the tag map");
  }
  index_[key] = entries_.size();
  entries_.push_back(entry);
}

const TagMapEntry* TagMap::find(int id, const std::string& family) const {
  const auto it = index_.find(std::make_pair(family, id));
  return it == index_.end() ? nullptr : &entries_[it->second];
}

namespace {

const char* const kTagKeys[] = {"id", "family", "size", "x", "y", "z", "yaw", "station"};

// Reads a scalar number; a string "<degrees>deg" is accepted when `angle`.
// Returns false with *why set when the value is not a finite number.
bool ReadNumber(const YAML::Node& node, bool angle, double* value, std::string* why) {
  if (!node.IsScalar()) {
    *why = "must be a number";
    return false;
  }
  const std::string text = node.Scalar();
  double v = 0.0;
  bool parsed = false;
  try {
    v = node.as<double>();
    parsed = true;
  } catch (const YAML::Exception&) {
  }
  if (!parsed && angle) parsed = ParseDegrees(text, &v);
  if (!parsed) {
    *why = "must be a number" + std::string(angle ? " (rad) or \"<degrees>deg\"" : "") +
           ", got '" + text + "'";
    return false;
  }
  if (!std::isfinite(v)) {
    *why = "must be finite, got " + FormatNumber(v);
    return false;
  }
  *value = v;
  return true;
}

}  // namespace

TagMap LoadTagMap(const std::string& yaml_path) {
  YAML::Node root;
  std::string why;
  if (!ReadYamlMapping(yaml_path, &root, &why)) {
    throw std::runtime_error(yaml_path + ": " + why);
  }
  std::vector<std::string> errors;
  auto error = [&](const std::string& what) { errors.push_back(yaml_path + ": " + what); };

  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "tags") error("unknown key '" + key + "' (expected: tags)");
  }
  const YAML::Node tags = root["tags"];
  TagMap map;
  if (!tags) {
    error("tags is required: a list of {id, family, size, x, y, z, yaw, station}");
  } else if (!tags.IsSequence()) {
    error("tags must be a list of {id, family, size, x, y, z, yaw, station}");
  } else {
    std::map<std::pair<std::string, int>, size_t> first_index;
    for (size_t i = 0; i < tags.size(); ++i) {
      const YAML::Node t = tags[i];
      std::string where = "tags[" + std::to_string(i) + "]";
      if (!t.IsMap()) {
        error(where + " must be a mapping {id, family, size, x, y, z, yaw, station}");
        continue;
      }
      TagMapEntry entry;
      bool ok = true;
      if (!t["id"]) {
        error(where + ".id is required");
        ok = false;
      } else {
        double id = 0.0;
        if (!ReadNumber(t["id"], false, &id, &why)) {
          error(where + ".id " + why);
          ok = false;
        } else if (id != std::floor(id) || id < 0 || id > 1e9) {
          error(where + ".id (" + FormatNumber(id) + ") must be a non-negative integer");
          ok = false;
        } else {
          entry.id = static_cast<int>(id);
          where += " (id " + std::to_string(entry.id) + ")";
        }
      }
      for (const auto& kv : t) {
        const std::string key = kv.first.as<std::string>();
        if (std::find(std::begin(kTagKeys), std::end(kTagKeys), key) == std::end(kTagKeys)) {
          error(where + ": unknown key '" + key +
                "' (expected: id, family, size, x, y, z, yaw, station)");
        }
      }
      if (t["family"]) {
        entry.family = t["family"].IsScalar() ? t["family"].Scalar() : "";
        if (!IsKnownTagFamily(entry.family)) {
          std::string known;
          for (const auto& f : KnownTagFamilies()) known += (known.empty() ? "" : ", ") + f;
          error(where + ".family '" + entry.family + "' is unknown (known: " + known + ")");
          ok = false;
        }
      }
      struct Field {
        const char* key;
        double* value;
        bool required;
        bool angle;
      };
      const Field fields[] = {{"size", &entry.size, true, false}, {"x", &entry.x, true, false},
                              {"y", &entry.y, true, false},       {"z", &entry.z, false, false},
                              {"yaw", &entry.yaw, true, true}};
      bool size_read = false;
      for (const Field& f : fields) {
        if (!t[f.key]) {
          if (f.required) {
            error(where + "." + f.key + " is required" +
                  (std::string(f.key) == "size" ? " (m, edge of the black border)" : ""));
            ok = false;
          }
          continue;
        }
        if (!ReadNumber(t[f.key], f.angle, f.value, &why)) {
          error(where + "." + f.key + " " + why);
          ok = false;
        } else if (f.value == &entry.size) {
          size_read = true;
        }
      }
      if (size_read && entry.size <= 0.0) {
        error(where + ".size (" + FormatNumber(entry.size) + ") must be > 0");
        ok = false;
      }
      if (t["station"]) {
        if (!t["station"].IsScalar()) {
          error(where + ".station must be a name");
          ok = false;
        } else {
          entry.station = t["station"].Scalar();
        }
      }
      if (!ok) continue;
      const auto key = std::make_pair(entry.family, entry.id);
      const auto it = first_index.find(key);
      if (it != first_index.end()) {
        error(where + ": id " + std::to_string(entry.id) + " (" + entry.family +
              ") is a duplicate of tags[" + std::to_string(it->second) + "]");
        continue;
      }
      first_index[key] = i;
      map.add(entry);
    }
  }
  if (!errors.empty()) {
    std::string message;
    for (const std::string& e : errors) message += (message.empty() ? "" : "\n") + e;
    throw std::runtime_error(message);
  }
  return map;
}

}  // namespace tag_amcl
