// tag_amcl_sim_run: a scenario through the localizer and the tag localizer in
// one process (no ROS master), faster than real time, one CSV row per scan:
//   t,truth_x,truth_y,truth_yaw,has_estimate,x,y,yaw,state,particles,
//   sigma_x,sigma_y,sigma_yaw,updated,seed,scan_fit,kidnap_declared,fell_back,reason
// The experiments (tools/run_experiments.py) and `make demo` read it.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "tag_amcl/experiments/simulated_run.h"
#include "tag_amcl/ros/localizer_node_params.h"
#include "tag_amcl/ros/param_reader.h"
#include "tag_amcl/ros/tag_localizer_node_params.h"
#include "tag_amcl/sim/scenario_loader.h"

namespace {

void Usage() {
  std::cerr
      << "usage: tag_amcl_sim_run --scenario SCENARIO.yaml --params NODE.yaml [--output RUN.csv]\n"
         "         [--method proposed|classic|tracking] [--tag-params TAG.yaml] [--tag-map TAGS.yaml]\n"
         "         [--seed N] [--filter-seed N] [--duration S] [--camera-rate HZ] [--set key=value]...\n"
         "proposed: starts UNINITIALIZED and is seeded by dual tags; classic: uniform global\n"
         "localization at the first scan, LiDAR only; tracking: starts at the true pose.\n"
         "NODE.yaml holds tag_amcl_node parameters, TAG.yaml tag_localizer_node parameters\n"
         "(its tag_map, or --tag-map, is required for proposed).\n";
}

std::string Csv(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, params_path, tag_params_path, tag_map_path, output_path, method = "proposed";
  std::vector<std::string> overrides;
  long long seed = -1, filter_seed = -1;
  double duration = -1.0, camera_rate = -1.0;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    auto next = [&](const char* name) -> std::string {
      if (k + 1 >= argc) {
        std::cerr << "tag_amcl_sim_run: " << name << " needs a value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    if (arg == "--scenario") scenario_path = next("--scenario");
    else if (arg == "--params") params_path = next("--params");
    else if (arg == "--tag-params") tag_params_path = next("--tag-params");
    else if (arg == "--tag-map") tag_map_path = next("--tag-map");
    else if (arg == "--output") output_path = next("--output");
    else if (arg == "--method") method = next("--method");
    else if (arg == "--seed") seed = std::atoll(next("--seed").c_str());
    else if (arg == "--filter-seed") filter_seed = std::atoll(next("--filter-seed").c_str());
    else if (arg == "--duration") duration = std::atof(next("--duration").c_str());
    else if (arg == "--camera-rate") camera_rate = std::atof(next("--camera-rate").c_str());
    else if (arg == "--set") overrides.push_back(next("--set"));
    else if (arg == "-h" || arg == "--help") {
      Usage();
      return 0;
    } else {
      std::cerr << "tag_amcl_sim_run: unknown option " << arg << "\n";
      Usage();
      return 2;
    }
  }
  if (scenario_path.empty() || params_path.empty() ||
      (method != "proposed" && method != "classic" && method != "tracking")) {
    Usage();
    return 2;
  }

  try {
    tag_amcl::Scenario scenario = tag_amcl::LoadScenario(scenario_path);
    if (seed >= 0) scenario.seed = static_cast<uint64_t>(seed);
    if (duration > 0.0) scenario.duration = duration;
    if (camera_rate > 0.0) scenario.camera.rate = camera_rate;
    scenario.omnicam.enabled = false;

    tag_amcl::YamlParamReader reader(params_path);
    for (const std::string& kv : overrides) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw std::runtime_error("--set expects key=value, got '" + kv + "'");
      reader.set(kv.substr(0, eq), kv.substr(eq + 1));
    }
    std::vector<std::string> errors;
    tag_amcl::LocalizerNodeParams node = tag_amcl::LoadLocalizerNodeParams(&reader, &errors);
    if (filter_seed >= 0) node.localizer.random_seed = static_cast<uint64_t>(filter_seed);

    tag_amcl::SimulatedRunOptions options;
    options.start = method == "classic"    ? tag_amcl::StartMode::kGlobal
                    : method == "tracking" ? tag_amcl::StartMode::kTruth
                                           : tag_amcl::StartMode::kUninitialized;
    options.use_tags = method == "proposed";
    tag_amcl::TagMap tag_map;
    if (options.use_tags) {
      if (!tag_params_path.empty()) {
        tag_amcl::YamlParamReader tag_reader(tag_params_path);
        if (!tag_map_path.empty()) tag_reader.set("tag_map", tag_map_path);
        tag_amcl::TagLocalizerNodeParams tag_params = tag_amcl::LoadTagLocalizerNodeParams(&tag_reader, &errors);
        options.tags = tag_params.localizer;
        tag_map_path = tag_params.tag_map;
      }
      if (tag_map_path.empty()) errors.push_back("proposed needs --tag-map (or tag_map in --tag-params)");
      else tag_map = tag_amcl::LoadTagMap(tag_map_path);
    }
    if (!errors.empty()) {
      std::string all;
      for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
      throw std::runtime_error("invalid parameters: " + all);
    }

    std::ofstream csv;
    if (!output_path.empty()) {
      csv.open(output_path);
      if (!csv) throw std::runtime_error("cannot write " + output_path);
      csv << "t,truth_x,truth_y,truth_yaw,has_estimate,x,y,yaw,state,particles,sigma_x,sigma_y,"
             "sigma_yaw,updated,seed,scan_fit,kidnap_declared,fell_back,reason\n";
    }
    tag_amcl::SimulatedRun run(scenario, node.localizer, tag_map, options);
    const auto start = std::chrono::steady_clock::now();
    char line[512];
    run.run([&](const tag_amcl::RunRow& r) {
      if (!csv.is_open()) return;
      std::snprintf(line, sizeof(line), "%.4f,%.5f,%.5f,%.6f,%d,%.5f,%.5f,%.6f,%s,%zu,%.5f,%.5f,%.6f,%d,%s,%.4f,%d,%d,",
                    r.t, r.truth.x, r.truth.y, r.truth.yaw, r.has_estimate ? 1 : 0, r.estimate.x,
                    r.estimate.y, r.estimate.yaw, tag_amcl::ToString(r.state).c_str(), r.particles,
                    r.spread.sigma_x, r.spread.sigma_y, r.spread.sigma_yaw, r.filter_updated ? 1 : 0,
                    r.seed_applied ? tag_amcl::ToString(r.seed_outcome).c_str() : "", r.scan_fit,
                    r.kidnap_declared ? 1 : 0, r.fell_back_to_global ? 1 : 0);
      csv << line << Csv(r.reason) << "\n";
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const tag_amcl::RunCounts& c = run.counts();
    std::printf("tag_amcl_sim_run: %s, %s, seed %llu: %.1f s simulated in %.1f s wall; %d scans "
                "(filter %.3f ms/scan), %d camera frames (tags %.1f ms/frame), %d seeds\n",
                scenario.name.c_str(), method.c_str(), static_cast<unsigned long long>(scenario.seed),
                scenario.duration, wall, c.scans, c.scans ? 1e3 * c.filter_seconds / c.scans : 0.0,
                c.camera_frames, c.camera_frames ? 1e3 * c.tag_processing_seconds / c.camera_frames : 0.0,
                c.seeds);
  } catch (const std::exception& e) {
    std::cerr << "tag_amcl_sim_run: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
