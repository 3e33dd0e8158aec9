#pragma once
// Turning a parameter validation's messages into one exception, the way
// every constructor that takes validated parameters refuses them.

#include <stdexcept>
#include <string>
#include <vector>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {

// Throws std::invalid_argument("<what>: <e1>; <e2>; ...") (no prefix when
// `what` is empty) unless `errors` is empty.
inline void ThrowIfInvalid(const std::string& what, const std::vector<std::string>& errors) {
  if (errors.empty()) return;
  std::string all = what.empty() ? "" : what + ": ";
  for (size_t k = 0; k < errors.size(); ++k) all += (k ? "; " : "") + errors[k];
  throw std::invalid_argument(all);
}

// Appends "<prefix><name> (<value>) must be > 0" to *errors unless value > 0
// (NaN is refused).
inline void RequirePositive(const std::string& prefix, const char* name, double value,
                            std::vector<std::string>* errors) {
  if (!(value > 0.0)) errors->push_back(prefix + name + " (" + FormatNumber(value) + ") must be > 0");
}

// Appends "<prefix><name> (<value>) must be >= 0" to *errors unless value >= 0
// (NaN is refused).
inline void RequireAtLeastZero(const std::string& prefix, const char* name, double value,
                               std::vector<std::string>* errors) {
  if (!(value >= 0.0)) errors->push_back(prefix + name + " (" + FormatNumber(value) + ") must be >= 0");
}

}  // namespace tag_amcl
