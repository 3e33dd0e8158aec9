#include "tag_amcl/ros/localizer_node_params.h"

#include <cmath>

namespace tag_amcl {

LocalizerNodeParams LoadLocalizerNodeParams(ParamReader* reader, std::vector<std::string>* errors) {
  LocalizerNodeParams p;
  LocalizerParams& localizer = p.localizer;

  // Particle filter (amcl names).
  reader->get("min_particles", &localizer.filter.min_particles);
  reader->get("max_particles", &localizer.filter.max_particles);
  reader->get("kld_err", &localizer.filter.kld_err);
  reader->get("kld_z", &localizer.filter.kld_z);
  reader->get("recovery_alpha_slow", &localizer.filter.recovery_alpha_slow);
  reader->get("recovery_alpha_fast", &localizer.filter.recovery_alpha_fast);
  reader->get("selective_resampling", &localizer.filter.selective_resampling);
  reader->get("selective_resampling_ratio", &localizer.filter.selective_resampling_ratio);  // ours
  reader->get("update_min_d", &localizer.update_min_d);
  reader->get("update_min_a", &localizer.update_min_a);
  reader->get("resample_interval", &localizer.resample_interval);

  // Motion model.
  std::string odom_model = ToString(localizer.motion.type);
  if (reader->get("odom_model_type", &odom_model) && !ParseMotionModelType(odom_model, &localizer.motion.type)) {
    errors->push_back("odom_model_type '" + odom_model +
                      "' is not one of diff, omni, diff-corrected, omni-corrected");
  }
  reader->get("odom_alpha1", &localizer.motion.alpha1);
  reader->get("odom_alpha2", &localizer.motion.alpha2);
  reader->get("odom_alpha3", &localizer.motion.alpha3);
  reader->get("odom_alpha4", &localizer.motion.alpha4);
  reader->get("odom_alpha5", &localizer.motion.alpha5);

  // Laser model.
  std::string laser_model = ToString(localizer.laser.type);
  if (reader->get("laser_model_type", &laser_model) && !ParseLaserModelType(laser_model, &localizer.laser.type)) {
    errors->push_back("laser_model_type '" + laser_model +
                      "' is not one of likelihood_field, likelihood_field_prob, beam");
  }
  reader->get("laser_max_beams", &localizer.laser.beams.max_beams);
  reader->get("laser_min_range", &localizer.laser.beams.min_range);
  reader->get("laser_max_range", &localizer.laser.beams.max_range);
  reader->get("laser_z_hit", &localizer.laser.z_hit);
  reader->get("laser_z_short", &localizer.laser.z_short);
  reader->get("laser_z_max", &localizer.laser.z_max);
  reader->get("laser_z_rand", &localizer.laser.z_rand);
  reader->get("laser_sigma_hit", &localizer.laser.sigma_hit);
  reader->get("laser_lambda_short", &localizer.laser.lambda_short);
  reader->get("laser_likelihood_max_dist", &localizer.laser.likelihood_max_dist);
  reader->get("do_beamskip", &localizer.laser.do_beamskip);
  reader->get("beam_skip_distance", &localizer.laser.beam_skip_distance);
  reader->get("beam_skip_threshold", &localizer.laser.beam_skip_threshold);
  reader->get("beam_skip_error_threshold", &localizer.laser.beam_skip_error_threshold);
  reader->get("laser_angle_increment_override", &p.laser_angle_increment_override);
  reader->get("odom_time_offset", &p.odom_time_offset);
  reader->get("scan_tf_timeout", &p.scan_tf_timeout);

  // Ours.
  int seed = 0;
  if (reader->get("random_seed", &seed)) {
    if (seed < 0) errors->push_back("random_seed (" + std::to_string(seed) + ") must be >= 0");
    localizer.random_seed = static_cast<uint64_t>(std::max(seed, 0));
  }
  reader->get("converged_sigma_xy", &localizer.converged_sigma_xy);
  reader->get("converged_sigma_yaw", &localizer.converged_sigma_yaw);

  // Kidnap monitor.
  KidnapMonitorParams& kidnap = localizer.kidnap;
  reader->get("kidnap_detection", &kidnap.enabled);
  reader->get("kidnap_persistence", &kidnap.persistence);
  reader->get("kidnap_persistence_distance", &kidnap.persistence_distance);
  reader->get("kidnap_persistence_rotation", &kidnap.persistence_rotation);
  reader->get("kidnapped_sigma_xy", &kidnap.kidnapped_sigma_xy);
  reader->get("kidnap_max_scan_conflict", &kidnap.max_scan_conflict);
  reader->get("kidnap_min_scan_support", &kidnap.min_scan_support);
  reader->get("kidnap_min_scan_fit", &kidnap.min_scan_fit);
  reader->get("kidnap_scan_fit_distance", &kidnap.scan_fit_distance);
  reader->get("kidnap_min_evidence_ratio", &kidnap.min_evidence_ratio);
  reader->get("kidnap_seed_count", &kidnap.kidnap_seed_count);
  reader->get("kidnap_fallback_timeout", &kidnap.kidnap_fallback_timeout);
  // Recovery hypotheses while KIDNAPPED.
  KidnapRecoveryParams& recovery = localizer.recovery;
  reader->get("kidnap_recovery_particles", &recovery.particles);
  reader->get("kidnap_recovery_min_particles", &recovery.min_particles);
  reader->get("kidnap_recovery_local_fraction", &recovery.local_fraction);
  reader->get("kidnap_recovery_local_sigma_xy", &recovery.local_sigma_xy);
  reader->get("kidnap_recovery_local_sigma_yaw", &recovery.local_sigma_yaw);
  reader->get("kidnap_recovery_inject_fraction", &recovery.inject_fraction);
  reader->get("kidnap_recovery_switch_margin", &recovery.switch_margin);
  reader->get("kidnap_recovery_switch_persistence", &recovery.switch_persistence);
  reader->get("kidnap_recovery_switch_distance", &recovery.switch_distance);
  reader->get("kidnap_expansion_conflict", &recovery.expansion_conflict);
  reader->get("kidnap_expansion_persistence", &recovery.expansion_persistence);
  reader->get("kidnap_expansion_distance", &recovery.expansion_distance);

  // Tag seeds (tag_localizer_node's tag_seed).
  reader->get("use_tag_seeds", &localizer.seeding.use_tag_seeds);
  reader->get("seed_particles", &localizer.seeding.seed_particles);
  reader->get("seed_min_sigma_xy", &localizer.seeding.seed_min_sigma_xy);
  reader->get("seed_min_sigma_yaw", &localizer.seeding.seed_min_sigma_yaw);
  reader->get("seed_consistency_chi2", &localizer.seeding.seed_consistency_chi2);
  reader->get("seed_correction_distance", &localizer.seeding.seed_correction_distance);
  reader->get("seed_correction_yaw", &localizer.seeding.seed_correction_yaw);
  reader->get("camera_time_offset", &localizer.seeding.camera_time_offset);
  reader->get("estimate_camera_time_offset", &localizer.seeding.estimate_camera_time_offset);
  reader->get("seed_stamp_sigma", &localizer.seeding.seed_stamp_sigma);
  reader->get("camera_time_offset_sigma", &localizer.seeding.camera_time_offset_sigma);
  reader->get("seed_yaw_rate_sigma_xy", &localizer.seeding.seed_yaw_rate_sigma_xy);
  std::string fusion = ToString(localizer.seeding.seed_fusion);
  if (reader->get("seed_fusion", &fusion) && !ParseSeedFusion(fusion, &localizer.seeding.seed_fusion)) {
    errors->push_back("seed_fusion '" + fusion + "' is not one of none, reweight");
  }

  // Frames, tf, map.
  reader->get("global_frame_id", &p.global_frame_id);
  reader->get("odom_frame_id", &p.odom_frame_id);
  reader->get("base_frame_id", &p.base_frame_id);
  reader->get("transform_tolerance", &p.transform_tolerance);
  reader->get("tf_broadcast", &p.tf_broadcast);
  reader->get("use_map_topic", &p.use_map_topic);
  reader->get("first_map_only", &p.first_map_only);
  reader->get("map_file", &p.map_file);
  reader->get("gui_publish_rate", &p.gui_publish_rate);
  reader->get("global_localization_on_start", &p.global_localization_on_start);
  reader->get("save_pose_rate", &p.save_pose_rate);
  reader->get("diagnostics_sigma_xy_warn", &p.diagnostics_sigma_xy_warn);

  // Initial pose: present only if the user gave one.
  p.has_initial_pose = reader->has("initial_pose_x") || reader->has("initial_pose_y") || reader->has("initial_pose_a");
  reader->get("initial_pose_x", &p.initial_pose.x);
  reader->get("initial_pose_y", &p.initial_pose.y);
  reader->get("initial_pose_a", &p.initial_pose.yaw);
  double cov_xx = p.initial_covariance(0, 0), cov_yy = p.initial_covariance(1, 1),
         cov_aa = p.initial_covariance(2, 2);
  reader->get("initial_cov_xx", &cov_xx);
  reader->get("initial_cov_yy", &cov_yy);
  reader->get("initial_cov_aa", &cov_aa);
  p.initial_covariance = Eigen::Vector3d(cov_xx, cov_yy, cov_aa).asDiagonal();

  // Checks that span the node's own values.
  for (const auto& e : reader->errors()) errors->push_back(e);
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
  for (auto& e : ValidateLocalizerParams(localizer)) errors->push_back(e);
  return p;
}

}  // namespace tag_amcl
