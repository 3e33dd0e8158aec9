// tag_amcl_sim_run: a scenario through the localizer and the tag localizer in
// one process (no ROS master), faster than real time, one CSV row per scan:
//   t,truth_x,truth_y,truth_yaw,has_estimate,x,y,yaw,state,particles,
//   sigma_x,sigma_y,sigma_yaw,updated,seed,scan_fit,scan_conflict,scan_support,
//   kidnap_declared,fell_back,recovered,kidnap_cleared,expanded,reason
// and with --landmarks (the landmark plugin's core added to the localizer,
// fed the omnicamera frames) four more columns:
//   lines,points,heading_hint,heading_offset
// The experiments (tools/run_experiments.py, tools/corridor_experiment.py)
// and `make demo` read it.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "tag_amcl/common/command_line.h"
#include "tag_amcl/experiments/simulated_run.h"
#include "tag_amcl/ros/landmark_plugin_params.h"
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
         "         [--landmarks PLUGIN.yaml|default] [--save-feature-map FEATURES.yaml]\n"
         "         [--record-feature-map RECORDED.yaml] [--camera-timing]\n"
         "proposed: starts UNINITIALIZED and is seeded by dual tags; classic: uniform global\n"
         "localization at the first scan, LiDAR only; tracking: starts at the true pose.\n"
         "NODE.yaml holds tag_amcl_node parameters, TAG.yaml tag_localizer_node parameters\n"
         "(its tag_map, or --tag-map, is required for proposed).\n"
         "--landmarks adds the landmark plugin (tag_amcl/LandmarkMeasurementModel's core) with\n"
         "the keys of its ~<name>/ parameters: a flat YAML of them, a tag_amcl_node file with\n"
         "measurement_plugins (config/landmarks.yaml), or 'default'; --set landmarks.KEY=VALUE\n"
         "overrides one (e.g. landmarks.heading_correction=false). The feature map is built from\n"
         "the world (with its vertical edges) unless landmarks.feature_map_file is set; the\n"
         "omnicamera comes from the scenario. --record-feature-map records one by driving: the\n"
         "scans' points and the point landmarks placed by the estimate while TRACKING, built with\n"
         "the same cell_size/face_offset keys and saved at the end.\n"
         "--camera-timing appends the columns seed_mahalanobis2,camera_time_offset,offset_estimated,\n"
         "offset_estimate,offset_sigma,offset_samples and prints the true camera time offset (the\n"
         "seeds' mean exposure - stamp).\n";
}

// The landmark plugin's keys from --landmarks: a flat mapping of them, or a
// tag_amcl_node parameter file whose measurement_plugins names a
// tag_amcl/LandmarkMeasurementModel (its mapping under that name), or
// "default" (none). Returned as a flat YAML file for YamlParamReader.
std::string LandmarkParamFile(const std::string& source, const std::string& scratch_dir) {
  YAML::Node keys(YAML::NodeType::Map);
  if (source != "default") {
    YAML::Node root;
    try {
      root = YAML::LoadFile(source);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error("--landmarks " + source + ": " + e.what());
    }
    if (root.IsMap() && root["measurement_plugins"]) {
      const std::string name = tag_amcl::LandmarkPluginName(root["measurement_plugins"]);
      if (name.empty()) throw std::runtime_error("--landmarks " + source + ": measurement_plugins has no tag_amcl/LandmarkMeasurementModel");
      if (root[name] && !root[name].IsMap()) throw std::runtime_error("--landmarks " + source + ": '" + name + "' must be a mapping");
      if (root[name]) keys = root[name];
    } else if (root.IsMap()) {
      keys = root;
    } else if (!root.IsNull()) {
      throw std::runtime_error("--landmarks " + source + " must be a mapping of key: value");
    }
  }
  const std::string path = scratch_dir + "/landmarks.yaml";
  std::ofstream out(path);
  out << keys << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
  return path;
}

std::string Csv(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, params_path, tag_params_path, tag_map_path, output_path, method = "proposed";
  std::string landmarks_source, save_feature_map, record_feature_map;
  tag_amcl::SettingList overrides("landmarks");
  long long seed = -1, filter_seed = -1;
  double duration = -1.0, camera_rate = -1.0;
  bool camera_timing = false;
  auto option = [&](tag_amcl::CommandLine& args) {
    if (args.is("--scenario")) scenario_path = args.value();
    else if (args.is("--params")) params_path = args.value();
    else if (args.is("--tag-params")) tag_params_path = args.value();
    else if (args.is("--tag-map")) tag_map_path = args.value();
    else if (args.is("--output")) output_path = args.value();
    else if (args.is("--method")) method = args.value();
    else if (args.is("--seed")) seed = static_cast<long long>(args.count());
    else if (args.is("--filter-seed")) filter_seed = static_cast<long long>(args.count());
    else if (args.is("--duration")) duration = args.positive();
    else if (args.is("--camera-rate")) camera_rate = args.positive();
    else if (args.is("--set")) overrides.add(args.value());
    else if (args.is("--landmarks")) landmarks_source = args.value();
    else if (args.is("--save-feature-map")) save_feature_map = args.value();
    else if (args.is("--record-feature-map")) record_feature_map = args.value();
    else if (args.is("--camera-timing")) camera_timing = true;
    else return false;
    return true;
  };
  const std::optional<int> status = tag_amcl::ReadCommandLine(argc, argv, "tag_amcl_sim_run", Usage, option);
  if (status) return *status;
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
    if (landmarks_source.empty()) scenario.omnicam.enabled = false;  // not needed: not rendered

    tag_amcl::YamlParamReader reader(params_path);
    for (const tag_amcl::Setting& s : overrides.settings()) reader.set(s.key, s.value);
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
    if (landmarks_source.empty() && !overrides.scopedTexts().empty()) {
      errors.push_back("--set landmarks." + overrides.scopedTexts().front() + " needs --landmarks");
    }
    if (landmarks_source.empty() && !save_feature_map.empty()) errors.push_back("--save-feature-map needs --landmarks");
    if (landmarks_source.empty() && !record_feature_map.empty()) {
      errors.push_back("--record-feature-map needs --landmarks");
    }
    if (!landmarks_source.empty()) {
      char scratch[] = "/tmp/tag_amcl_sim_run_XXXXXX";
      if (!mkdtemp(scratch)) throw std::runtime_error("cannot create a scratch directory in /tmp");
      const std::string file = LandmarkParamFile(landmarks_source, scratch);
      tag_amcl::YamlParamReader landmark_reader(file);
      std::remove(file.c_str());
      rmdir(scratch);
      for (const tag_amcl::Setting& s : overrides.scoped()) landmark_reader.set(s.key, s.value);
      std::vector<std::string> landmark_errors;
      const tag_amcl::LandmarkPluginParams lp = tag_amcl::LoadLandmarkPluginParams(&landmark_reader, &landmark_errors);
      for (const std::string& key : landmark_reader.unusedKeys()) {
        landmark_errors.push_back("'" + key + "' is not a landmark plugin parameter");
      }
      // The camera comes from the scenario here: its calibration is not required.
      for (const std::string& e : landmark_errors) {
        if (e.rfind("omnicam_calibration is required", 0) != 0) errors.push_back("landmarks: " + e);
      }
      options.use_landmarks = true;
      options.landmarks = lp.reweighter;
      options.feature_map = lp.feature_map;
      options.feature_map_file = lp.feature_map_file;
      options.save_feature_map = save_feature_map.empty() ? lp.save_feature_map : save_feature_map;
      options.record_feature_map = record_feature_map;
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
             "sigma_yaw,updated,seed,scan_fit,scan_conflict,scan_support,kidnap_declared,fell_back,recovered,"
             "kidnap_cleared,expanded,reason"
          << (options.use_landmarks ? ",lines,points,heading_hint,heading_offset" : "")
          << (camera_timing ? ",seed_mahalanobis2,camera_time_offset,offset_estimated,offset_estimate,offset_sigma,"
                              "offset_samples"
                            : "")
          << "\n";
    }
    tag_amcl::SimulatedRun run(scenario, node.localizer, tag_map, options);
    const auto start = std::chrono::steady_clock::now();
    char line[512];
    run.run([&](const tag_amcl::RunRow& r) {
      if (!csv.is_open()) return;
      std::snprintf(line, sizeof(line), "%.4f,%.5f,%.5f,%.6f,%d,%.5f,%.5f,%.6f,%s,%zu,%.5f,%.5f,%.6f,%d,%s,%.4f,%.4f,%.4f,%d,%d,%d,%d,%d,",
                    r.t, r.truth.x, r.truth.y, r.truth.yaw, r.has_estimate ? 1 : 0, r.estimate.x,
                    r.estimate.y, r.estimate.yaw, tag_amcl::ToString(r.state).c_str(), r.particles,
                    r.spread.sigma_x, r.spread.sigma_y, r.spread.sigma_yaw, r.filter_updated ? 1 : 0,
                    r.seed_applied ? tag_amcl::ToString(r.seed_outcome).c_str() : "", r.scan_fit,
                    r.scan_conflict, r.scan_support, r.kidnap_declared ? 1 : 0,
                    r.fell_back_to_global ? 1 : 0, r.recovered ? 1 : 0, r.kidnap_cleared ? 1 : 0,
                    r.expanded ? 1 : 0);
      csv << line << Csv(r.reason);
      if (options.use_landmarks) {
        std::snprintf(line, sizeof(line), ",%d,%d,%d,%.6f", r.landmark_lines, r.landmark_points, r.heading_hint ? 1 : 0,
                      r.heading_offset);
        csv << line;
      }
      if (camera_timing) {
        std::snprintf(line, sizeof(line), ",%.3f,%.6f,%d,%.6f,%.6f,%d", r.seed_mahalanobis2, r.camera_time_offset,
                      r.offset_estimated ? 1 : 0, r.offset_estimate, r.offset_sigma, r.offset_samples);
        csv << line;
      }
      csv << "\n";
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const tag_amcl::RunCounts& c = run.counts();
    std::printf("tag_amcl_sim_run: %s, %s, seed %llu: %.1f s simulated in %.1f s wall; %d scans "
                "(filter %.3f ms/scan), %d camera frames (tags %.1f ms/frame), %d seeds\n",
                scenario.name.c_str(), method.c_str(), static_cast<unsigned long long>(scenario.seed),
                scenario.duration, wall, c.scans, c.scans ? 1e3 * c.filter_seconds / c.scans : 0.0,
                c.camera_frames, c.camera_frames ? 1e3 * c.tag_processing_seconds / c.camera_frames : 0.0,
                c.seeds);
    if (options.use_landmarks) {
      std::printf("tag_amcl_sim_run: landmarks: feature map %zu lines, %zu points; %d omnicamera frames (edges "
                  "%.3f ms/frame when each arrives); %d of %d updates reweighted, %d heading hints; %.3f ms/update "
                  "in the plugin of %.3f ms/update\n",
                  c.feature_map_lines, c.feature_map_points, c.omni_frames,
                  c.omni_frames ? 1e3 * c.omni_frame_seconds / c.omni_frames : 0.0, c.landmark_reweighted,
                  c.filter_updates, c.heading_hints, c.filter_updates ? 1e3 * c.landmark_seconds / c.filter_updates : 0.0,
                  c.filter_updates ? 1e3 * c.filter_update_seconds / c.filter_updates : 0.0);
    }
    if (camera_timing) {
      std::printf("tag_amcl_sim_run: camera timing: true offset (mean exposure - stamp of the seeds) %.6f s\n",
                  c.seeds ? c.seed_exposure_offset_sum / c.seeds : 0.0);
    }
    if (!options.record_feature_map.empty()) {
      std::printf("tag_amcl_sim_run: recorded feature map %s: %d of %d updates (TRACKING), %zu surface points, "
                  "%d landmark sightings in %zu clusters -> %zu lines, %zu points (%zu vertical edges)\n",
                  options.record_feature_map.c_str(), c.recorded_updates, c.filter_updates,
                  c.recorded_surface_points, c.recorded_landmark_sightings, c.recorded_landmark_clusters,
                  c.recorded_lines, c.recorded_points, c.recorded_edge_points);
    }
  } catch (const std::exception& e) {
    std::cerr << "tag_amcl_sim_run: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
