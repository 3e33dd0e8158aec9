#include "tag_amcl/ros/landmark_plugin_params.h"

#include <filesystem>

#include "tag_amcl/common/format_number.h"

namespace tag_amcl {
namespace {

std::string Resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

LandmarkPluginParams LoadLandmarkPluginParams(ParamReader* reader, std::vector<std::string>* errors,
                                              const std::string& base_dir) {
  LandmarkPluginParams p;
  LandmarkReweighterParams& reweighter = p.reweighter;
  reader->get("use_omnicam", &reweighter.use_omnicam);
  reader->get("max_frame_age", &reweighter.max_frame_age);
  reader->get("heading_correction", &reweighter.heading_correction);
  reader->get("heading_sigma", &reweighter.heading_sigma);
  reader->get("heading_max_sigma_xy", &reweighter.heading_max_sigma_xy);
  reader->get("heading_max_sigma_yaw", &reweighter.heading_max_sigma_yaw);
  reader->get("heading_gate", &reweighter.heading_gate);
  reader->get("heading_max_second_peak", &reweighter.heading_max_second_peak);
  reader->get("heading_min_map_clarity", &reweighter.heading_min_map_clarity);
  reader->get("heading_mix", &reweighter.heading_mix);
  reader->get("heading_stand_down_after", &reweighter.heading_stand_down_after);
  reader->get("heading_stand_down_updates", &reweighter.heading_stand_down_updates);
  // Features from the scan.
  reader->get("max_range", &reweighter.extractor.scan.max_range);
  // Weighting (eq. 3).
  LandmarkWeightingParams& weighting = reweighter.weighting;
  reader->get("sigma_alpha", &weighting.sigma_alpha);
  reader->get("sigma_c", &weighting.sigma_c);
  reader->get("sigma_point", &weighting.sigma_point);
  reader->get("gate_chi2", &weighting.gate_chi2);
  reader->get("line_weight", &weighting.line_weight);
  reader->get("point_weight", &weighting.point_weight);
  reader->get("degenerate_ratio", &weighting.degenerate_ratio);
  reader->get("degenerate_line_weight", &weighting.degenerate_line_weight);
  reader->get("min_line_length", &weighting.min_line_length);
  reader->get("max_lines", &weighting.max_lines);
  reader->get("max_points", &weighting.max_points);
  // Main directions.
  MainDirectionParams& main_direction = reweighter.main_direction;
  reader->get("main_direction_period", &main_direction.period);
  reader->get("main_direction_max_offset", &main_direction.max_offset);
  reader->get("main_direction_min_confidence", &main_direction.min_confidence);
  reader->get("main_direction_min_scan_length", &main_direction.min_scan_length);
  reader->get("main_direction_map_radius", &main_direction.map_radius);
  // Feature map.
  reader->get("feature_map_file", &p.feature_map_file);
  reader->get("save_feature_map", &p.save_feature_map);
  reader->get("cell_size", &p.feature_map.cell_size);
  reader->get("face_offset", &p.feature_map.face_offset);
  // Omnicamera.
  reader->get("omnicam_calibration", &p.omnicam_calibration);
  reader->get("image_topic", &p.image_topic);
  double mx = 0.0, my = 0.0, myaw = 0.0;
  const bool has_x = reader->get("omnicam_mount_x", &mx), has_y = reader->get("omnicam_mount_y", &my),
             has_yaw = reader->get("omnicam_mount_yaw", &myaw);
  if (has_x || has_y || has_yaw) {
    p.has_omnicam_mount = true;
    p.omnicam_mount = Pose2(mx, my, myaw);
  }
  reader->get("tf_timeout", &p.tf_timeout);
  for (const std::string& e : reader->errors()) errors->push_back(e);

  p.feature_map_file = Resolve(p.feature_map_file, base_dir);
  p.save_feature_map = Resolve(p.save_feature_map, base_dir);
  p.omnicam_calibration = Resolve(p.omnicam_calibration, base_dir);

  // The components' messages under the keys used here.
  for (const std::string& e : ValidateLandmarkWeightingParams(weighting, "")) errors->push_back(e);
  for (const std::string& e : ValidateMainDirectionParams(main_direction, "main_direction_")) errors->push_back(e);
  for (const std::string& e : ValidateLandmarkReweighterParams(reweighter)) {
    bool component = false;
    for (const char* prefix : {"lines.", "edges.", "points.", "weighting.", "main_direction."}) {
      if (e.rfind(prefix, 0) == 0) component = true;
    }
    if (!component) errors->push_back(e);
  }
  for (const std::string& e : ValidateFeatureMapBuildParams(p.feature_map, "")) errors->push_back(e);
  if (reweighter.use_omnicam && p.omnicam_calibration.empty()) {
    errors->push_back("omnicam_calibration is required with use_omnicam true (or set use_omnicam false: lines only)");
  }
  if (reweighter.use_omnicam && p.image_topic.empty()) errors->push_back("image_topic must not be empty");
  if (!(p.tf_timeout >= 0.0)) errors->push_back("tf_timeout (" + FormatNumber(p.tf_timeout) + ") must be >= 0");
  if (p.has_omnicam_mount && !p.omnicam_mount.isFinite()) errors->push_back("omnicam_mount_* must be finite");
  return p;
}

std::string LandmarkPluginName(const YAML::Node& measurement_plugins) {
  std::string name;
  for (const YAML::Node& entry : measurement_plugins) {
    if (entry["type"] && entry["type"].as<std::string>() == "tag_amcl/LandmarkMeasurementModel") {
      name = entry["name"].as<std::string>();
    }
  }
  return name;
}

}  // namespace tag_amcl
