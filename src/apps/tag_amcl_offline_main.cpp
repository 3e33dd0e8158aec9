// tag_amcl_offline: runs tag_amcl's localizer over a bag (no ROS master) and
// writes the trajectory at every scan as CSV:
//   stamp,x,y,yaw,sx,sy,syaw,n_particles,update_ms
// --record-feature-map also records a feature map by driving (lines only: a
// bag has no omnicamera) from the estimate while TRACKING. --landmarks adds
// the landmark plugin's core (lines only: a bag has no omnicamera; keys as
// under the plugin's ~<name>/, --set landmarks.KEY=VALUE), --landmark-log
// writes what it did at each filter update, --landmark-observe-only runs it
// without letting it change the filter (diagnostics at the plain filter's poses).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tag_amcl/common/command_line.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/feature_map_io.h"
#include "tag_amcl/features/landmark_reweighter.h"
#include "tag_amcl/filter/pose_estimate.h"
#include "tag_amcl/ros/landmark_plugin_params.h"
#include "tag_amcl/features/feature_map_recording.h"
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
               "         [--landmarks PLUGIN.yaml|default] [--set landmarks.KEY=VALUE]...\n"
               "         [--landmark-log LOG.csv] [--landmark-residuals RES.csv] [--landmark-observe-only]\n"
               "PARAMS.yaml holds tag_amcl_node parameters (amcl names); --map overrides its\n"
               "map_file; --set overrides any key. --record-feature-map records the walls\n"
               "seen (scan points placed by the estimate while TRACKING) as a feature map.\n"
               "--updates writes one row per filter update: stamp,state,fit,through,short,\n"
               "conflict,support,sigma_x,sigma_y (the kidnap monitor's scan evidence).\n";
}

// The landmark plugin's keys: a flat mapping, or a node parameter file whose
// measurement_plugins names a tag_amcl/LandmarkMeasurementModel; "default": none.
std::string WriteLandmarkKeys(const std::string& source, const std::string& scratch) {
  YAML::Node keys(YAML::NodeType::Map);
  if (source != "default") {
    const YAML::Node root = YAML::LoadFile(source);
    if (root.IsMap() && root["measurement_plugins"]) {
      const std::string name = tag_amcl::LandmarkPluginName(root["measurement_plugins"]);
      if (name.empty()) throw std::runtime_error("--landmarks " + source + ": no tag_amcl/LandmarkMeasurementModel");
      if (root[name]) keys = root[name];
    } else if (root.IsMap()) {
      keys = root;
    }
  }
  std::ofstream out(scratch);
  out << keys << "\n";
  out.close();
  if (!out) throw std::runtime_error("cannot write " + scratch);
  return scratch;
}

double EffectiveSampleSize(const tag_amcl::ParticleSet& set) {
  double sum = 0.0, sum2 = 0.0;
  for (size_t i = 0; i < set.size(); ++i) {
    sum += set.weight()[i];
    sum2 += set.weight()[i] * set.weight()[i];
  }
  return sum2 > 0.0 ? sum * sum / sum2 : 0.0;
}

// The plugin's core with a per-update log; observe_only: it sees every
// update but changes nothing (its hint is dropped, it reweights a copy).
class LoggedLandmarks : public tag_amcl::ParticleReweighter {
 public:
  LoggedLandmarks(std::shared_ptr<tag_amcl::LandmarkReweighter> core, bool observe_only, std::FILE* log,
                  std::FILE* residuals)
      : core_(std::move(core)), observe_only_(observe_only), log_(log), residuals_(residuals) {
    if (log_) {
      std::fprintf(log_, "stamp,est_x,est_y,est_yaw,sx,sy,syaw,valid,offset_deg,confidence,second_peak,map_clarity,"
                         "scan_length,refusal,offered,lines,features_used,direction_ratio,degenerate,neff_before,"
                         "neff_after,n,lines_associated,mean_d2\n");
    }
    if (residuals_) std::fprintf(residuals_, "stamp,length,d_alpha,d_c,sd_alpha,sd_c,range\n");
  }
  bool headingHint(const tag_amcl::ReweightContext& context, const tag_amcl::ParticleSet& particles,
                   tag_amcl::HeadingHint* hint) override {
    spread_ = tag_amcl::ComputeSpread(particles);
    const bool offered = core_->headingHint(context, particles, hint);
    return offered && !observe_only_;
  }
  bool reweight(const tag_amcl::ReweightContext& context, tag_amcl::ParticleSet* particles) override {
    const double neff_before = EffectiveSampleSize(*particles);
    bool done;
    double neff_after;
    if (observe_only_) {
      copy_ = *particles;
      done = core_->reweight(context, &copy_);
      neff_after = EffectiveSampleSize(copy_);
    } else {
      done = core_->reweight(context, particles);
      neff_after = EffectiveSampleSize(*particles);
    }
    if (!log_) return done && !observe_only_;
    const tag_amcl::LandmarkUpdateStats& s = core_->lastUpdate();
    int associated = 0;
    double d2 = 0.0;
    if (done && context.has_estimate) {
      core_->explain(context.estimate, &associations_);
      const tag_amcl::LandmarkObservation& obs = core_->lastObservation();
      for (const tag_amcl::FeatureAssociation& a : associations_) {
        if (!a.is_line || a.map_feature < 0) continue;
        ++associated;
        d2 += a.mahalanobis2;
        if (!residuals_) continue;
        const tag_amcl::LineSegment& m = obs.lines[a.measured];
        const tag_amcl::LineSegment& k = core_->featureMap().lines()[a.map_feature];
        const tag_amcl::Pose2& e = context.estimate;
        const double da = tag_amcl::NormalizeAngle(m.alpha - (k.alpha - e.yaw));
        const double dc = m.c - (k.c - e.x * std::cos(k.alpha) - e.y * std::sin(k.alpha));
        std::fprintf(residuals_, "%.6f,%.3f,%.6f,%.5f,%.6f,%.5f,%.3f\n", context.stamp, m.length(), da, dc,
                     std::sqrt(m.var_alpha), std::sqrt(m.var_c), m.c);
      }
    }
    std::fprintf(log_, "%.6f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%d,%.4f,%.4f,%.4f,%.4f,%.3f,%d,%d,%d,%d,%.4f,%d,%.1f,%.1f,%zu,%d,%.3f\n",
                 context.stamp, s.heading_estimate.x, s.heading_estimate.y, s.heading_estimate.yaw, spread_.sigma_x,
                 spread_.sigma_y, spread_.sigma_yaw, s.heading_valid ? 1 : 0, s.heading_offset * 180.0 / M_PI,
                 s.heading_confidence, s.heading_second_peak, s.heading_map_clarity, s.heading_scan_length,
                 static_cast<int>(s.heading_refusal), s.heading_offered ? 1 : 0, s.lines, s.features_used,
                 core_->lastDirectionRatio(), core_->lastDegenerate() ? 1 : 0, neff_before, neff_after,
                 particles->size(), associated, associated ? d2 / associated : 0.0);
    return done && !observe_only_;
  }
  std::string name() const override { return core_->name(); }
  const tag_amcl::LandmarkReweighter& core() const { return *core_; }

 private:
  std::shared_ptr<tag_amcl::LandmarkReweighter> core_;
  bool observe_only_;
  std::FILE* log_;
  std::FILE* residuals_;
  tag_amcl::ParticleSpread spread_;
  tag_amcl::ParticleSet copy_;
  std::vector<tag_amcl::FeatureAssociation> associations_;
};

}  // namespace

int main(int argc, char** argv) {
  tag_amcl::BagRunOptions options;
  std::string params_path, map_path, output_path, record_path, updates_path;
  tag_amcl::SettingList overrides("landmarks");
  std::string landmarks_source, landmark_log_path, landmark_residuals_path;
  bool observe_only = false;
  bool has_pose = false;
  double pose[3] = {0, 0, 0};
  auto option = [&](tag_amcl::CommandLine& args) {
    if (args.is("--bag")) options.bag_path = args.value();
    else if (args.is("--params")) params_path = args.value();
    else if (args.is("--map")) map_path = args.value();
    else if (args.is("--output")) output_path = args.value();
    else if (args.is("--scan-topic")) options.scan_topic = args.value();
    else if (args.is("--start")) options.start_offset = args.nonNegative();
    else if (args.is("--duration")) options.duration = args.positive();
    else if (args.is("--set")) overrides.add(args.value());
    else if (args.is("--landmarks")) landmarks_source = args.value();
    else if (args.is("--landmark-log")) landmark_log_path = args.value();
    else if (args.is("--landmark-residuals")) landmark_residuals_path = args.value();
    else if (args.is("--landmark-observe-only")) observe_only = true;
    else if (args.is("--record-feature-map")) record_path = args.value();
    else if (args.is("--updates")) updates_path = args.value();
    else if (args.is("--initial-pose")) {
      for (double& v : pose) v = args.number();
      has_pose = true;
    } else {
      return false;
    }
    return true;
  };
  const std::optional<int> status = tag_amcl::ReadCommandLine(argc, argv, "tag_amcl_offline", Usage, option);
  if (status) return *status;
  if (options.bag_path.empty() || params_path.empty()) {
    Usage();
    return 2;
  }

  try {
    tag_amcl::YamlParamReader reader(params_path);
    if (reader.fileIsEmpty()) {
      throw std::runtime_error("parameter file " + params_path +
                               " holds no parameter (empty or only comments); give the node's parameters, "
                               "e.g. the robot's amcl file");
    }
    for (const tag_amcl::Setting& s : overrides.settings()) reader.set(s.key, s.value, "--set " + s.text);
    if (has_pose) {
      reader.set("initial_pose_x", std::to_string(pose[0]), "--initial-pose");
      reader.set("initial_pose_y", std::to_string(pose[1]), "--initial-pose");
      reader.set("initial_pose_a", std::to_string(pose[2]), "--initial-pose");
    }
    if (!map_path.empty()) reader.set("map_file", map_path, "--map");
    std::vector<std::string> errors;
    const tag_amcl::LocalizerNodeParams params = tag_amcl::LoadLocalizerNodeParams(&reader, &errors);
    if (!errors.empty()) {
      std::string all;
      for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
      throw std::runtime_error("invalid parameters: " + all);
    }
    for (const auto& key : reader.unusedKeys()) {
      std::cerr << "tag_amcl_offline: warning: parameter '" << key << "' is not used\n";
    }
    if (params.map_file.empty()) throw std::runtime_error("no map: give --map or map_file");
    if (!params.has_initial_pose) {
      throw std::runtime_error("no initial pose: give --initial-pose or initial_pose_x/y/a");
    }
    auto map = std::make_shared<tag_amcl::OccupancyMap>(tag_amcl::LoadMapFromYaml(params.map_file));
    tag_amcl::Localizer localizer(params.localizer, map);
    localizer.setPose(params.initial_pose, params.initial_covariance);

    std::shared_ptr<LoggedLandmarks> landmarks;
    std::FILE* landmark_log = nullptr;
    std::FILE* landmark_residuals = nullptr;
    if (landmarks_source.empty() &&
        !(overrides.scopedTexts().empty() && landmark_log_path.empty() && !observe_only)) {
      throw std::runtime_error("--set landmarks.*, --landmark-log and --landmark-observe-only need --landmarks");
    }
    if (!landmarks_source.empty()) {
      tag_amcl::YamlParamReader landmark_reader(WriteLandmarkKeys(
          landmarks_source,
          (output_path.empty() ? std::string("/tmp/tag_amcl_offline") : output_path) + ".landmarks.yaml"));
      for (const tag_amcl::Setting& s : overrides.scoped()) landmark_reader.set(s.key, s.value);
      landmark_reader.set("use_omnicam", "false");  // a bag of these logs has no omnicamera
      std::vector<std::string> landmark_errors;
      const tag_amcl::LandmarkPluginParams lp = tag_amcl::LoadLandmarkPluginParams(&landmark_reader, &landmark_errors);
      for (const std::string& key : landmark_reader.unusedKeys()) {
        if (key != "omnicam_calibration" && key != "image_topic") {
          landmark_errors.push_back("'" + key + "' is not a landmark plugin parameter");
        }
      }
      if (!landmark_errors.empty()) {
        std::string all;
        for (const auto& e : landmark_errors) all += (all.empty() ? "" : "; ") + e;
        throw std::runtime_error("landmarks: " + all);
      }
      auto features = std::make_shared<tag_amcl::FeatureMap>(
          lp.feature_map_file.empty() ? tag_amcl::BuildFeatureMap(*map, lp.feature_map)
                                      : tag_amcl::LoadFeatureMap(lp.feature_map_file));
      if (!landmark_log_path.empty() && !(landmark_log = std::fopen(landmark_log_path.c_str(), "w"))) {
        throw std::runtime_error("cannot write " + landmark_log_path);
      }
      if (!landmark_residuals_path.empty() &&
          !(landmark_residuals = std::fopen(landmark_residuals_path.c_str(), "w"))) {
        throw std::runtime_error("cannot write " + landmark_residuals_path);
      }
      landmarks = std::make_shared<LoggedLandmarks>(
          std::make_shared<tag_amcl::LandmarkReweighter>(lp.reweighter, features, "landmarks"), observe_only,
          landmark_log, landmark_residuals);
      localizer.addReweighter(landmarks);
      std::printf("landmarks: feature map %zu lines, %zu points%s\n", features->lines().size(),
                  features->points().size(), observe_only ? " (observe only)" : "");
    }

    std::unique_ptr<tag_amcl::FeatureMapRecording> recording;
    if (!record_path.empty()) {
      recording = std::make_unique<tag_amcl::FeatureMapRecording>(tag_amcl::FeatureMapRecorderParams{},
                                                                  tag_amcl::ScanPointParams{});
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
    int kidnaps = 0, recovered = 0, cleared = 0, expanded = 0;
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
          if (r.update.expanded) ++expanded;
          if (updates_csv && r.update.filter_updated) {
            const tag_amcl::ScanConsistency& c = r.update.consistency;
            std::snprintf(line, sizeof(line), "%.6f,%s,%d,%d,%d,%.4f,%.4f,%.4f,%.4f\n", r.stamp,
                          tag_amcl::ToString(localizer.state()).c_str(), c.fit, c.through, c.short_of_map,
                          c.conflict(), c.support(), last_spread.sigma_x, last_spread.sigma_y);
            *updates_csv << line;
          }
          // Lines only: a bag has no omnicamera.
          if (recording) recording->add(localizer, r.update, r.odom_pose, *r.scan, {});
          if (!csv) return;
          std::snprintf(line, sizeof(line), "%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f,%zu,%.4f\n",
                        r.stamp, r.pose_in_map.x, r.pose_in_map.y, r.pose_in_map.yaw,
                        last_spread.sigma_x, last_spread.sigma_y, last_spread.sigma_yaw,
                        localizer.particles().size(), r.update_ms);
          *csv << line;
        });
    std::printf("scans: %d (processed %d, without odometry %d)\n", summary.scans,
                summary.scans_processed, summary.scans_without_odometry);
    if (summary.scans_malformed > 0) {
      std::fprintf(stderr, "tag_amcl_offline: warning: %d malformed scans skipped (the first: %s)\n",
                   summary.scans_malformed, summary.first_malformed.c_str());
    }
    std::printf("filter updates: %d, time in filter: %.2f s\n", summary.filter_updates,
                summary.cpu_seconds_in_filter);
    std::printf("kidnaps declared: %d (recovered by hypotheses %d, cleared %d); local expansions %d\n", kidnaps,
                recovered, cleared, expanded);
    std::printf("final: %zu particles, sigma x %.3f m, y %.3f m, yaw %.2f deg\n",
                localizer.particles().size(), last_spread.sigma_x, last_spread.sigma_y,
                last_spread.sigma_yaw * 180.0 / M_PI);
    if (csv) std::printf("trajectory: %s\n", output_path.c_str());
    if (landmarks) {
      const tag_amcl::LandmarkUpdateStats& s = landmarks->core().lastUpdate();
      std::printf("landmarks: %d updates, %d reweighted, %d heading hints, %d disagreements, %d stand-downs\n",
                  s.updates, s.reweighted_updates, s.heading_hints, s.heading_disagreements, s.heading_stand_downs);
    }
    if (landmark_log) std::fclose(landmark_log);
    if (landmark_residuals) std::fclose(landmark_residuals);
    if (recording) {
      const tag_amcl::FeatureMapRecorder* recorder = &recording->recorder();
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
