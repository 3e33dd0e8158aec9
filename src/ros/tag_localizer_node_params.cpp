#include "tag_amcl/ros/tag_localizer_node_params.h"

#include <cmath>

namespace tag_amcl {

TagLocalizerNodeParams LoadTagLocalizerNodeParams(ParamReader* reader, std::vector<std::string>* errors) {
  TagLocalizerNodeParams p;
  reader->get("tag_map", &p.tag_map);
  reader->get("global_frame_id", &p.global_frame_id);
  reader->get("base_frame_id", &p.base_frame_id);
  reader->get("image_transport", &p.image_transport);
  reader->get("tf_timeout", &p.tf_timeout);
  reader->get("publish_markers", &p.publish_markers);
  reader->get("tracking_detection_rate", &p.tracking_detection_rate);

  AprilTagDetectorParams& detector = p.localizer.detector;
  reader->get("quad_decimate", &detector.quad_decimate);
  reader->get("quad_sigma", &detector.quad_sigma);
  reader->get("nthreads", &detector.nthreads);
  reader->get("refine_edges", &detector.refine_edges);
  reader->get("decode_sharpening", &detector.decode_sharpening);
  reader->get("max_hamming", &detector.max_hamming);
  reader->get("min_decision_margin", &detector.min_decision_margin);
  reader->get("refine_corners", &detector.refine_corners);
  reader->get("refine_min_edge_px", &detector.corner_refinement.min_edge_px);
  reader->get("refine_min_correlation", &detector.corner_refinement.min_correlation);
  reader->get("refine_max_corner_shift", &detector.corner_refinement.max_corner_shift_px);

  TagSolverParams& solver = p.localizer.solver;
  reader->get("max_range", &solver.max_range);
  reader->get("min_baseline", &solver.min_baseline);
  reader->get("baseline_tolerance", &solver.baseline_tolerance);
  reader->get("inlier_distance", &solver.inlier_distance);
  reader->get("ransac_max_iterations", &solver.ransac_max_iterations);
  reader->get("normal_yaw_sigma", &solver.normal_yaw_sigma);
  reader->get("position_sigma_base", &solver.position_sigma_base);
  reader->get("position_sigma_per_m", &solver.position_sigma_per_m);
  reader->get("position_sigma_per_m2", &solver.position_sigma_per_m2);
  reader->get("position_sigma_incidence_gain", &solver.position_sigma_incidence_gain);
  reader->get("max_reprojection_error", &p.localizer.max_reprojection_error);

  for (const auto& e : reader->errors()) errors->push_back(e);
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
