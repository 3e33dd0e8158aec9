#pragma once
// Numbers in validation and log messages: the shortest readable text of one
// ("0.25", "1e-06"), or up to three in a printf format.

#include <cstdio>
#include <sstream>
#include <string>

namespace tag_amcl {

inline std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// `format` with up to three doubles (%g, %.1f, ...), at most 255 characters.
inline std::string FormatNumbers(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

}  // namespace tag_amcl
