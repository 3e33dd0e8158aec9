#pragma once
// A program's command line: its options one at a time, the value after an
// option, numbers read whole (so that "abc", "nan" or "5x" are refused with
// the option's name instead of silently becoming 0 (std::atof) or an endless
// run), and the repeated --set key=value. Every refusal is a
// std::invalid_argument (ThrowIfInvalid) whose message the program prints
// after its own name ("tag_amcl_sim_run: --seed needs a value").

#include <functional>
#include <optional>
#include <string>
#include <vector>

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

// The comma-separated list "1,1.5,2" as std::atof reads each item (an item
// that is not a number is 0): the lists of the experiment programs and the
// benchmarks, which have always been read so.
std::vector<double> ParseLooseNumberList(const std::string& text);

// The arguments of main(), one option at a time:
//   CommandLine args(argc, argv);
//   while (args.next()) {
//     if (args.is("--output")) output = args.value();
//     else if (args.is("--duration")) duration = args.positive();
//     else if (args.isHelp()) ...
//     else ... args.option() is unknown
//   }
// value() and the numbers consume the argument after the option.
class CommandLine {
 public:
  CommandLine(int argc, char** argv) : argc_(argc), argv_(argv) {}

  // Steps to the next option; false after the last argument.
  bool next();
  // The option stepped to ("--seed").
  const std::string& option() const { return option_; }
  bool is(const char* name) const { return option_ == name; }
  // -h or --help.
  bool isHelp() const { return option_ == "-h" || option_ == "--help"; }

  // The argument after the option; throws std::invalid_argument
  // ("--seed needs a value") when the option is the last argument.
  std::string value();
  // The value as a number: ParseNumberArgument and its kin with this option.
  double number() { return ParseNumberArgument(option_, value()); }
  double positive() { return ParsePositiveArgument(option_, value()); }
  double nonNegative() { return ParseNonNegativeArgument(option_, value()); }
  unsigned long long count() { return ParseCountArgument(option_, value()); }

 private:
  int argc_;
  char** argv_;
  int index_ = 0;
  std::string option_;
};

// A program's whole command line, the way every experiment and tool program
// reads it: `option` is called at each option (args.option()) and returns
// false for one it does not know. Returns nothing when the program is to run,
// else the status to exit with:
//   0 after -h or --help (usage() printed);
//   2 after an unknown option ("<program>: unknown option --x" on stderr,
//     `unknown` in place of "unknown option", then usage()) or a refused
//     value ("<program>: --seed needs a value").
std::optional<int> ReadCommandLine(int argc, char** argv, const std::string& program,
                                   const std::function<void()>& usage,
                                   const std::function<bool(CommandLine& args)>& option,
                                   const std::string& unknown = "unknown option");

// One --set key=value; `text` is the argument as given ("key=value").
struct Setting {
  std::string key, value, text;
};

// Splits `text` at its first '='; throws std::invalid_argument
// ("--set expects <form>, got '<text>'") when it has none.
Setting SplitSetting(const std::string& text, const std::string& form = "key=value");

// The repeated --set of a program with two parameter readers: an argument
// "<scope>.KEY=VALUE" is the scope's (kept without the prefix), every other
// one the main reader's. Both are split when read (settings(), scoped()), so
// that a malformed one is refused where the program applies them.
class SettingList {
 public:
  explicit SettingList(std::string scope) : prefix_(std::move(scope) + ".") {}

  void add(const std::string& text);

  // The main reader's, in order ("--set expects key=value, got 'x'").
  std::vector<Setting> settings() const;
  // The scope's, in order ("--set expects landmarks.key=value, got 'x'").
  std::vector<Setting> scoped() const;
  // The scope's as given, without the prefix.
  const std::vector<std::string>& scopedTexts() const { return scoped_; }

 private:
  std::string prefix_;
  std::vector<std::string> main_, scoped_;
};

}  // namespace tag_amcl
