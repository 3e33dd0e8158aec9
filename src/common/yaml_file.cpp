#include "tag_amcl/common/yaml_file.h"

#include <fstream>

namespace tag_amcl {

bool ReadYamlMapping(const std::string& path, YAML::Node* root, std::string* why) {
  if (!std::ifstream(path)) {
    *why = "file does not exist or cannot be read";
    return false;
  }
  try {
    *root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    *why = std::string("is not valid YAML: ") + e.what();
    return false;
  }
  if (!root->IsMap()) {
    *why = "top level must be a mapping";
    return false;
  }
  return true;
}

}  // namespace tag_amcl
