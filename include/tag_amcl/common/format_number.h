#pragma once
// Shortest readable text of a number for validation messages ("0.25", "1e-06").

#include <sstream>
#include <string>

namespace tag_amcl {

inline std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace tag_amcl
