#pragma once
// Parameters of the landmark measurement plugin (tag_amcl/LandmarkMeasurementModel,
// ~<name>/... of tag_amcl_node) and of `tag_amcl_sim_run --landmarks`, mapped
// in this one place: the same keys mean the same in both. Angles in radians.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "tag_amcl/common/pose2.h"
#include "tag_amcl/features/feature_map_builder.h"
#include "tag_amcl/features/landmark_reweighter.h"
#include "tag_amcl/ros/param_reader.h"

namespace tag_amcl {

struct LandmarkPluginParams {
  LandmarkReweighterParams reweighter;
  FeatureMapBuildParams feature_map;  // cell_size, face_offset
  std::string feature_map_file;       // load this feature map instead of building one from the map
  std::string save_feature_map;       // write the feature map used here (inspection, editing)
  std::string omnicam_calibration;    // YAML (config/cameras/omnicam.yaml); required with use_omnicam
  std::string image_topic = "omnicam/image_raw";  // in the node's namespace
  // The mirror's focus in base_link; absent: from tf (base_frame <- the images' frame_id).
  bool has_omnicam_mount = false;
  Pose2 omnicam_mount;
  double tf_timeout = 0.1;  // s, waiting for the odometry at a frame's stamp
};

// Reads every key (defaults for the absent ones); appends one message per
// bad value (type, range: the core's validation) to *errors. Relative file
// paths are resolved against base_dir when it is not empty.
LandmarkPluginParams LoadLandmarkPluginParams(ParamReader* reader, std::vector<std::string>* errors,
                                              const std::string& base_dir = "");

// The name under which `measurement_plugins` (of a tag_amcl_node parameter
// file: a list of {name, type}) holds a tag_amcl/LandmarkMeasurementModel
// (the last one), or "" when it holds none.
std::string LandmarkPluginName(const YAML::Node& measurement_plugins);

}  // namespace tag_amcl
