// Tests include/tag_amcl/ros/config_values.h and cfg/TagAmcl.cfg against the
// loader: the live parameters' defaults are the node's, and the shipped
// parameter files are inside their ranges.
#include "tag_amcl/ros/config_values.h"

#include <tag_amcl/TagAmclConfig.h>

#include <gtest/gtest.h>

#include <string>

#include "tag_amcl/ros/localizer_node_params.h"

namespace tag_amcl {
namespace {

dynamic_reconfigure::Config DefaultMessage() {
  dynamic_reconfigure::Config message;
  TagAmclConfig::__getDefault__().__toMessage__(message);
  return message;
}

TEST(TagAmclConfig, DefaultsAreTheLoaders) {
  ValueParamReader nothing({}, "nothing");
  std::vector<std::string> errors;
  LoadLocalizerNodeParams(&nothing, &errors);
  ASSERT_TRUE(errors.empty());
  const ParamValues& loader = nothing.values();
  const ParamValues cfg = ConfigMessageValues(DefaultMessage());
  ASSERT_GT(cfg.size(), 50u);
  for (const auto& entry : cfg) {
    if (entry.first == "restore_defaults") continue;  // a button, not a parameter
    const auto it = loader.find(entry.first);
    ASSERT_NE(it, loader.end()) << entry.first << " is in cfg/TagAmcl.cfg but the node does not read it";
    ParamValues one{{entry.first, it->second}};
    EXPECT_TRUE(ChangedValues(one, ParamValues{{entry.first, entry.second}}).empty())
        << entry.first << ": cfg default " << ToText(entry.second) << ", the node's " << ToText(it->second);
  }
}

TEST(TagAmclConfig, TheShippedParametersAreInsideTheRanges) {
  YamlParamReader reader(std::string(TAG_AMCL_SOURCE_DIR) + "/config/robotino.yaml");
  std::vector<std::string> errors;
  LoadLocalizerNodeParams(&reader, &errors);
  ASSERT_TRUE(errors.empty());
  dynamic_reconfigure::Config message = ConfigMessageFrom(reader.values(), DefaultMessage());
  TagAmclConfig config;
  ASSERT_TRUE(config.__fromMessage__(message));
  TagAmclConfig clamped = config;
  clamped.__clamp__();
  dynamic_reconfigure::Config clamped_message;
  clamped.__toMessage__(clamped_message);
  const std::vector<std::string> changed =
      ChangedValues(ConfigMessageValues(message), ConfigMessageValues(clamped_message));
  EXPECT_TRUE(changed.empty()) << changed.front();
}

TEST(ConfigValues, OverlayReplacesOnlyTheMessagesParameters) {
  ParamValues values{{"laser_max_beams", 60}, {"map_file", std::string("m.yaml")}, {"kld_err", 0.01}};
  dynamic_reconfigure::Config message;
  dynamic_reconfigure::IntParameter beams;
  beams.name = "laser_max_beams";
  beams.value = 30;
  message.ints.push_back(beams);
  const ParamValues next = Overlay(values, message);
  EXPECT_EQ(std::get<int>(next.at("laser_max_beams")), 30);
  EXPECT_EQ(std::get<std::string>(next.at("map_file")), "m.yaml");
  const std::vector<std::string> changes = ChangedValues(values, next);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0], "laser_max_beams: 60 -> 30");
}

TEST(ConfigValues, AnIntegerAndTheSameDoubleAreNoChange) {
  EXPECT_TRUE(ChangedValues({{"transform_tolerance", 1}}, {{"transform_tolerance", 1.0}}).empty());
  EXPECT_FALSE(ChangedValues({{"transform_tolerance", 1}}, {{"transform_tolerance", 1.5}}).empty());
  EXPECT_FALSE(ChangedValues({}, {{"tf_broadcast", true}}).empty());
}

TEST(ConfigValues, TheLoaderRefusesThroughAValueReader) {
  ValueParamReader reader({{"min_particles", 900}, {"max_particles", 400}}, "dynamic_reconfigure");
  std::vector<std::string> errors;
  LoadLocalizerNodeParams(&reader, &errors);
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors.front().find("min_particles"), std::string::npos) << errors.front();
}

}  // namespace
}  // namespace tag_amcl

#include "testing/gtest_main.h"
