// tag_amcl_offline: runs tag_amcl's localizer over a bag (no ROS master) and
// writes the trajectory at every scan as CSV:
//   stamp,x,y,yaw,sx,sy,syaw,n_particles,update_ms
// --record-feature-map also records a feature map by driving (lines only: a
// bag has no omnicamera) from the estimate while TRACKING.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "tag_amcl/features/feature_map_io.h"
#include "tag_amcl/features/feature_map_recorder.h"
#include "tag_amcl/map/map_loader.h"
#include "tag_amcl/ros/bag_localization.h"
#include "tag_amcl/ros/localizer_node_params.h"
#include "tag_amcl/ros/param_reader.h"

namespace {

void Usage() {
  std::cerr << "usage: tag_amcl_offline --bag BAG --params PARAMS.yaml [--map MAP.yaml]\n"
               "         [--output TRAJ.csv] [--initial-pose X Y YAW] [--scan-topic /scan]\n"
               "         [--start S] [--duration S] [--set key=value]...\n"
               "         [--record-feature-map FEATURES.yaml] [--updates UPDATES.csv]\n"
               "PARAMS.yaml holds tag_amcl_node parameters (amcl names); --map overrides its\n"
               "map_file; --set overrides any key. --record-feature-map records the walls\n"
               "seen (scan points placed by the estimate while TRACKING) as a feature map.\n"
               "--updates writes one row per filter update: stamp,state,fit,through,short,\n"
               "conflict,support,sigma_x,sigma_y (the kidnap monitor's scan evidence).\n";
}

}  // namespace

int main(int argc, char** argv) {
  tag_amcl::BagRunOptions options;
  std::string params_path, map_path, output_path, record_path, updates_path;
  std::vector<std::string> overrides;
  bool has_pose = false;
  double pose[3] = {0, 0, 0};
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    auto next = [&](const char* name) -> std::string {
      if (k + 1 >= argc) {
        std::cerr << "tag_amcl_offline: " << name << " needs a value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    if (arg == "--bag") options.bag_path = next("--bag");
    else if (arg == "--params") params_path = next("--params");
    else if (arg == "--map") map_path = next("--map");
    else if (arg == "--output") output_path = next("--output");
    else if (arg == "--scan-topic") options.scan_topic = next("--scan-topic");
    else if (arg == "--start") options.start_offset = std::atof(next("--start").c_str());
    else if (arg == "--duration") options.duration = std::atof(next("--duration").c_str());
    else if (arg == "--set") overrides.push_back(next("--set"));
    else if (arg == "--record-feature-map") record_path = next("--record-feature-map");
    else if (arg == "--updates") updates_path = next("--updates");
    else if (arg == "--initial-pose") {
      for (double& v : pose) v = std::atof(next("--initial-pose").c_str());
      has_pose = true;
    } else if (arg == "-h" || arg == "--help") {
      Usage();
      return 0;
    } else {
      std::cerr << "tag_amcl_offline: unknown option " << arg << "\n";
      Usage();
      return 2;
    }
  }
  if (options.bag_path.empty() || params_path.empty()) {
    Usage();
    return 2;
  }

  try {
    tag_amcl::YamlParamReader reader(params_path);
    for (const std::string& kv : overrides) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) throw std::runtime_error("--set expects key=value, got '" + kv + "'");
      reader.set(kv.substr(0, eq), kv.substr(eq + 1));
    }
    if (has_pose) {
      reader.set("initial_pose_x", std::to_string(pose[0]));
      reader.set("initial_pose_y", std::to_string(pose[1]));
      reader.set("initial_pose_a", std::to_string(pose[2]));
    }
    if (!map_path.empty()) reader.set("map_file", map_path);
    std::vector<std::string> errors;
    const tag_amcl::LocalizerNodeParams params = tag_amcl::LoadLocalizerNodeParams(&reader, &errors);
    if (!errors.empty()) {
      std::string all;
      for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
      throw std::runtime_error("invalid parameters: " + all);
    }
    for (const auto& key : reader.unusedKeys()) {
      if (key != "gui_publish_rate" && key != "save_pose_rate") {
        std::cerr << "tag_amcl_offline: warning: parameter '" << key << "' is not used\n";
      }
    }
    if (params.map_file.empty()) throw std::runtime_error("no map: give --map or map_file");
    if (!params.has_initial_pose) {
      throw std::runtime_error("no initial pose: give --initial-pose or initial_pose_x/y/a");
    }
    auto map = std::make_shared<tag_amcl::OccupancyMap>(tag_amcl::LoadMapFromYaml(params.map_file));
    tag_amcl::Localizer localizer(params.localizer, map);
    localizer.setPose(params.initial_pose, params.initial_covariance);

    std::unique_ptr<tag_amcl::FeatureMapRecorder> recorder;
    tag_amcl::LinePointSet scan_points;
    if (!record_path.empty()) {
      recorder = std::make_unique<tag_amcl::FeatureMapRecorder>(tag_amcl::FeatureMapRecorderParams{});
    }

    std::unique_ptr<std::ofstream> csv;
    if (!output_path.empty()) {
      csv = std::make_unique<std::ofstream>(output_path);
      if (!*csv) throw std::runtime_error("cannot write " + output_path);
      *csv << "stamp,x,y,yaw,sx,sy,syaw,n_particles,update_ms\n";
    }
    std::unique_ptr<std::ofstream> updates_csv;
    if (!updates_path.empty()) {
      updates_csv = std::make_unique<std::ofstream>(updates_path);
      if (!*updates_csv) throw std::runtime_error("cannot write " + updates_path);
      *updates_csv << "stamp,state,fit,through,short,conflict,support,sigma_x,sigma_y\n";
    }
    tag_amcl::ParticleSpread last_spread;
    char line[256];
    // Every state change, as the node logs it (a replayed log shows the
    // kidnap monitor's false alarms, if any).
    tag_amcl::LocalizationState last_state = localizer.state();
    int kidnaps = 0, recovered = 0, cleared = 0;
    const tag_amcl::BagRunSummary summary = tag_amcl::RunLocalizerOnBag(
        options, params, &localizer, [&](const tag_amcl::ScanRecord& r) {
          last_spread = localizer.spread();
          if (localizer.state() != last_state) {
            std::printf("t = %.3f: %s -> %s: %s\n", r.stamp, tag_amcl::ToString(last_state).c_str(),
                        tag_amcl::ToString(localizer.state()).c_str(), localizer.transitionReason().c_str());
            last_state = localizer.state();
          }
          if (r.update.kidnap_declared) ++kidnaps;
          if (r.update.recovered) ++recovered;
          if (r.update.kidnap_cleared) ++cleared;
          if (updates_csv && r.update.filter_updated) {
            const tag_amcl::ScanConsistency& c = r.update.consistency;
            std::snprintf(line, sizeof(line), "%.6f,%s,%d,%d,%d,%.4f,%.4f,%.4f,%.4f\n", r.stamp,
                          tag_amcl::ToString(localizer.state()).c_str(), c.fit, c.through, c.short_of_map,
                          c.conflict(), c.support(), last_spread.sigma_x, last_spread.sigma_y);
            *updates_csv << line;
          }
          if (recorder && r.update.filter_updated && localizer.state() == tag_amcl::LocalizationState::kTracking) {
            tag_amcl::ScanToLinePoints(*r.scan, tag_amcl::ScanPointParams{}, &scan_points);
            recorder->add(r.pose_in_map, scan_points, {});
          }
          if (!csv) return;
          std::snprintf(line, sizeof(line), "%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%zu,%.4f\n",
                        r.stamp, r.pose_in_map.x, r.pose_in_map.y, r.pose_in_map.yaw,
                        last_spread.sigma_x, last_spread.sigma_y, last_spread.sigma_yaw,
                        localizer.particles().size(), r.update_ms);
          *csv << line;
        });
    std::printf("scans: %d (processed %d, without odometry %d)\n", summary.scans,
                summary.scans_processed, summary.scans_without_odometry);
    std::printf("filter updates: %d, time in filter: %.2f s\n", summary.filter_updates,
                summary.cpu_seconds_in_filter);
    std::printf("kidnaps declared: %d (recovered by hypotheses %d, cleared %d)\n", kidnaps, recovered,
                cleared);
    std::printf("final: %zu particles, sigma x %.3f m, y %.3f m, yaw %.2f deg\n",
                localizer.particles().size(), last_spread.sigma_x, last_spread.sigma_y,
                last_spread.sigma_yaw * 180.0 / M_PI);
    if (csv) std::printf("trajectory: %s\n", output_path.c_str());
    if (recorder) {
      const tag_amcl::FeatureMap recorded = recorder->build(tag_amcl::FeatureMapBuildParams{});
      tag_amcl::SaveFeatureMap(recorded, record_path);
      std::printf("recorded feature map %s: %d of %d updates (TRACKING), %zu surface points -> %zu lines, %zu points\n",
                  record_path.c_str(), recorder->updates(), summary.filter_updates, recorder->surfacePoints(),
                  recorded.lines().size(), recorded.points().size());
    }
  } catch (const std::exception& e) {
    std::cerr << "tag_amcl_offline: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
