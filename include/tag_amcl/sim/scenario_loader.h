#pragma once
// Reads a scenario YAML (format: docs/simulator.md) into a Scenario: every
// key is checked (an unknown key is an error, so a typo never silently keeps
// a default), relative paths (map, calibrations) are resolved against the
// scenario file's directory, and the map and calibration files are loaded.
// Angles are radians; a string such as "90deg" gives degrees.

#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/sim/scenario.h"

namespace tag_amcl {

// Thrown with every problem found, one per line, each prefixed with the file.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, const std::vector<std::string>& problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

Scenario LoadScenario(const std::string& yaml_path);

// The same from YAML text; relative paths resolve against `base_directory`.
Scenario ParseScenario(const std::string& yaml_text, const std::string& base_directory,
                       const std::string& source_name = "<text>");

}  // namespace tag_amcl
