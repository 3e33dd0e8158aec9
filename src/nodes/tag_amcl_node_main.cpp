// tag_amcl_node: particle-filter localization, a drop-in for ROS amcl.
#include <ros/ros.h>

#include <cstring>
#include <exception>
#include <iostream>

#include "tag_amcl/ros/landmark_plugin_params.h"
#include "tag_amcl/ros/localizer_node.h"
#include "tag_amcl/ros/localizer_node_params.h"

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--defaults") == 0) {
    tag_amcl::ValueParamReader node({}, "defaults"), landmarks({}, "defaults");
    std::vector<std::string> errors;
    tag_amcl::LoadLocalizerNodeParams(&node, &errors);
    tag_amcl::LoadLandmarkPluginParams(&landmarks, &errors, "");
    std::cout << "# Every parameter tag_amcl_node and its landmark plugin (~<name>/) read, with its default.\n"
              << tag_amcl::ParamValuesYaml("tag_amcl_node", node.values())
              << tag_amcl::ParamValuesYaml("landmark_plugin", landmarks.values());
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
