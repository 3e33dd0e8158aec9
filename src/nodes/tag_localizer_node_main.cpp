// tag_localizer_node: robot pose in the map from pairs of AprilTags with
// known map positions (tag_seed), for tag_amcl_node to seed and re-seed from.
#include <ros/ros.h>

#include <exception>

#include "tag_amcl/ros/tag_localizer_node.h"

int main(int argc, char** argv) {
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
