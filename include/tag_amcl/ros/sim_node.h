#pragma once
// tag_amcl_sim_node: the simulator live. A wall-clock timer advances
// simulated time (rate_factor x real time) and publishes every sample due
// (SimPublisher). With /use_sim_time it also publishes /clock, so roslaunch,
// rviz and the localizer all run on the simulator's time; when rendering
// cannot keep up, the clock slows down instead of skipping frames. Without
// use_sim_time the run starts at the current wall time.

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <memory>

#include "tag_amcl/ros/sim_node_params.h"
#include "tag_amcl/ros/sim_publisher.h"
#include "tag_amcl/sim/simulator.h"

namespace tag_amcl {

class SimNode {
 public:
  // Throws std::runtime_error with one line for bad parameters or a bad
  // scenario (the main logs it and exits non-zero).
  SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh);

  const Simulator& simulator() const { return *simulator_; }

 private:
  void tick(const ros::WallTimerEvent& event);

  ros::NodeHandle nh_, private_nh_;
  SimNodeParams params_;
  bool use_sim_time_ = false;
  std::unique_ptr<Simulator> simulator_;
  std::unique_ptr<SimPublisher> publisher_;
  ros::Publisher clock_pub_;
  ros::WallTimer timer_;
  ros::WallTime wall_anchor_;
  SimTime sim_anchor_ = 0;
  SimTime sim_now_ = 0;
  ros::WallTime last_lag_warning_;
  double slowed_seconds_ = 0.0;
};

}  // namespace tag_amcl
