#include "tag_amcl/ros/config_values.h"

#include <sstream>

namespace tag_amcl {

ParamValues ConfigMessageValues(const dynamic_reconfigure::Config& config) {
  ParamValues values;
  for (const auto& p : config.bools) values[p.name] = static_cast<bool>(p.value);
  for (const auto& p : config.ints) values[p.name] = static_cast<int>(p.value);
  for (const auto& p : config.doubles) values[p.name] = p.value;
  for (const auto& p : config.strs) values[p.name] = p.value;
  return values;
}

namespace {

double AsDouble(const ParamValue& v, double fallback) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const int* i = std::get_if<int>(&v)) return *i;
  return fallback;
}

}  // namespace

dynamic_reconfigure::Config ConfigMessageFrom(const ParamValues& values, const dynamic_reconfigure::Config& layout) {
  dynamic_reconfigure::Config config = layout;
  for (auto& p : config.bools) {
    const auto it = values.find(p.name);
    if (it != values.end() && std::holds_alternative<bool>(it->second)) p.value = std::get<bool>(it->second);
  }
  for (auto& p : config.ints) {
    const auto it = values.find(p.name);
    if (it != values.end() && std::holds_alternative<int>(it->second)) p.value = std::get<int>(it->second);
  }
  for (auto& p : config.doubles) {
    const auto it = values.find(p.name);
    if (it != values.end()) p.value = AsDouble(it->second, p.value);
  }
  for (auto& p : config.strs) {
    const auto it = values.find(p.name);
    if (it != values.end() && std::holds_alternative<std::string>(it->second)) {
      p.value = std::get<std::string>(it->second);
    }
  }
  return config;
}

ParamValues Overlay(ParamValues values, const dynamic_reconfigure::Config& config) {
  for (auto& entry : ConfigMessageValues(config)) values[entry.first] = entry.second;
  return values;
}

std::string ToText(const ParamValue& value) {
  std::ostringstream out;
  std::visit(
      [&out](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          out << (v ? "true" : "false");
        } else if constexpr (std::is_same_v<T, std::string>) {
          out << "'" << v << "'";
        } else {
          out << v;
        }
      },
      value);
  return out.str();
}

std::vector<std::string> ChangedValues(const ParamValues& before, const ParamValues& after) {
  std::vector<std::string> changed;
  for (const auto& entry : after) {
    const auto it = before.find(entry.first);
    const bool same = it != before.end() && (it->second == entry.second ||
                                             (!std::holds_alternative<std::string>(entry.second) &&
                                              !std::holds_alternative<bool>(entry.second) &&
                                              AsDouble(it->second, -1.0) == AsDouble(entry.second, -2.0)));
    if (!same) {
      changed.push_back(entry.first + ": " + (it == before.end() ? "unset" : ToText(it->second)) + " -> " +
                        ToText(entry.second));
    }
  }
  return changed;
}

}  // namespace tag_amcl
