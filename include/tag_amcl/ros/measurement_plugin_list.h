#pragma once
// The node's ~measurement_plugins parameter: a list of {name, type}, read
// and checked in this one place.

#include <ros/node_handle.h>

#include <string>
#include <vector>

namespace tag_amcl {

constexpr char kMeasurementPluginsKey[] = "measurement_plugins";

struct MeasurementPluginSpec {
  std::string name;  // unique; its parameters live under ~<name>
  std::string type;  // pluginlib class, e.g. tag_amcl/LandmarkMeasurementModel
};

// Empty when the parameter is absent; one message per problem (not a list,
// an entry without name or type, a duplicate name).
std::vector<MeasurementPluginSpec> ReadMeasurementPluginList(const ros::NodeHandle& private_nh,
                                                             std::vector<std::string>* errors);

}  // namespace tag_amcl
