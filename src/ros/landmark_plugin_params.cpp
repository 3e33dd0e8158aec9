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

LandmarkPluginParams LoadLandmarkPluginParams(ParamReader* r, std::vector<std::string>* errors,
                                              const std::string& base_dir) {
  LandmarkPluginParams p;
  LandmarkReweighterParams& lr = p.reweighter;
  r->get("use_omnicam", &lr.use_omnicam);
  r->get("max_frame_age", &lr.max_frame_age);
  r->get("heading_correction", &lr.heading_correction);
  r->get("heading_sigma", &lr.heading_sigma);
  r->get("heading_max_sigma_xy", &lr.heading_max_sigma_xy);
  r->get("heading_max_sigma_yaw", &lr.heading_max_sigma_yaw);
  r->get("heading_gate", &lr.heading_gate);
  r->get("heading_max_second_peak", &lr.heading_max_second_peak);
  r->get("heading_min_map_clarity", &lr.heading_min_map_clarity);
  r->get("heading_mix", &lr.heading_mix);
  r->get("heading_stand_down_after", &lr.heading_stand_down_after);
  r->get("heading_stand_down_updates", &lr.heading_stand_down_updates);
  // Features from the scan.
  r->get("max_range", &lr.extractor.scan.max_range);
  // Weighting (eq. 3).
  LandmarkWeightingParams& w = lr.weighting;
  r->get("sigma_alpha", &w.sigma_alpha);
  r->get("sigma_c", &w.sigma_c);
  r->get("sigma_point", &w.sigma_point);
  r->get("gate_chi2", &w.gate_chi2);
  r->get("line_weight", &w.line_weight);
  r->get("point_weight", &w.point_weight);
  r->get("degenerate_ratio", &w.degenerate_ratio);
  r->get("degenerate_line_weight", &w.degenerate_line_weight);
  r->get("min_line_length", &w.min_line_length);
  r->get("max_lines", &w.max_lines);
  r->get("max_points", &w.max_points);
  // Main directions.
  MainDirectionParams& m = lr.main_direction;
  r->get("main_direction_period", &m.period);
  r->get("main_direction_max_offset", &m.max_offset);
  r->get("main_direction_min_confidence", &m.min_confidence);
  r->get("main_direction_min_scan_length", &m.min_scan_length);
  r->get("main_direction_map_radius", &m.map_radius);
  // Feature map.
  r->get("feature_map_file", &p.feature_map_file);
  r->get("save_feature_map", &p.save_feature_map);
  r->get("cell_size", &p.feature_map.cell_size);
  r->get("face_offset", &p.feature_map.face_offset);
  // Omnicamera.
  r->get("omnicam_calibration", &p.omnicam_calibration);
  r->get("image_topic", &p.image_topic);
  double mx = 0.0, my = 0.0, myaw = 0.0;
  const bool has_x = r->get("omnicam_mount_x", &mx), has_y = r->get("omnicam_mount_y", &my),
             has_yaw = r->get("omnicam_mount_yaw", &myaw);
  if (has_x || has_y || has_yaw) {
    p.has_omnicam_mount = true;
    p.omnicam_mount = Pose2(mx, my, myaw);
  }
  r->get("tf_timeout", &p.tf_timeout);
  for (const std::string& e : r->errors()) errors->push_back(e);

  p.feature_map_file = Resolve(p.feature_map_file, base_dir);
  p.save_feature_map = Resolve(p.save_feature_map, base_dir);
  p.omnicam_calibration = Resolve(p.omnicam_calibration, base_dir);

  // The components' messages under the keys used here.
  for (const std::string& e : ValidateLandmarkWeightingParams(w, "")) errors->push_back(e);
  for (const std::string& e : ValidateMainDirectionParams(m, "main_direction_")) errors->push_back(e);
  for (const std::string& e : ValidateLandmarkReweighterParams(lr)) {
    bool component = false;
    for (const char* prefix : {"lines.", "edges.", "points.", "weighting.", "main_direction."}) {
      if (e.rfind(prefix, 0) == 0) component = true;
    }
    if (!component) errors->push_back(e);
  }
  for (const std::string& e : ValidateFeatureMapBuildParams(p.feature_map, "")) errors->push_back(e);
  if (lr.use_omnicam && p.omnicam_calibration.empty()) {
    errors->push_back("omnicam_calibration is required with use_omnicam true (or set use_omnicam false: lines only)");
  }
  if (lr.use_omnicam && p.image_topic.empty()) errors->push_back("image_topic must not be empty");
  if (!(p.tf_timeout >= 0.0)) errors->push_back("tf_timeout (" + FormatNumber(p.tf_timeout) + ") must be >= 0");
  if (p.has_omnicam_mount && !p.omnicam_mount.isFinite()) errors->push_back("omnicam_mount_* must be finite");
  return p;
}

}  // namespace tag_amcl
