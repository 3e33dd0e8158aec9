#include "tag_amcl/ros/tag_localizer_node_params.h"

#include <cmath>

namespace tag_amcl {

TagLocalizerNodeParams LoadTagLocalizerNodeParams(ParamReader* r, std::vector<std::string>* errors) {
  TagLocalizerNodeParams p;
  r->get("tag_map", &p.tag_map);
  r->get("global_frame_id", &p.global_frame_id);
  r->get("base_frame_id", &p.base_frame_id);
  r->get("image_transport", &p.image_transport);
  r->get("tf_timeout", &p.tf_timeout);
  r->get("publish_markers", &p.publish_markers);
  r->get("tracking_detection_rate", &p.tracking_detection_rate);

  AprilTagDetectorParams& d = p.localizer.detector;
  r->get("quad_decimate", &d.quad_decimate);
  r->get("quad_sigma", &d.quad_sigma);
  r->get("nthreads", &d.nthreads);
  r->get("refine_edges", &d.refine_edges);
  r->get("decode_sharpening", &d.decode_sharpening);
  r->get("max_hamming", &d.max_hamming);
  r->get("min_decision_margin", &d.min_decision_margin);
  r->get("refine_corners", &d.refine_corners);
  r->get("refine_min_edge_px", &d.corner_refinement.min_edge_px);
  r->get("refine_min_correlation", &d.corner_refinement.min_correlation);
  r->get("refine_max_corner_shift", &d.corner_refinement.max_corner_shift_px);

  TagSolverParams& s = p.localizer.solver;
  r->get("max_range", &s.max_range);
  r->get("min_baseline", &s.min_baseline);
  r->get("baseline_tolerance", &s.baseline_tolerance);
  r->get("inlier_distance", &s.inlier_distance);
  r->get("ransac_max_iterations", &s.ransac_max_iterations);
  r->get("normal_yaw_sigma", &s.normal_yaw_sigma);
  r->get("position_sigma_base", &s.position_sigma_base);
  r->get("position_sigma_per_m", &s.position_sigma_per_m);
  r->get("position_sigma_per_m2", &s.position_sigma_per_m2);
  r->get("position_sigma_incidence_gain", &s.position_sigma_incidence_gain);
  r->get("max_reprojection_error", &p.localizer.max_reprojection_error);

  for (const auto& e : r->errors()) errors->push_back(e);
  if (p.tag_map.empty()) errors->push_back("~tag_map (the tag map YAML file) is required");
  if (p.image_transport != "raw" && p.image_transport != "compressed") {
    errors->push_back("image_transport '" + p.image_transport + "' is not one of raw, compressed");
  }
  if (!(p.tf_timeout >= 0.0)) errors->push_back("tf_timeout must be >= 0 s");
  if (!std::isfinite(p.tracking_detection_rate)) {
    errors->push_back("tracking_detection_rate must be finite (Hz; <= 0: every frame)");
  }
  if (p.global_frame_id.empty() || p.base_frame_id.empty()) {
    errors->push_back("global_frame_id and base_frame_id must not be empty");
  }
  for (const auto& e : ValidateTagFrameLocalizerParams(p.localizer)) errors->push_back(e);
  return p;
}

}  // namespace tag_amcl
