#include "tag_amcl/ros/param_reader.h"

#include <XmlRpcValue.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace tag_amcl {
namespace {

// The value `v` holds if it is a T.
template <typename T>
bool HeldValue(const ParamValue& v, T* value) {
  const T* held = std::get_if<T>(&v);
  if (held) *value = *held;
  return held != nullptr;
}

// The spellings the YAML and the ROS reader accept besides the type itself,
// so one file means the same to the node and to the offline tool: a whole
// number written as a double for an int ("500.0"), 0 or 1 for a bool.
bool IntFromDouble(double as_double, int* value) {
  if (std::floor(as_double) != as_double) return false;
  *value = static_cast<int>(as_double);
  return true;
}

bool BoolFromInt(int as_int, bool* value) {
  if (as_int != 0 && as_int != 1) return false;
  *value = as_int == 1;
  return true;
}

}  // namespace

void ParamReader::typeError(const std::string& key, const char* type) {
  errors_.push_back(sourceOf(key) + ": '" + key + "' must be " + type);
}

template <typename T>
bool ParamReader::getTyped(const std::string& key, T* value,
                           bool (ParamReader::*read)(const std::string&, T*) const, const char* type) {
  asked_.insert(key);
  if (!hasKey(key)) return finish(key, value, false);
  if ((this->*read)(key, value)) return finish(key, value, true);
  typeError(key, type);
  return finish(key, value, false);
}

bool ParamReader::get(const std::string& key, double* value) {
  return getTyped(key, value, &ParamReader::readDouble, "a number");
}

bool ParamReader::get(const std::string& key, int* value) {
  return getTyped(key, value, &ParamReader::readInt, "an integer");
}

bool ParamReader::get(const std::string& key, bool* value) {
  return getTyped(key, value, &ParamReader::readBool, "true or false");
}

bool ParamReader::get(const std::string& key, std::string* value) {
  return getTyped(key, value, &ParamReader::readString, "a string");
}

std::vector<std::string> ParamReader::unusedKeys() const {
  std::vector<std::string> unused;
  for (const std::string& key : allKeys()) {
    if (!asked_.count(key)) unused.push_back(key);
  }
  return unused;
}

// --- values in memory --------------------------------------------------------

std::string ParamValuesYaml(const std::string& title, const ParamValues& values) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::BeginMap << YAML::Key << title << YAML::Value << YAML::BeginMap;
  for (const auto& entry : values) {
    out << YAML::Key << entry.first << YAML::Value;
    std::visit([&out](const auto& v) { out << v; }, entry.second);
  }
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

bool ValueParamReader::readDouble(const std::string& key, double* value) const {
  const ParamValue& v = values_in_.at(key);
  if (HeldValue(v, value)) return true;
  int as_int;  // an int where a double is asked for
  if (!HeldValue(v, &as_int)) return false;
  *value = as_int;
  return true;
}

bool ValueParamReader::readInt(const std::string& key, int* value) const {
  return HeldValue(values_in_.at(key), value);
}

bool ValueParamReader::readBool(const std::string& key, bool* value) const {
  return HeldValue(values_in_.at(key), value);
}

bool ValueParamReader::readString(const std::string& key, std::string* value) const {
  return HeldValue(values_in_.at(key), value);
}

std::vector<std::string> ValueParamReader::allKeys() const {
  std::vector<std::string> keys;
  for (const auto& entry : values_in_) keys.push_back(entry.first);
  return keys;
}

// --- YAML -------------------------------------------------------------------

YamlParamReader::YamlParamReader(const std::string& path) : path_(path) {
  std::ifstream probe(path);
  if (!probe) throw std::runtime_error("parameter file " + path + " does not exist or cannot be read");
  try {
    root_ = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("parameter file " + path + " is not valid YAML: " + e.what());
  }
  if (root_.IsNull()) root_ = YAML::Node(YAML::NodeType::Map);
  if (!root_.IsMap()) throw std::runtime_error("parameter file " + path + " must be a mapping of key: value");
  file_keys_ = root_.size();
}

std::string YamlParamReader::sourceOf(const std::string& key) const {
  const auto origin = origins_.find(key);
  return origin == origins_.end() ? sourceName() : origin->second;
}

bool YamlParamReader::hasKey(const std::string& key) const { return bool(root_[key]); }

bool YamlParamReader::readDouble(const std::string& key, double* value) const {
  try {
    *value = root_[key].as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

// The same spellings as the ROS reader accepts, so one file means the same
// to the node and to the offline tool.
bool YamlParamReader::readInt(const std::string& key, int* value) const {
  try {
    *value = root_[key].as<int>();
    return true;
  } catch (const YAML::Exception&) {
  }
  double as_double;
  return readDouble(key, &as_double) && IntFromDouble(as_double, value);
}

bool YamlParamReader::readBool(const std::string& key, bool* value) const {
  try {
    *value = root_[key].as<bool>();
    return true;
  } catch (const YAML::Exception&) {
  }
  int as_int;
  try {
    as_int = root_[key].as<int>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return BoolFromInt(as_int, value);
}

bool YamlParamReader::readString(const std::string& key, std::string* value) const {
  if (!root_[key].IsScalar()) return false;
  *value = root_[key].as<std::string>();
  return true;
}

std::vector<std::string> YamlParamReader::allKeys() const {
  std::vector<std::string> keys;
  for (const auto& kv : root_) keys.push_back(kv.first.as<std::string>());
  return keys;
}

// --- ROS parameter server -----------------------------------------------------

bool RosParamReader::readDouble(const std::string& key, double* value) const {
  if (nh_.getParam(key, *value)) return true;
  int as_int;  // "1" in a launch file arrives as an int
  if (nh_.getParam(key, as_int)) {
    *value = as_int;
    return true;
  }
  return false;
}

bool RosParamReader::readInt(const std::string& key, int* value) const {
  if (nh_.getParam(key, *value)) return true;
  double as_double;  // accept 500.0 for an integer, refuse 500.5
  return nh_.getParam(key, as_double) && IntFromDouble(as_double, value);
}

bool RosParamReader::readBool(const std::string& key, bool* value) const {
  if (nh_.getParam(key, *value)) return true;
  int as_int;
  return nh_.getParam(key, as_int) && BoolFromInt(as_int, value);
}

bool RosParamReader::readString(const std::string& key, std::string* value) const {
  return nh_.getParam(key, *value);
}

std::vector<std::string> RosParamReader::allKeys() const {
  std::vector<std::string> keys;
  XmlRpc::XmlRpcValue all;
  if (!nh_.getParam("", all) || all.getType() != XmlRpc::XmlRpcValue::TypeStruct) return keys;
  for (auto it = all.begin(); it != all.end(); ++it) keys.push_back(it->first);
  return keys;
}

}  // namespace tag_amcl
