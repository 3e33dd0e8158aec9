#include "tag_amcl/ros/localizer_node_params.h"

#include <cmath>

namespace tag_amcl {

LocalizerNodeParams LoadLocalizerNodeParams(ParamReader* r, std::vector<std::string>* errors) {
  LocalizerNodeParams p;
  LocalizerParams& l = p.localizer;

  // Particle filter (amcl names).
  r->get("min_particles", &l.filter.min_particles);
  r->get("max_particles", &l.filter.max_particles);
  r->get("kld_err", &l.filter.kld_err);
  r->get("kld_z", &l.filter.kld_z);
  r->get("recovery_alpha_slow", &l.filter.recovery_alpha_slow);
  r->get("recovery_alpha_fast", &l.filter.recovery_alpha_fast);
  r->get("selective_resampling", &l.filter.selective_resampling);
  r->get("selective_resampling_ratio", &l.filter.selective_resampling_ratio);  // ours
  r->get("update_min_d", &l.update_min_d);
  r->get("update_min_a", &l.update_min_a);
  r->get("resample_interval", &l.resample_interval);

  // Motion model.
  std::string odom_model = ToString(l.motion.type);
  if (r->get("odom_model_type", &odom_model) && !ParseMotionModelType(odom_model, &l.motion.type)) {
    errors->push_back("odom_model_type '" + odom_model +
                      "' is not one of diff, omni, diff-corrected, omni-corrected");
  }
  r->get("odom_alpha1", &l.motion.alpha1);
  r->get("odom_alpha2", &l.motion.alpha2);
  r->get("odom_alpha3", &l.motion.alpha3);
  r->get("odom_alpha4", &l.motion.alpha4);
  r->get("odom_alpha5", &l.motion.alpha5);

  // Laser model.
  std::string laser_model = ToString(l.laser.type);
  if (r->get("laser_model_type", &laser_model) && !ParseLaserModelType(laser_model, &l.laser.type)) {
    errors->push_back("laser_model_type '" + laser_model +
                      "' is not one of likelihood_field, likelihood_field_prob, beam");
  }
  r->get("laser_max_beams", &l.laser.beams.max_beams);
  r->get("laser_min_range", &l.laser.beams.min_range);
  r->get("laser_max_range", &l.laser.beams.max_range);
  r->get("laser_z_hit", &l.laser.z_hit);
  r->get("laser_z_short", &l.laser.z_short);
  r->get("laser_z_max", &l.laser.z_max);
  r->get("laser_z_rand", &l.laser.z_rand);
  r->get("laser_sigma_hit", &l.laser.sigma_hit);
  r->get("laser_lambda_short", &l.laser.lambda_short);
  r->get("laser_likelihood_max_dist", &l.laser.likelihood_max_dist);
  r->get("do_beamskip", &l.laser.do_beamskip);
  r->get("beam_skip_distance", &l.laser.beam_skip_distance);
  r->get("beam_skip_threshold", &l.laser.beam_skip_threshold);
  r->get("beam_skip_error_threshold", &l.laser.beam_skip_error_threshold);
  r->get("laser_angle_increment_override", &p.laser_angle_increment_override);
  r->get("odom_time_offset", &p.odom_time_offset);
  r->get("scan_tf_timeout", &p.scan_tf_timeout);

  // Ours.
  int seed = 0;
  if (r->get("random_seed", &seed)) {
    if (seed < 0) errors->push_back("random_seed (" + std::to_string(seed) + ") must be >= 0");
    l.random_seed = static_cast<uint64_t>(std::max(seed, 0));
  }
  r->get("converged_sigma_xy", &l.converged_sigma_xy);
  r->get("converged_sigma_yaw", &l.converged_sigma_yaw);

  // Kidnap monitor.
  KidnapMonitorParams& k = l.kidnap;
  r->get("kidnap_detection", &k.enabled);
  r->get("kidnap_persistence", &k.persistence);
  r->get("kidnap_persistence_distance", &k.persistence_distance);
  r->get("kidnap_persistence_rotation", &k.persistence_rotation);
  r->get("kidnapped_sigma_xy", &k.kidnapped_sigma_xy);
  r->get("kidnap_max_scan_conflict", &k.max_scan_conflict);
  r->get("kidnap_min_scan_support", &k.min_scan_support);
  r->get("kidnap_min_scan_fit", &k.min_scan_fit);
  r->get("kidnap_scan_fit_distance", &k.scan_fit_distance);
  r->get("kidnap_min_evidence_ratio", &k.min_evidence_ratio);
  r->get("kidnap_seed_count", &k.kidnap_seed_count);
  r->get("kidnap_fallback_timeout", &k.kidnap_fallback_timeout);
  // Recovery hypotheses while KIDNAPPED.
  KidnapRecoveryParams& rc = l.recovery;
  r->get("kidnap_recovery_particles", &rc.particles);
  r->get("kidnap_recovery_min_particles", &rc.min_particles);
  r->get("kidnap_recovery_local_fraction", &rc.local_fraction);
  r->get("kidnap_recovery_local_sigma_xy", &rc.local_sigma_xy);
  r->get("kidnap_recovery_local_sigma_yaw", &rc.local_sigma_yaw);
  r->get("kidnap_recovery_inject_fraction", &rc.inject_fraction);
  r->get("kidnap_recovery_switch_margin", &rc.switch_margin);
  r->get("kidnap_recovery_switch_persistence", &rc.switch_persistence);
  r->get("kidnap_recovery_switch_distance", &rc.switch_distance);
  r->get("kidnap_expansion_conflict", &rc.expansion_conflict);
  r->get("kidnap_expansion_persistence", &rc.expansion_persistence);
  r->get("kidnap_expansion_distance", &rc.expansion_distance);

  // Tag seeds (tag_localizer_node's tag_seed).
  r->get("use_tag_seeds", &l.seeding.use_tag_seeds);
  r->get("seed_particles", &l.seeding.seed_particles);
  r->get("seed_min_sigma_xy", &l.seeding.seed_min_sigma_xy);
  r->get("seed_min_sigma_yaw", &l.seeding.seed_min_sigma_yaw);
  r->get("seed_consistency_chi2", &l.seeding.seed_consistency_chi2);
  r->get("seed_correction_distance", &l.seeding.seed_correction_distance);
  r->get("seed_correction_yaw", &l.seeding.seed_correction_yaw);
  r->get("camera_time_offset", &l.seeding.camera_time_offset);
  r->get("estimate_camera_time_offset", &l.seeding.estimate_camera_time_offset);
  r->get("seed_stamp_sigma", &l.seeding.seed_stamp_sigma);
  r->get("camera_time_offset_sigma", &l.seeding.camera_time_offset_sigma);
  r->get("seed_yaw_rate_sigma_xy", &l.seeding.seed_yaw_rate_sigma_xy);
  std::string fusion = ToString(l.seeding.seed_fusion);
  if (r->get("seed_fusion", &fusion) && !ParseSeedFusion(fusion, &l.seeding.seed_fusion)) {
    errors->push_back("seed_fusion '" + fusion + "' is not one of none, reweight");
  }

  // Frames, tf, map.
  r->get("global_frame_id", &p.global_frame_id);
  r->get("odom_frame_id", &p.odom_frame_id);
  r->get("base_frame_id", &p.base_frame_id);
  r->get("transform_tolerance", &p.transform_tolerance);
  r->get("tf_broadcast", &p.tf_broadcast);
  r->get("use_map_topic", &p.use_map_topic);
  r->get("first_map_only", &p.first_map_only);
  r->get("map_file", &p.map_file);
  r->get("gui_publish_rate", &p.gui_publish_rate);
  r->get("global_localization_on_start", &p.global_localization_on_start);
  r->get("save_pose_rate", &p.save_pose_rate);
  r->get("diagnostics_sigma_xy_warn", &p.diagnostics_sigma_xy_warn);

  // Initial pose: present only if the user gave one.
  p.has_initial_pose = r->has("initial_pose_x") || r->has("initial_pose_y") || r->has("initial_pose_a");
  r->get("initial_pose_x", &p.initial_pose.x);
  r->get("initial_pose_y", &p.initial_pose.y);
  r->get("initial_pose_a", &p.initial_pose.yaw);
  double cov_xx = p.initial_covariance(0, 0), cov_yy = p.initial_covariance(1, 1),
         cov_aa = p.initial_covariance(2, 2);
  r->get("initial_cov_xx", &cov_xx);
  r->get("initial_cov_yy", &cov_yy);
  r->get("initial_cov_aa", &cov_aa);
  p.initial_covariance = Eigen::Vector3d(cov_xx, cov_yy, cov_aa).asDiagonal();

  // Checks that span the node's own values.
  for (const auto& e : r->errors()) errors->push_back(e);
  if (!p.initial_pose.isFinite()) errors->push_back("initial_pose_x/y/a must be finite");
  if (!(cov_xx >= 0.0 && cov_yy >= 0.0 && cov_aa >= 0.0)) {
    errors->push_back("initial_cov_xx/yy/aa must be >= 0");
  }
  if (!std::isfinite(p.save_pose_rate)) errors->push_back("save_pose_rate must be finite (<= 0: never save)");
  if (!(p.transform_tolerance >= 0.0)) {
    errors->push_back("transform_tolerance (" + std::to_string(p.transform_tolerance) + ") must be >= 0");
  }
  for (const auto* frame : {&p.global_frame_id, &p.odom_frame_id, &p.base_frame_id}) {
    if (frame->empty()) errors->push_back("frame ids must not be empty");
  }
  if (p.odom_frame_id == p.base_frame_id || p.global_frame_id == p.odom_frame_id) {
    errors->push_back("global_frame_id, odom_frame_id and base_frame_id must differ");
  }
  if (!(p.laser_angle_increment_override >= 0.0)) {
    errors->push_back("laser_angle_increment_override must be >= 0 (0 keeps the scan's)");
  }
  if (!(std::fabs(p.odom_time_offset) <= 1.0)) {
    errors->push_back("odom_time_offset (" + std::to_string(p.odom_time_offset) + ") must be within [-1, 1] s");
  }
  if (!(p.scan_tf_timeout > 0.0)) {
    errors->push_back("scan_tf_timeout (" + std::to_string(p.scan_tf_timeout) + ") must be > 0 s");
  }
  for (auto& e : ValidateLocalizerParams(l)) errors->push_back(e);
  return p;
}

}  // namespace tag_amcl
