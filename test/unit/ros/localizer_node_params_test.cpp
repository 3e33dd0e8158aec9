// Tests include/tag_amcl/ros/localizer_node_params.h through the YAML reader,
// including every shipped parameter file.
#include "tag_amcl/ros/localizer_node_params.h"

#include <yaml-cpp/yaml.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tag_amcl/ros/tag_localizer_node_params.h"
#include "testing/shared_data.h"
#include "testing/temp_dir.h"

namespace tag_amcl {
namespace {

using testing::TempDir;

std::string Join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : " | ") + s;
  return out;
}

bool HasErrorNaming(const std::vector<std::string>& errors, const std::string& name) {
  return std::any_of(errors.begin(), errors.end(),
                     [&](const std::string& e) { return e.find(name) != std::string::npos; });
}

struct Loaded {
  LocalizerNodeParams params;
  std::vector<std::string> errors;
  std::vector<std::string> unused;
};

Loaded Load(const std::string& path) {
  YamlParamReader reader(path);
  Loaded out;
  out.params = LoadLocalizerNodeParams(&reader, &out.errors);
  out.unused = reader.unusedKeys();
  return out;
}

class LocalizerNodeParamsTest : public ::testing::Test {
 protected:
  Loaded load(const std::string& yaml) { return Load(dir_.writeText("p.yaml", yaml)); }
  TempDir dir_;
};

TEST_F(LocalizerNodeParamsTest, EmptyFileGivesValidDefaults) {
  const Loaded l = load("");
  EXPECT_TRUE(l.errors.empty()) << Join(l.errors);
  EXPECT_FALSE(l.params.has_initial_pose);
  EXPECT_EQ(l.params.global_frame_id, "map");
  EXPECT_EQ(l.params.localizer.filter.max_particles, ParticleFilterParams().max_particles);
}

TEST_F(LocalizerNodeParamsTest, AmclNamesAreMapped) {
  const Loaded l = load(
      "min_particles: 200\nmax_particles: 3000\nkld_err: 0.02\nkld_z: 0.9\nupdate_min_d: 0.3\n"
      "update_min_a: 0.4\nresample_interval: 3\nodom_model_type: omni-corrected\nodom_alpha1: 0.1\n"
      "odom_alpha5: 0.3\nlaser_model_type: beam\nlaser_max_beams: 45\nlaser_min_range: 0.2\n"
      "laser_max_range: 12.0\nlaser_z_hit: 0.8\nlaser_sigma_hit: 0.15\nlaser_likelihood_max_dist: 3.0\n"
      "recovery_alpha_slow: 0.001\nrecovery_alpha_fast: 0.1\nselective_resampling: true\n"
      "do_beamskip: true\nbeam_skip_threshold: 0.4\nrandom_seed: 7\nglobal_frame_id: world\n"
      "base_frame_id: base_footprint\ntransform_tolerance: 0.3\ntf_broadcast: false\nmap_file: m.yaml\n"
      "initial_pose_x: 1.5\ninitial_pose_y: -2.0\ninitial_pose_a: 0.7\ninitial_cov_xx: 0.1\n"
      "initial_cov_aa: 0.05\nlaser_angle_increment_override: 0.0061\nodom_time_offset: -0.08\n");
  ASSERT_TRUE(l.errors.empty()) << Join(l.errors);
  EXPECT_TRUE(l.unused.empty()) << Join(l.unused);
  const LocalizerParams& p = l.params.localizer;
  EXPECT_EQ(p.filter.min_particles, 200);
  EXPECT_EQ(p.filter.max_particles, 3000);
  EXPECT_DOUBLE_EQ(p.filter.kld_err, 0.02);
  EXPECT_DOUBLE_EQ(p.filter.kld_z, 0.9);
  EXPECT_DOUBLE_EQ(p.update_min_d, 0.3);
  EXPECT_DOUBLE_EQ(p.update_min_a, 0.4);
  EXPECT_EQ(p.resample_interval, 3);
  EXPECT_EQ(p.motion.type, MotionModelType::kOmniCorrected);
  EXPECT_DOUBLE_EQ(p.motion.alpha1, 0.1);
  EXPECT_DOUBLE_EQ(p.motion.alpha5, 0.3);
  EXPECT_EQ(p.laser.type, LaserModelType::kBeam);
  EXPECT_EQ(p.laser.beams.max_beams, 45);
  EXPECT_DOUBLE_EQ(p.laser.beams.min_range, 0.2);
  EXPECT_DOUBLE_EQ(p.laser.beams.max_range, 12.0);
  EXPECT_DOUBLE_EQ(p.laser.z_hit, 0.8);
  EXPECT_DOUBLE_EQ(p.laser.sigma_hit, 0.15);
  EXPECT_DOUBLE_EQ(p.laser.likelihood_max_dist, 3.0);
  EXPECT_DOUBLE_EQ(p.filter.recovery_alpha_fast, 0.1);
  EXPECT_TRUE(p.filter.selective_resampling);
  EXPECT_TRUE(p.laser.do_beamskip);
  EXPECT_DOUBLE_EQ(p.laser.beam_skip_threshold, 0.4);
  EXPECT_EQ(p.random_seed, 7u);
  EXPECT_EQ(l.params.global_frame_id, "world");
  EXPECT_EQ(l.params.odom_frame_id, "odom");
  EXPECT_EQ(l.params.base_frame_id, "base_footprint");
  EXPECT_DOUBLE_EQ(l.params.transform_tolerance, 0.3);
  EXPECT_FALSE(l.params.tf_broadcast);
  EXPECT_EQ(l.params.map_file, "m.yaml");
  EXPECT_TRUE(l.params.has_initial_pose);
  EXPECT_DOUBLE_EQ(l.params.initial_pose.x, 1.5);
  EXPECT_DOUBLE_EQ(l.params.initial_pose.yaw, 0.7);
  EXPECT_DOUBLE_EQ(l.params.initial_covariance(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(l.params.initial_covariance(1, 1), 0.25);  // default
  EXPECT_DOUBLE_EQ(l.params.initial_covariance(2, 2), 0.05);
  EXPECT_DOUBLE_EQ(l.params.laser_angle_increment_override, 0.0061);
  EXPECT_DOUBLE_EQ(l.params.odom_time_offset, -0.08);
}

TEST_F(LocalizerNodeParamsTest, AnyInitialPoseKeyMeansAnInitialPose) {
  EXPECT_TRUE(load("initial_pose_a: 0.5\n").params.has_initial_pose);
  EXPECT_FALSE(load("initial_cov_xx: 0.5\n").params.has_initial_pose);
}

TEST_F(LocalizerNodeParamsTest, AmclMapAndSavePoseDefaults) {
  const Loaded l = load("");
  EXPECT_TRUE(l.params.use_map_topic);  // amcl's default is false (static_map); see the header
  EXPECT_FALSE(l.params.first_map_only);
  EXPECT_DOUBLE_EQ(l.params.save_pose_rate, 0.5);  // amcl
  EXPECT_FALSE(load("use_map_topic: false\n").params.use_map_topic);
  EXPECT_DOUBLE_EQ(load("save_pose_rate: -1\n").params.save_pose_rate, -1.0);
}

TEST_F(LocalizerNodeParamsTest, BadValuesAreNamed) {
  struct Case {
    const char* yaml;
    const char* needle;
  };
  const Case cases[] = {
      {"min_particles: 800\nmax_particles: 500\n", "min_particles (800) must be <= max_particles (500)"},
      {"odom_model_type: tank\n", "odom_model_type 'tank'"},
      {"laser_model_type: sonar\n", "laser_model_type 'sonar'"},
      {"max_particles: many\n", "'max_particles'"},
      {"update_min_d: -1\n", "update_min_d"},
      {"random_seed: -3\n", "random_seed (-3)"},
      {"odom_frame_id: base_link\n", "must differ"},
      {"global_frame_id: ''\n", "frame ids must not be empty"},
      {"transform_tolerance: -0.1\n", "transform_tolerance"},
      {"initial_cov_yy: -1\n", "initial_cov"},
      {"initial_pose_x: .nan\n", "initial_pose"},
      {"laser_angle_increment_override: -0.01\n", "laser_angle_increment_override"},
      {"laser_sigma_hit: 0\n", "laser_sigma_hit"},
      {"odom_alpha4: -0.5\n", "odom_alpha4"},
      {"odom_time_offset: 1.5\n", "odom_time_offset"},
      {"save_pose_rate: .nan\n", "save_pose_rate"},
  };
  for (const Case& c : cases) {
    const Loaded l = load(c.yaml);
    EXPECT_TRUE(HasErrorNaming(l.errors, c.needle)) << c.yaml << " -> " << Join(l.errors);
  }
}

TEST_F(LocalizerNodeParamsTest, TyposShowUpAsUnusedKeys) {
  const Loaded l = load("laser_max_beam: 30\nodom_alpha_1: 0.1\nmin_particles: 100\n");
  EXPECT_TRUE(l.errors.empty());
  ASSERT_EQ(l.unused.size(), 2u);
  EXPECT_EQ(l.unused[0], "laser_max_beam");
  EXPECT_EQ(l.unused[1], "odom_alpha_1");
}

// --- Shipped parameter files -------------------------------------------------

// Every config/*.yaml is one node's parameter file; new files must be
// classified here, so none goes untested.
enum class ConfigKind { kLocalizer, kTagLocalizer, kSensorMounts };

std::vector<std::pair<std::string, ConfigKind>> ShippedConfigs(std::vector<std::string>* unclassified) {
  static const std::vector<std::pair<std::string, ConfigKind>> kKinds = {
      {"robotino.yaml", ConfigKind::kLocalizer},
      {"landmarks.yaml", ConfigKind::kLocalizer},  // loaded after robotino.yaml: plugins only
      {"landmarks_slam.yaml", ConfigKind::kLocalizer},  // the same for SLAM maps
      {"tag_localizer.yaml", ConfigKind::kTagLocalizer},
      {"robotino_mounts.yaml", ConfigKind::kSensorMounts},  // tag_amcl_sensor_mounts checks it
  };
  std::vector<std::pair<std::string, ConfigKind>> files;
  const std::filesystem::path dir = std::filesystem::path(TAG_AMCL_SOURCE_DIR) / "config";
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string ext = entry.path().extension().string();
    if (!entry.is_regular_file() || (ext != ".yaml" && ext != ".yml")) continue;
    const std::string name = entry.path().filename().string();
    const auto kind = std::find_if(kKinds.begin(), kKinds.end(), [&](const auto& k) { return k.first == name; });
    if (kind == kKinds.end()) unclassified->push_back(name);
    else files.emplace_back(entry.path().string(), kind->second);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The node's measurement plugins read ~measurement_plugins and their own
// ~<name>/... (ros/measurement_plugin_list.h), not the parameter loader.
std::vector<std::string> WithoutPluginKeys(const std::string& path, std::vector<std::string> unused) {
  const YAML::Node root = YAML::LoadFile(path);
  std::vector<std::string> owned = {"measurement_plugins"};
  for (const auto& plugin : root["measurement_plugins"]) owned.push_back(plugin["name"].as<std::string>());
  unused.erase(std::remove_if(unused.begin(), unused.end(),
                              [&](const std::string& k) {
                                return std::find(owned.begin(), owned.end(), k) != owned.end();
                              }),
               unused.end());
  return unused;
}

TEST(ShippedParameterFiles, EveryConfigYamlLoadsWithoutErrors) {
  std::vector<std::string> unclassified;
  const auto files = ShippedConfigs(&unclassified);
  EXPECT_TRUE(unclassified.empty()) << "config files of no known node (classify them in ShippedConfigs): "
                                    << Join(unclassified);
  if (files.empty()) GTEST_SKIP() << "no config/*.yaml in " << TAG_AMCL_SOURCE_DIR << " yet";
  for (const auto& [file, kind] : files) {
    SCOPED_TRACE(file);
    if (kind == ConfigKind::kLocalizer) {
      Loaded l;
      ASSERT_NO_THROW(l = Load(file));
      EXPECT_TRUE(l.errors.empty()) << Join(l.errors);
      const std::vector<std::string> unused = WithoutPluginKeys(file, l.unused);
      EXPECT_TRUE(unused.empty()) << "keys nothing reads (typos?): " << Join(unused);
    } else if (kind == ConfigKind::kTagLocalizer) {
      YamlParamReader reader(file);
      reader.set("tag_map", std::string(TAG_AMCL_SOURCE_DIR) + "/config/tags/factory.yaml");
      std::vector<std::string> errors;
      LoadTagLocalizerNodeParams(&reader, &errors);
      EXPECT_TRUE(errors.empty()) << Join(errors);
      EXPECT_TRUE(reader.unusedKeys().empty()) << "keys nothing reads (typos?): " << Join(reader.unusedKeys());
    }
  }
}

TEST(ShippedParameterFiles, Benchmark2dParamsDiff) {
  const std::string file = testing::SharedDataFile("benchmark2d/params_diff.yaml");
  TAG_AMCL_SKIP_IF_MISSING(file);
  const Loaded l = Load(file);
  EXPECT_TRUE(l.errors.empty()) << Join(l.errors);
  EXPECT_TRUE(l.unused.empty()) << Join(l.unused);
  const LocalizerParams& p = l.params.localizer;
  EXPECT_EQ(p.motion.type, MotionModelType::kDiffCorrected);
  EXPECT_DOUBLE_EQ(p.motion.alpha1, 0.05);
  EXPECT_EQ(p.filter.min_particles, 500);
  EXPECT_EQ(p.filter.max_particles, 2000);
  EXPECT_EQ(p.resample_interval, 1);
  EXPECT_EQ(p.laser.type, LaserModelType::kLikelihoodField);
  EXPECT_EQ(p.laser.beams.max_beams, 60);
  EXPECT_DOUBLE_EQ(p.laser.sigma_hit, 0.1);
  EXPECT_DOUBLE_EQ(p.laser.beams.max_range, 30.0);
  EXPECT_DOUBLE_EQ(l.params.initial_covariance(2, 2), 0.01);
  EXPECT_FALSE(l.params.has_initial_pose);
  EXPECT_DOUBLE_EQ(l.params.gui_publish_rate, 1.0);
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
