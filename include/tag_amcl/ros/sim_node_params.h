#pragma once
// Parameters of tag_amcl_sim_node (private namespace), read in this one place.

#include <string>
#include <vector>

#include "tag_amcl/ros/param_reader.h"

namespace tag_amcl {

struct SimNodeParams {
  std::string scenario;       // ~scenario: path of the scenario YAML (required)
  bool has_seed = false;      // ~seed: overrides the scenario's seed when set
  int seed = 0;
  double rate_factor = 1.0;   // ~rate_factor: simulated seconds per wall second (> 0)
  double clock_rate = 100.0;  // ~clock_rate: Hz of the loop and of /clock (use_sim_time)
  // ~stop_at_end: stop (and exit 0) when the scenario's duration is over;
  // false (default) keeps all sensors running with the robot standing at the
  // path's end, like a robot waiting for its next job.
  bool stop_at_end = false;
  bool camera = true;         // ~camera: false switches the C920 off (saves CPU)
  bool omnicam = true;        // ~omnicam: false switches the omnicamera off
  double max_lag = 0.25;      // ~max_lag: s of simulated time the node may fall behind before it slows its clock
};

SimNodeParams LoadSimNodeParams(ParamReader* reader, std::vector<std::string>* errors);

}  // namespace tag_amcl
