// Tests include/tag_amcl/common/command_line.h: the values issue 14 found
// accepted silently (--duration 0, -5, nan, abc) are refused with the option.
#include "tag_amcl/common/command_line.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace tag_amcl {
namespace {

std::string Error(double (*parse)(const std::string&, const std::string&), const std::string& text) {
  try {
    parse("--duration", text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLine, NumbersMustBeWholeAndFinite) {
  EXPECT_EQ(ParseNumberArgument("--x", "-2.5"), -2.5);
  EXPECT_EQ(ParseNumberArgument("--x", "1e3"), 1000.0);
  for (const char* bad : {"abc", "nan", "inf", "-inf", "5x", "", " ", "1e999"}) {
    EXPECT_EQ(Error(ParseNumberArgument, bad), std::string("--duration expects a number, got '") + bad + "'") << bad;
  }
}

TEST(CommandLine, DurationsMustBePositive) {
  EXPECT_EQ(ParsePositiveArgument("--duration", "0.5"), 0.5);
  EXPECT_EQ(Error(ParsePositiveArgument, "0"), "--duration must be > 0, got '0'");
  EXPECT_EQ(Error(ParsePositiveArgument, "-5"), "--duration must be > 0, got '-5'");
  EXPECT_EQ(Error(ParsePositiveArgument, "nan"), "--duration expects a number, got 'nan'");
  EXPECT_EQ(ParseNonNegativeArgument("--start", "0"), 0.0);
  EXPECT_EQ(Error(ParseNonNegativeArgument, "-1"), "--duration must be >= 0, got '-1'");
}

TEST(CommandLine, CountsAreWholeNumbers) {
  EXPECT_EQ(ParseCountArgument("--seed", "42"), 42u);
  EXPECT_EQ(ParseCountArgument("--seed", "18446744073709551615"), 18446744073709551615ull);
  for (const char* bad : {"-1", "+3", "4.5", "abc", "", "18446744073709551616"}) {
    EXPECT_THROW(ParseCountArgument("--seed", bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
