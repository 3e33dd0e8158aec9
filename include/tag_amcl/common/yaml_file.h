#pragma once
// Reading a YAML file whose top level must be a mapping, with the reason in
// words when it cannot be read, so every loader reports the same three
// failures the same way ("<file>: file does not exist or cannot be read",
// "is not valid YAML: ...", "top level must be a mapping").

#include <yaml-cpp/yaml.h>

#include <string>

namespace tag_amcl {

// Returns false and sets *why (without the path) on failure.
bool ReadYamlMapping(const std::string& path, YAML::Node* root, std::string* why);

}  // namespace tag_amcl
