#include "tag_amcl/ros/sim_node.h"

#include <stdexcept>

#include "tag_amcl/ros/sim_msg_conversion.h"
#include "tag_amcl/sim/scenario_loader.h"

namespace tag_amcl {

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle private_nh) : nh_(nh), private_nh_(private_nh) {
  RosParamReader reader(private_nh_);
  std::vector<std::string> errors;
  params_ = LoadSimNodeParams(&reader, &errors);
  if (!errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
    throw std::runtime_error(all);
  }
  for (const std::string& key : reader.unusedKeys()) {
    ROS_WARN("tag_amcl_sim: parameter '%s' is not used", key.c_str());
  }
  Scenario scenario;
  try {
    scenario = LoadScenario(params_.scenario);
  } catch (const ScenarioError& e) {
    throw std::runtime_error(e.what());
  }
  if (params_.has_seed) scenario.seed = static_cast<uint64_t>(params_.seed);
  if (!params_.camera) scenario.camera.enabled = false;
  if (!params_.omnicam) scenario.omnicam.enabled = false;
  if (!params_.stop_at_end) scenario.duration = 0.0;  // endless
  nh_.param("/use_sim_time", use_sim_time_, false);
  if (!use_sim_time_) {
    // Stamps in wall time, as a real robot's drivers give them.
    scenario.start_time = ros::WallTime::now().toSec();
    if (params_.rate_factor != 1.0) {
      ROS_WARN("tag_amcl_sim: rate_factor %.2f without use_sim_time: stamps drift from the wall clock",
               params_.rate_factor);
    }
  }
  simulator_ = std::make_unique<Simulator>(scenario);
  if (use_sim_time_) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  publisher_ = std::make_unique<SimPublisher>(nh_, *simulator_);
  sim_anchor_ = sim_now_ = simulator_->startTime();
  wall_anchor_ = ros::WallTime::now();
  if (use_sim_time_) {
    rosgraph_msgs::Clock clock;
    clock.clock = ToRosTime(sim_now_);
    clock_pub_.publish(clock);
  }
  ROS_INFO("tag_amcl_sim: scenario '%s' (%s), seed %llu, %s, laser %s, camera %s, omnicam %s",
           scenario.name.c_str(), params_.scenario.c_str(), static_cast<unsigned long long>(scenario.seed),
           use_sim_time_ ? "publishing /clock" : "wall-clock stamps", scenario.laser_enabled ? "on" : "off",
           scenario.camera.enabled ? "on" : "off", scenario.omnicam.enabled ? "on" : "off");
  timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / params_.clock_rate), &SimNode::tick, this);
}

void SimNode::tick(const ros::WallTimerEvent&) {
  const ros::WallTime now = ros::WallTime::now();
  SimTime target = sim_anchor_ + SecondsToSimTime((now - wall_anchor_).toSec() * params_.rate_factor);
  // More than max_lag behind (rendering slower than real time): slow the
  // simulated clock down rather than publishing a burst of stale samples.
  const SimTime max_lag = SecondsToSimTime(params_.max_lag);
  if (target - sim_now_ > max_lag) {
    const SimTime slip = target - sim_now_ - max_lag;
    sim_anchor_ -= slip;
    slowed_seconds_ += SimTimeToSeconds(slip);
    target -= slip;
    if ((now - last_lag_warning_).toSec() > 10.0) {
      ROS_WARN("tag_amcl_sim: slower than %.2fx real time; simulated time held back %.1f s so far%s",
               params_.rate_factor, slowed_seconds_,
               use_sim_time_ ? "" : " (without use_sim_time the stamps lag the wall clock)");
      last_lag_warning_ = now;
    }
  }
  if (use_sim_time_) {
    rosgraph_msgs::Clock clock;
    clock.clock = ToRosTime(target);
    clock_pub_.publish(clock);
  }
  simulator_->runUntil(target, publisher_.get());
  sim_now_ = target;
  if (params_.stop_at_end && simulator_->finished()) {
    ROS_INFO("tag_amcl_sim: scenario finished after %.1f s", simulator_->timeOf(sim_now_));
    timer_.stop();
    ros::shutdown();
  }
}

}  // namespace tag_amcl
