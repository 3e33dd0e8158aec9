#include "tag_amcl/common/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace tag_amcl {

double ParseNumberArgument(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    throw std::invalid_argument(option + " expects a number, got '" + text + "'");
  }
  return value;
}

double ParsePositiveArgument(const std::string& option, const std::string& text) {
  const double value = ParseNumberArgument(option, text);
  if (!(value > 0.0)) throw std::invalid_argument(option + " must be > 0, got '" + text + "'");
  return value;
}

double ParseNonNegativeArgument(const std::string& option, const std::string& text) {
  const double value = ParseNumberArgument(option, text);
  if (value < 0.0) throw std::invalid_argument(option + " must be >= 0, got '" + text + "'");
  return value;
}

unsigned long long ParseCountArgument(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || text[0] == '+' || end != text.c_str() + text.size() || errno == ERANGE) {
    throw std::invalid_argument(option + " expects a whole number >= 0, got '" + text + "'");
  }
  return value;
}

}  // namespace tag_amcl
