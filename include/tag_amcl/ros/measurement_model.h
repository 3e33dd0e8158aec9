#pragma once
// The measurement plugin API of tag_amcl_node (pluginlib base class
// tag_amcl::MeasurementModel, exported in plugins.xml). A plugin adds its
// own evidence to every filter update: the core contract is
// filter/particle_reweighter.h (reweight the set after the laser model;
// optionally a heading hint for the motion sampling).
//
// The node loads the plugins listed in its private parameter
//   measurement_plugins:
//     - {name: landmarks, type: tag_amcl/LandmarkMeasurementModel}
// in that order, creates each with pluginlib (any package may export one:
// <export><tag_amcl plugin="${prefix}/my_plugins.xml"/></export>), and calls
// initialize() once per map. A plugin subscribes to what it needs on `nh`
// and reads its parameters from `private_nh` (~<name>/...). Callbacks and
// reweight() run on the node's one spinner thread: no locking needed.
//
// A minimal plugin: test/plugins/example_measurement_model.cpp.

#include <ros/node_handle.h>

#include <memory>
#include <string>

#include "tag_amcl/filter/particle_reweighter.h"
#include "tag_amcl/map/occupancy_map.h"

namespace tag_amcl {

class MeasurementModel : public ParticleReweighter {
 public:
  ~MeasurementModel() override = default;

  // name: the plugin's entry in measurement_plugins; nh: the node's
  // namespace (topics); private_nh: ~<name> (parameters); map: the map the
  // filter runs on (shared: keep it). Throw std::runtime_error on a bad
  // configuration: the node then refuses to start with that line.
  virtual void initialize(const std::string& name, ros::NodeHandle nh, ros::NodeHandle private_nh,
                          std::shared_ptr<const OccupancyMap> map) = 0;
  // The plugin's parameters with their defaults as a YAML mapping under the
  // plugin's section name ("" when it has none): tag_amcl_node --defaults
  // prints it, so the node need not link what the plugin is made of.
  virtual std::string parameterDefaultsYaml() const { return ""; }

 protected:
  MeasurementModel() = default;  // pluginlib creates plugins with it
};

}  // namespace tag_amcl
