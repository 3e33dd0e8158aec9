// tag_amcl_node: particle-filter localization, a drop-in for ROS amcl.
#include <ros/ros.h>

#include <exception>

#include "tag_amcl/ros/localizer_node.h"

int main(int argc, char** argv) {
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
