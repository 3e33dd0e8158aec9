#include "tag_amcl/common/angles.h"

#include <cstdlib>

namespace tag_amcl {

namespace {

const std::string kDegrees = "deg";

bool EndsWithDegrees(const std::string& text) {
  return text.size() >= kDegrees.size() &&
         text.compare(text.size() - kDegrees.size(), kDegrees.size(), kDegrees) == 0;
}

}  // namespace

bool ParseAngle(const std::string& text, double* radians) {
  const bool degrees = EndsWithDegrees(text);
  const std::string number = degrees ? text.substr(0, text.size() - kDegrees.size()) : text;
  char* end = nullptr;
  const double value = std::strtod(number.c_str(), &end);
  if (end == number.c_str()) return false;
  while (*end == ' ') ++end;
  if (*end != '\0') return false;
  *radians = degrees ? value * M_PI / 180.0 : value;
  return true;
}

bool ParseDegrees(const std::string& text, double* radians) {
  return EndsWithDegrees(text) && ParseAngle(text, radians);
}

}  // namespace tag_amcl
