// Tests include/tag_amcl/common/command_line.h: the values issue 14 found
// accepted silently (--duration 0, -5, nan, abc) are refused with the option;
// the options one at a time and the value after each (the programs print
// "<program>: --seed needs a value"); the repeated --set key=value.
#include "tag_amcl/common/command_line.h"

#include <gtest/gtest.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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

// argv as main() gets it, from strings that outlive the CommandLine.
class Argv {
 public:
  explicit Argv(std::vector<std::string> args) : args_(std::move(args)) {
    for (std::string& a : args_) pointers_.push_back(&a[0]);
    pointers_.push_back(nullptr);
  }
  int argc() const { return static_cast<int>(args_.size()); }
  char** argv() { return pointers_.data(); }

 private:
  std::vector<std::string> args_;
  std::vector<char*> pointers_;
};

template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(CommandLine, StepsThroughTheOptionsAndTheirValues) {
  Argv argv({"prog", "--scenario", "a.yaml", "--no-camera", "--duration", "2.5", "--seed", "7", "--start", "0",
             "--initial-pose", "1", "-2", "0.5", "--help"});
  CommandLine args(argv.argc(), argv.argv());
  std::vector<std::string> seen;
  std::string scenario;
  double duration = 0.0, start = -1.0, pose[3] = {0, 0, 0};
  unsigned long long seed = 0;
  bool help = false;
  while (args.next()) {
    seen.push_back(args.option());
    if (args.is("--scenario")) scenario = args.value();
    else if (args.is("--duration")) duration = args.positive();
    else if (args.is("--seed")) seed = args.count();
    else if (args.is("--start")) start = args.nonNegative();
    else if (args.is("--initial-pose")) for (double& v : pose) v = args.number();
    else if (args.isHelp()) help = true;
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"--scenario", "--no-camera", "--duration", "--seed", "--start",
                                            "--initial-pose", "--help"}));
  EXPECT_EQ(scenario, "a.yaml");
  EXPECT_EQ(duration, 2.5);
  EXPECT_EQ(seed, 7u);
  EXPECT_EQ(start, 0.0);
  EXPECT_EQ(pose[0], 1.0);
  EXPECT_EQ(pose[1], -2.0);
  EXPECT_EQ(pose[2], 0.5);
  EXPECT_TRUE(help);
  EXPECT_FALSE(args.next());  // and stays at the end
}

TEST(CommandLine, AValueMayLookLikeAnOption) {
  Argv argv({"prog", "--output", "--weird-name", "-h"});
  CommandLine args(argv.argc(), argv.argv());
  ASSERT_TRUE(args.next());
  EXPECT_EQ(args.value(), "--weird-name");
  ASSERT_TRUE(args.next());
  EXPECT_TRUE(args.isHelp());
  EXPECT_FALSE(args.next());
}

TEST(CommandLine, TheLastOptionWithoutItsValueIsNamed) {
  Argv argv({"prog", "--seed"});
  CommandLine args(argv.argc(), argv.argv());
  ASSERT_TRUE(args.next());
  EXPECT_EQ(ErrorOf([&] { args.value(); }), "--seed needs a value");
  EXPECT_EQ(ErrorOf([&] { args.count(); }), "--seed needs a value");
}

TEST(CommandLine, NumbersAreRefusedWithTheOption) {
  Argv argv({"prog", "--duration", "0", "--initial-pose", "nan", "--start", "-3", "--seed", "4.5"});
  CommandLine args(argv.argc(), argv.argv());
  std::vector<std::string> errors;
  while (args.next()) {
    errors.push_back(ErrorOf([&] {
      if (args.is("--duration")) args.positive();
      else if (args.is("--initial-pose")) args.number();
      else if (args.is("--start")) args.nonNegative();
      else if (args.is("--seed")) args.count();
    }));
  }
  EXPECT_EQ(errors, (std::vector<std::string>{"--duration must be > 0, got '0'",
                                              "--initial-pose expects a number, got 'nan'",
                                              "--start must be >= 0, got '-3'",
                                              "--seed expects a whole number >= 0, got '4.5'"}));
}

TEST(CommandLine, EmptyCommandLine) {
  Argv argv({"prog"});
  CommandLine args(argv.argc(), argv.argv());
  EXPECT_FALSE(args.next());
}

// ReadCommandLine with one known option, --seed N; what it printed on stderr
// and whether usage() ran.
struct Read {
  std::optional<int> status;
  std::string stderr_text;
  bool usage = false;
  unsigned long long seed = 0;
};

Read ReadWith(std::vector<std::string> words, const std::string& unknown = "unknown option") {
  words.insert(words.begin(), "prog");
  Argv argv(words);
  Read r;
  testing::internal::CaptureStderr();
  r.status = ReadCommandLine(
      argv.argc(), argv.argv(), "tag_amcl_prog", [&] { r.usage = true; },
      [&](CommandLine& args) {
        if (args.is("--seed")) r.seed = args.count();
        else return false;
        return true;
      },
      unknown);
  r.stderr_text = testing::internal::GetCapturedStderr();
  return r;
}

TEST(ReadCommandLine, RunsOnWhenEveryOptionIsKnown) {
  const Read r = ReadWith({"--seed", "5"});
  EXPECT_FALSE(r.status.has_value());
  EXPECT_EQ(r.seed, 5u);
  EXPECT_EQ(r.stderr_text, "");
  EXPECT_FALSE(r.usage);
  EXPECT_FALSE(ReadWith({}).status.has_value());
}

TEST(ReadCommandLine, HelpPrintsTheUsageAndExitsZero) {
  for (const char* help : {"-h", "--help"}) {
    const Read r = ReadWith({"--seed", "5", help, "--unknown"});
    EXPECT_EQ(r.status, std::optional<int>(0)) << help;
    EXPECT_TRUE(r.usage);
    EXPECT_EQ(r.stderr_text, "");
  }
}

TEST(ReadCommandLine, AnUnknownOptionIsNamedWithTheUsage) {
  Read r = ReadWith({"--bogus", "--seed", "5"});
  EXPECT_EQ(r.status, std::optional<int>(2));
  EXPECT_EQ(r.stderr_text, "tag_amcl_prog: unknown option --bogus\n");
  EXPECT_TRUE(r.usage);
  EXPECT_EQ(r.seed, 0u);  // nothing after it is read
  r = ReadWith({"--bogus"}, "unknown argument");
  EXPECT_EQ(r.stderr_text, "tag_amcl_prog: unknown argument --bogus\n");
}

TEST(ReadCommandLine, ARefusedValueIsNamedWithoutTheUsage) {
  Read r = ReadWith({"--seed"});
  EXPECT_EQ(r.status, std::optional<int>(2));
  EXPECT_EQ(r.stderr_text, "tag_amcl_prog: --seed needs a value\n");
  EXPECT_FALSE(r.usage);
  r = ReadWith({"--seed", "-1"});
  EXPECT_EQ(r.status, std::optional<int>(2));
  EXPECT_EQ(r.stderr_text, "tag_amcl_prog: --seed expects a whole number >= 0, got '-1'\n");
}

TEST(SplitSetting, SplitsAtTheFirstEquals) {
  const Setting s = SplitSetting("map_file=a=b.yaml");
  EXPECT_EQ(s.key, "map_file");
  EXPECT_EQ(s.value, "a=b.yaml");
  EXPECT_EQ(s.text, "map_file=a=b.yaml");
  const Setting empty = SplitSetting("laser_model_type=");
  EXPECT_EQ(empty.key, "laser_model_type");
  EXPECT_EQ(empty.value, "");
  EXPECT_EQ(ErrorOf([] { SplitSetting("max_particles"); }), "--set expects key=value, got 'max_particles'");
  EXPECT_EQ(ErrorOf([] { SplitSetting("x", "landmarks.key=value"); }), "--set expects landmarks.key=value, got 'x'");
}

TEST(SettingList, KeepsTheScopesApartInOrder) {
  SettingList list("landmarks");
  for (const char* text : {"max_particles=2000", "landmarks.heading_correction=false", "random_seed=3",
                           "landmarks.use_omnicam=false", "landmarksx=1"}) {
    list.add(text);
  }
  const std::vector<Setting> main = list.settings();
  ASSERT_EQ(main.size(), 3u);
  EXPECT_EQ(main[0].key, "max_particles");
  EXPECT_EQ(main[0].value, "2000");
  EXPECT_EQ(main[1].text, "random_seed=3");
  EXPECT_EQ(main[2].key, "landmarksx");  // not the scope: no dot
  const std::vector<Setting> scoped = list.scoped();
  ASSERT_EQ(scoped.size(), 2u);
  EXPECT_EQ(scoped[0].key, "heading_correction");
  EXPECT_EQ(scoped[0].value, "false");
  EXPECT_EQ(scoped[1].key, "use_omnicam");
  EXPECT_EQ(list.scopedTexts(), (std::vector<std::string>{"heading_correction=false", "use_omnicam=false"}));
}

TEST(SettingList, AMalformedOneIsRefusedWhenRead) {
  SettingList list("landmarks");
  list.add("max_particles");  // accepted here: the program refuses it where it applies the settings
  list.add("landmarks.gate");
  EXPECT_EQ(ErrorOf([&] { list.settings(); }), "--set expects key=value, got 'max_particles'");
  EXPECT_EQ(ErrorOf([&] { list.scoped(); }), "--set expects landmarks.key=value, got 'gate'");
}

TEST(ParseLooseNumberList, ReadsEachItemAsAtof) {
  EXPECT_EQ(ParseLooseNumberList("1,1.5,2"), (std::vector<double>{1.0, 1.5, 2.0}));
  EXPECT_EQ(ParseLooseNumberList("0"), (std::vector<double>{0.0}));
  EXPECT_EQ(ParseLooseNumberList(""), (std::vector<double>{}));
  EXPECT_EQ(ParseLooseNumberList("3,abc,,4x"), (std::vector<double>{3.0, 0.0, 0.0, 4.0}));
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
