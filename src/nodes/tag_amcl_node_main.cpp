// tag_amcl_node: particle-filter localization, a drop-in for ROS amcl.
#include <pluginlib/class_loader.hpp>
#include <ros/ros.h>

#include <cstring>
#include <exception>
#include <iostream>

#include "tag_amcl/ros/localizer_node.h"
#include "tag_amcl/ros/localizer_node_params.h"
#include "tag_amcl/ros/measurement_model.h"

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--defaults") == 0) {
    tag_amcl::ValueParamReader node({}, "defaults");
    std::vector<std::string> errors;
    tag_amcl::LoadLocalizerNodeParams(&node, &errors);
    std::cout << "# Every parameter tag_amcl_node and its measurement plugins (~<name>/) read, with its default.\n"
              << tag_amcl::ParamValuesYaml("tag_amcl_node", node.values());
    // Each plugin says its own, loaded as the node loads it (found through
    // ROS_PACKAGE_PATH: source the workspace first).
    try {
      pluginlib::ClassLoader<tag_amcl::MeasurementModel> plugins("tag_amcl", "tag_amcl::MeasurementModel");
      for (const std::string& type : plugins.getDeclaredClasses()) {
        try {
          std::cout << plugins.createInstance(type)->parameterDefaultsYaml();
        } catch (const pluginlib::PluginlibException& e) {  // e.g. the test plugin in a build without tests
          std::cerr << "# measurement plugin " << type << " not loaded: " << e.what() << "\n";
        }
      }
    } catch (const std::exception& e) {
      std::cerr << "tag_amcl_node: the measurement plugins cannot be listed (is the workspace sourced?): "
                << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  ros::init(argc, argv, "tag_amcl");
  // Held outside the try: when the last NodeHandle goes, roscpp shuts down
  // and rosconsole with it, and the fatal line below would be lost.
  ros::NodeHandle nh, private_nh("~");
  try {
    tag_amcl::LocalizerNode node(nh, private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("tag_amcl: %s", e.what());
    return 1;
  }
  return 0;
}
