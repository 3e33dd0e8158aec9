// tag_localizer_node: robot pose in the map from pairs of AprilTags with
// known map positions (tag_seed), for tag_amcl_node to seed and re-seed from.
#include <ros/ros.h>

#include <cstring>
#include <exception>
#include <iostream>

#include "tag_amcl/ros/tag_localizer_node.h"
#include "tag_amcl/ros/tag_localizer_node_params.h"

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--defaults") == 0) {
    tag_amcl::ValueParamReader node({}, "defaults");
    std::vector<std::string> errors;
    tag_amcl::LoadTagLocalizerNodeParams(&node, &errors);
    std::cout << "# Every parameter tag_localizer_node reads, with its default.\n"
              << tag_amcl::ParamValuesYaml("tag_localizer_node", node.values());
    return 0;
  }
  ros::init(argc, argv, "tag_localizer");
  // Held outside the try: when the last NodeHandle goes, roscpp shuts down
  // and rosconsole with it, and the fatal line below would be lost.
  ros::NodeHandle nh, private_nh("~");
  try {
    tag_amcl::TagLocalizerNode node(nh, private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("tag_localizer: %s", e.what());
    return 1;
  }
  return 0;
}
