#pragma once
// One way to read parameters, two sources: the ROS parameter server (the
// node) and a YAML file of the same keys (tag_amcl_offline). Loading code is
// written once against this interface, so both programs read a parameter file
// identically. Every key asked for is remembered, so keys that nothing reads
// (typos) can be reported.

#include <yaml-cpp/yaml.h>

#include <ros/node_handle.h>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace tag_amcl {

using ParamValue = std::variant<bool, int, double, std::string>;
using ParamValues = std::map<std::string, ParamValue>;

class ParamReader {
 public:
  virtual ~ParamReader() = default;
  // Each returns true and sets *value when the key exists with a usable type;
  // a key with the wrong type is recorded in errors() and returns false.
  bool get(const std::string& key, double* value);
  bool get(const std::string& key, int* value);
  bool get(const std::string& key, bool* value);
  bool get(const std::string& key, std::string* value);
  bool has(const std::string& key) const { return hasKey(key); }

  const std::vector<std::string>& errors() const { return errors_; }
  // Every key asked for, with the value the caller ended with (read, or the
  // default it passed in): the complete parameter state of a load.
  const ParamValues& values() const { return values_; }
  // Keys present in the source that no get() asked for.
  std::vector<std::string> unusedKeys() const;
  // Where the values come from, for messages ("parameter", "file x.yaml").
  virtual std::string sourceName() const = 0;
  // Where this key's value comes from (a command-line override names its option).
  virtual std::string sourceOf(const std::string& key) const { (void)key; return sourceName(); }

 protected:
  virtual bool hasKey(const std::string& key) const = 0;
  virtual bool readDouble(const std::string& key, double* value) const = 0;
  virtual bool readInt(const std::string& key, int* value) const = 0;
  virtual bool readBool(const std::string& key, bool* value) const = 0;
  virtual bool readString(const std::string& key, std::string* value) const = 0;
  virtual std::vector<std::string> allKeys() const = 0;

 private:
  void typeError(const std::string& key, const char* type);
  // get() of one type: `read` is that type's readDouble/readInt/...; `type`
  // says in the error what the value must be.
  template <typename T>
  bool getTyped(const std::string& key, T* value, bool (ParamReader::*read)(const std::string&, T*) const,
                const char* type);
  template <typename T>
  bool finish(const std::string& key, const T* value, bool read) {
    values_[key] = *value;
    return read;
  }
  std::set<std::string> asked_;
  std::vector<std::string> errors_;
  ParamValues values_;
};

// `values` as a YAML mapping under `title` (--defaults of the nodes).
std::string ParamValuesYaml(const std::string& title, const ParamValues& values);

// Keys and values held in memory: a parameter state (values() of an earlier
// load) with some values changed, e.g. by dynamic_reconfigure.
class ValueParamReader : public ParamReader {
 public:
  ValueParamReader(ParamValues values, std::string source) : values_in_(std::move(values)), source_(std::move(source)) {}
  std::string sourceName() const override { return source_; }

 protected:
  bool hasKey(const std::string& key) const override { return values_in_.count(key) > 0; }
  bool readDouble(const std::string& key, double* value) const override;
  bool readInt(const std::string& key, int* value) const override;
  bool readBool(const std::string& key, bool* value) const override;
  bool readString(const std::string& key, std::string* value) const override;
  std::vector<std::string> allKeys() const override;

 private:
  ParamValues values_in_;
  std::string source_;
};

// Keys of a flat YAML mapping (amcl-style parameter file).
class YamlParamReader : public ParamReader {
 public:
  // Throws std::runtime_error with one line when the file is missing or malformed.
  explicit YamlParamReader(const std::string& path);
  // Overrides or adds a key (command-line options of the offline tool);
  // errors in its value name `origin` instead of the file.
  void set(const std::string& key, const std::string& value, const std::string& origin = "--set") {
    root_[key] = value;
    origins_[key] = origin;
  }
  // The file held no key at all (an empty file, or only comments).
  bool fileIsEmpty() const { return file_keys_ == 0; }
  std::string sourceName() const override { return "file " + path_; }
  std::string sourceOf(const std::string& key) const override;

 protected:
  bool hasKey(const std::string& key) const override;
  bool readDouble(const std::string& key, double* value) const override;
  bool readInt(const std::string& key, int* value) const override;
  bool readBool(const std::string& key, bool* value) const override;
  bool readString(const std::string& key, std::string* value) const override;
  std::vector<std::string> allKeys() const override;

 private:
  std::string path_;
  YAML::Node root_;
  size_t file_keys_ = 0;
  std::map<std::string, std::string> origins_;
};

// Private parameters of a node (~key).
class RosParamReader : public ParamReader {
 public:
  explicit RosParamReader(const ros::NodeHandle& private_nh) : nh_(private_nh) {}
  std::string sourceName() const override { return "parameter " + nh_.getNamespace(); }

 protected:
  bool hasKey(const std::string& key) const override { return nh_.hasParam(key); }
  bool readDouble(const std::string& key, double* value) const override;
  bool readInt(const std::string& key, int* value) const override;
  bool readBool(const std::string& key, bool* value) const override;
  bool readString(const std::string& key, std::string* value) const override;
  std::vector<std::string> allKeys() const override;

 private:
  ros::NodeHandle nh_;
};

}  // namespace tag_amcl
