#include "tag_amcl/ros/measurement_plugin_list.h"

#include <set>

#include <xmlrpcpp/XmlRpcValue.h>

namespace tag_amcl {

std::vector<MeasurementPluginSpec> ReadMeasurementPluginList(const ros::NodeHandle& private_nh,
                                                             std::vector<std::string>* errors) {
  std::vector<MeasurementPluginSpec> specs;
  const std::string key = kMeasurementPluginsKey;
  if (!private_nh.hasParam(key)) return specs;
  XmlRpc::XmlRpcValue list;
  private_nh.getParam(key, list);
  if (list.getType() != XmlRpc::XmlRpcValue::TypeArray) {
    errors->push_back("measurement_plugins must be a list of {name: ..., type: ...}");
    return specs;
  }
  std::set<std::string> names;
  for (int k = 0; k < list.size(); ++k) {
    XmlRpc::XmlRpcValue& entry = list[k];
    const std::string where = "measurement_plugins[" + std::to_string(k) + "]";
    if (entry.getType() != XmlRpc::XmlRpcValue::TypeStruct || !entry.hasMember("name") ||
        !entry.hasMember("type") || entry["name"].getType() != XmlRpc::XmlRpcValue::TypeString ||
        entry["type"].getType() != XmlRpc::XmlRpcValue::TypeString) {
      errors->push_back(where + " needs string keys name and type");
      continue;
    }
    MeasurementPluginSpec spec{static_cast<std::string>(entry["name"]),
                               static_cast<std::string>(entry["type"])};
    if (!names.insert(spec.name).second) {
      errors->push_back(where + ": the name '" + spec.name + "' is used twice");
      continue;
    }
    specs.push_back(spec);
  }
  return specs;
}

}  // namespace tag_amcl
