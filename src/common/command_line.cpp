#include "tag_amcl/common/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "tag_amcl/common/validation.h"

namespace tag_amcl {

double ParseNumberArgument(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(value)) {
    ThrowIfInvalid("", {option + " expects a number, got '" + text + "'"});
  }
  return value;
}

double ParsePositiveArgument(const std::string& option, const std::string& text) {
  const double value = ParseNumberArgument(option, text);
  if (!(value > 0.0)) ThrowIfInvalid("", {option + " must be > 0, got '" + text + "'"});
  return value;
}

double ParseNonNegativeArgument(const std::string& option, const std::string& text) {
  const double value = ParseNumberArgument(option, text);
  if (value < 0.0) ThrowIfInvalid("", {option + " must be >= 0, got '" + text + "'"});
  return value;
}

unsigned long long ParseCountArgument(const std::string& option, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || text[0] == '+' || end != text.c_str() + text.size() || errno == ERANGE) {
    ThrowIfInvalid("", {option + " expects a whole number >= 0, got '" + text + "'"});
  }
  return value;
}

std::vector<double> ParseLooseNumberList(const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::atof(item.c_str()));
  return out;
}

bool CommandLine::next() {
  if (++index_ >= argc_) return false;
  option_ = argv_[index_];
  return true;
}

std::string CommandLine::value() {
  if (index_ + 1 >= argc_) ThrowIfInvalid("", {option_ + " needs a value"});
  return argv_[++index_];
}

std::optional<int> ReadCommandLine(int argc, char** argv, const std::string& program,
                                   const std::function<void()>& usage,
                                   const std::function<bool(CommandLine& args)>& option, const std::string& unknown) {
  CommandLine args(argc, argv);
  try {
    while (args.next()) {
      if (args.isHelp()) {
        usage();
        return 0;
      }
      if (!option(args)) {
        std::cerr << program << ": " << unknown << " " << args.option() << "\n";
        usage();
        return 2;
      }
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }
  return std::nullopt;
}

Setting SplitSetting(const std::string& text, const std::string& form) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) ThrowIfInvalid("", {"--set expects " + form + ", got '" + text + "'"});
  return {text.substr(0, eq), text.substr(eq + 1), text};
}

void SettingList::add(const std::string& text) {
  if (text.rfind(prefix_, 0) == 0) scoped_.push_back(text.substr(prefix_.size()));
  else main_.push_back(text);
}

std::vector<Setting> SettingList::settings() const {
  std::vector<Setting> out;
  for (const std::string& text : main_) out.push_back(SplitSetting(text));
  return out;
}

std::vector<Setting> SettingList::scoped() const {
  std::vector<Setting> out;
  for (const std::string& text : scoped_) out.push_back(SplitSetting(text, prefix_ + "key=value"));
  return out;
}

}  // namespace tag_amcl
