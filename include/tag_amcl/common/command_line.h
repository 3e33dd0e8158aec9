#pragma once
// Reading the numbers of a program's command line: the whole argument must
// be the number, so that "abc", "nan" or "5x" are refused with the option's
// name instead of silently becoming 0 (std::atof) or an endless run.

#include <string>

namespace tag_amcl {

// The finite number `text` given to `option`; throws std::invalid_argument
// ("--duration expects a number, got 'abc'") otherwise.
double ParseNumberArgument(const std::string& option, const std::string& text);
// The same, and > 0 ("--duration must be > 0, got '-5'").
double ParsePositiveArgument(const std::string& option, const std::string& text);
// The same, and >= 0.
double ParseNonNegativeArgument(const std::string& option, const std::string& text);
// A whole number >= 0 (seeds, counts).
unsigned long long ParseCountArgument(const std::string& option, const std::string& text);

}  // namespace tag_amcl
