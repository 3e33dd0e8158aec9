#include "tag_amcl/ros/sim_node_params.h"

#include <sstream>

namespace tag_amcl {

SimNodeParams LoadSimNodeParams(ParamReader* reader, std::vector<std::string>* errors) {
  SimNodeParams p;
  const std::string source = reader->sourceName();
  if (!reader->get("scenario", &p.scenario) || p.scenario.empty()) {
    errors->push_back(source + ": 'scenario' is required (path of a scenario YAML, e.g. "
                      "$(find tag_amcl)/scenarios/factory.yaml)");
  }
  p.has_seed = reader->get("seed", &p.seed);
  if (p.has_seed && p.seed < 0) errors->push_back(source + ": 'seed' (" + std::to_string(p.seed) + ") must be >= 0");
  reader->get("rate_factor", &p.rate_factor);
  if (!(p.rate_factor > 0.0) || p.rate_factor > 100.0) {
    std::ostringstream os;
    os << source << ": 'rate_factor' (" << p.rate_factor << ") must be in (0, 100]";
    errors->push_back(os.str());
  }
  reader->get("clock_rate", &p.clock_rate);
  if (!(p.clock_rate >= 10.0) || p.clock_rate > 1000.0) {
    std::ostringstream os;
    os << source << ": 'clock_rate' (" << p.clock_rate << ") must be in [10, 1000] Hz";
    errors->push_back(os.str());
  }
  reader->get("stop_at_end", &p.stop_at_end);
  reader->get("camera", &p.camera);
  reader->get("omnicam", &p.omnicam);
  reader->get("max_lag", &p.max_lag);
  if (!(p.max_lag > 0.0)) errors->push_back(source + ": 'max_lag' must be > 0");
  for (const std::string& e : reader->errors()) errors->push_back(e);
  return p;
}

}  // namespace tag_amcl
