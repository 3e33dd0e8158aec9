// tag_amcl_sim_node: the Robotino simulator, live (see tag_amcl/ros/sim_node.h).
#include <ros/ros.h>

#include <exception>

#include "tag_amcl/ros/sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "tag_amcl_sim");
  try {
    tag_amcl::SimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("tag_amcl_sim: %s", e.what());
    return 1;
  }
  return 0;
}
