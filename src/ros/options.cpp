#include "edgeloc/ros/options.h"

namespace edgeloc {

EdgeStereoOptions loadEdgeStereoOptions(ParamReader& p, const EdgeStereoOptions& start) {
  EdgeStereoOptions o = start;
  std::string detector = toString(o.edges.detector);
  p.get("detector", detector);
  try {
    o.edges.detector = lineDetectorFromString(detector);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(p.where() + "/detector: '" + detector +
                                "' is not one of fld, lsd, edlines, canny");
  }
  p.get("min_length_px", o.edges.min_length_px);
  p.get("min_contrast", o.edges.min_contrast);
  p.get("canny_low", o.edges.canny_low);
  p.get("canny_high", o.edges.canny_high);
  p.get("subpixel", o.edges.subpixel);
  p.get("min_depth", o.stereo.min_depth);
  p.get("max_depth", o.stereo.max_depth);
  p.get("max_angle_diff", o.stereo.max_angle_diff);
  p.get("max_contrast_diff", o.stereo.max_contrast_diff);
  p.get("max_end_row_diff_px", o.stereo.max_end_row_diff_px);
  p.get("match_min_contrast", o.stereo.min_contrast);
  p.get("ambiguity_margin", o.stereo.ambiguity_margin);
  p.get("merge_sigma", o.stereo.merge_sigma);
  p.get("limb_max_width", o.stereo.limb_max_width);
  p.get("limb_min_width", o.stereo.limb_min_width);
  p.get("limb_max_height", o.stereo.limb_max_height);
  p.get("pixel_noise_px", o.stereo.pixel_noise_px);
  p.get("vertical_tolerance", o.heading.vertical_tolerance);
  p.get("min_supporting_lines", o.heading.min_supporting_lines);
  p.get("max_heading_std", o.heading.max_heading_std);
  p.get("min_image_stddev", o.min_image_stddev);
  // Floor-wall junctions (issue 17, include/edgeloc/core/wall_segments.h).
  p.get("walls_enabled", o.walls.enabled);
  p.get("wall_min_range", o.walls.min_range);
  p.get("wall_max_range", o.walls.max_range);
  p.get("wall_min_length", o.walls.min_length);
  p.get("wall_min_length_px", o.walls.min_length_px);
  p.get("wall_min_contrast", o.walls.min_contrast);
  p.get("wall_require_stereo", o.walls.require_stereo);
  p.get("wall_behind_max", o.walls.behind_max);
  p.get("wall_behind_checked", o.walls.behind_checked);
  p.get("wall_beyond_min", o.walls.beyond_min);
  p.get("wall_band_check", o.walls.band_check);
  p.get("wall_tilt_sigma", o.walls.tilt_sigma);
  p.get("wall_height_sigma", o.walls.height_sigma);
  p.validate(o);
  return o;
}

MapFuserOptions loadMapFuserOptions(ParamReader& p, const MapFuserOptions& start) {
  MapFuserOptions o = start;
  int max_maps = static_cast<int>(o.max_maps);
  p.get("max_maps", max_maps);
  if (max_maps < 1) throw std::invalid_argument(p.where() + "/max_maps must be >= 1");
  o.max_maps = static_cast<size_t>(max_maps);
  p.get("max_travel", o.max_travel);
  p.get("gate_mahalanobis", o.gate_mahalanobis);
  p.get("gate_euclidean_max", o.gate_euclidean_max);
  p.get("min_observations", o.min_observations);
  p.get("odom_noise_per_m", o.odom_noise_per_m);
  p.get("heading_max_age", o.heading_max_age);
  p.get("wall_min_observations", o.wall_min_observations);
  p.get("wall_gate_angle", o.wall_gate_angle);
  p.get("wall_gate_sigma", o.wall_gate_sigma);
  p.validate(o);
  return o;
}

MapperOptions loadMapperOptions(ParamReader& p, const MapperOptions& start) {
  MapperOptions o = start;
  p.get("keyframe_distance", o.keyframe_distance);
  p.get("keyframe_angle", o.keyframe_angle);
  p.get("odom_xy_random_walk", o.odom_xy_random_walk);
  p.get("odom_xy_per_m", o.odom_xy_per_m);
  p.get("odom_yaw_random_walk", o.odom_yaw_random_walk);
  p.get("odom_yaw_per_m", o.odom_yaw_per_m);
  p.get("odom_yaw_per_rad", o.odom_yaw_per_rad);
  p.get("odom_xy_min", o.odom_xy_min);
  p.get("odom_yaw_min", o.odom_yaw_min);
  p.get("odom_scale_sigma", o.odom_scale_sigma);
  p.get("use_heading", o.use_heading);
  p.get("heading_sigma_min", o.heading_sigma_min);
  p.get("heading_gate", o.heading_gate);
  p.get("map_axis_offset", o.map_axis_offset);
  p.get("use_walls", o.use_walls);
  p.get("wall_sigma_min", o.wall_sigma_min);
  p.get("min_range", o.min_range);
  p.get("max_range", o.max_range);
  p.get("point_sigma_min", o.point_sigma_min);
  p.get("association_gate", o.association_gate);
  p.get("association_sigma", o.association_sigma);
  p.get("outlier_chi2", o.outlier_chi2);
  p.get("huber_sigma", o.huber_sigma);
  p.get("iterations", o.iterations);
  p.get("optimise_every", o.optimise_every);
  p.get("min_sightings", o.min_sightings);
  p.get("min_baseline", o.min_baseline);
  p.get("max_sigma", o.max_sigma);
  p.get("min_detection_ratio", o.min_detection_ratio);
  p.get("merge_distance", o.merge_distance);
  p.get("min_separation", o.min_separation);
  p.get("min_height_span", o.min_height_span);
  p.validate(o);
  return o;
}

LocalizerOptions loadLocalizerOptions(ParamReader& p, const LocalizerOptions& start) {
  LocalizerOptions o = start;
  p.get("sigma_global", o.score.sigma_global);
  p.get("sigma_local", o.score.sigma_local);
  p.get("max_building_size", o.score.max_building_size);
  p.get("window_xy", o.registration.window_xy);
  p.get("step_initial", o.registration.step_initial);
  p.get("step_final", o.registration.step_final);
  p.get("window_theta", o.registration.window_theta);
  p.get("map_axis_offset", o.map_axis_offset);
  p.get("global_on_start", o.global_on_start);
  p.get("min_points", o.min_points);
  p.get("lost_score", o.lost_score);
  p.get("lost_sharpness", o.lost_sharpness);
  p.get("lost_after", o.lost_after);
  p.get("lost_search_radius", o.lost_search_radius);
  p.get("global_when_lost", o.global_when_lost);
  p.get("detect_changes", o.detect_changes);
  p.get("odom_noise_xy", o.tracker.odom_noise_xy);
  p.get("odom_noise_xy_rw", o.tracker.odom_noise_xy_rw);
  p.get("measurement_floor_xy", o.tracker.measurement_floor_xy);
  p.get("odom_noise_theta", o.tracker.odom_noise_theta);
  p.get("odom_noise_theta_per_m", o.tracker.odom_noise_theta_per_m);
  p.get("fuse_odometry", o.fuse_odometry);
  p.get("measurement_correlation", o.tracker.measurement_correlation);
  p.get("covariance_floor_xy", o.covariance_floor_xy);
  p.get("covariance_floor_theta", o.covariance_floor_theta);
  p.get("innovation_gate", o.tracker.innovation_gate);
  p.get("heading_gate", o.tracker.heading_gate);
  p.get("max_outliers_in_row", o.max_outliers_in_row);
  p.get("heading_reset_after", o.heading_reset_after);
  p.get("heading_reset_spread", o.heading_reset_spread);
  p.get("odometry_scale_estimation", o.odometry_scale.enabled);
  p.get("odometry_scale_min_stretch", o.odometry_scale.min_stretch);
  p.get("odometry_scale_max_turn", o.odometry_scale.max_turn);
  p.get("odometry_scale_prior_length", o.odometry_scale.prior_length);
  p.get("odometry_scale_max_correction", o.odometry_scale.max_correction);
  p.get("heading_offset_estimation", o.heading_offset.enabled);
  p.get("heading_offset_min_stretch", o.heading_offset.min_stretch);
  p.get("heading_offset_max_turn", o.heading_offset.max_turn);
  p.get("heading_offset_max_turn_step", o.heading_offset.max_turn_step);
  p.get("heading_offset_prior_length", o.heading_offset.prior_length);
  p.get("heading_offset_max", o.heading_offset.max_offset);
  p.get("research_growth", o.research_growth);
  p.get("sweep_merge", o.sweep_merge);
  p.get("sweep_max_travel", o.sweep_max_travel);
  p.get("sweep_max_turn", o.sweep_max_turn);
  p.get("global_commit_points", o.global_commit_points);
  p.get("global_confirm_cycles", o.global_confirm_cycles);
  p.get("kidnap_check", o.kidnap_check);
  p.get("global_check_period", o.global_check_period);
  p.get("ambiguous_posterior", o.ambiguous_posterior);
  p.get("switch_posterior", o.switch_posterior);
  p.get("commit_posterior", o.commit_posterior);
  p.get("min_explained_fraction", o.min_explained_fraction);
  p.get("lookalike_check", o.lookalike_check);
  p.get("lookalike_history", o.lookalike_history);
  p.get("view_change_evidence", o.view_change_evidence);
  p.get("view_change_radius", o.view_change_radius);
  p.get("view_change_memory", o.view_change_memory);
  p.get("view_change_check", o.view_change_check);
  // Global search (its grid pyramid is built at start: not live-tunable).
  p.get("global_candidate_ratio", o.global.candidate_ratio);
  p.get("global_max_hypotheses", o.global.max_hypotheses);
  p.get("lookalike_candidate_ratio", o.global.lookalike_candidate_ratio);
  p.get("lookalike_max_hypotheses", o.global.lookalike_max_hypotheses);
  // Observation model.
  p.get("detection_probability", o.model.detection_probability);
  p.get("spurious_probability", o.model.spurious_probability);
  p.get("missing_probability", o.model.missing_probability);
  p.get("clutter_density", o.model.clutter_density);
  p.get("position_sigma", o.model.position_sigma);
  p.get("max_match_distance", o.model.max_match_distance);
  p.get("min_views_expected", o.model.min_views_expected);
  p.get("robot_radius", o.model.robot_radius);
  p.get("door_close_radius", o.model.door_close_radius);
  p.get("behind_wall_clutter_ratio", o.model.behind_wall_clutter_ratio);
  p.get("heading_outlier_probability", o.model.heading_outlier_probability);
  // Wall segments in the match (issue 17).
  p.get("use_walls", o.model.use_walls);
  p.get("wall_detection_probability", o.model.wall_detection_probability);
  p.get("wall_clutter_density", o.model.wall_clutter_density);
  p.get("wall_position_sigma", o.model.wall_position_sigma);
  p.get("wall_max_angle", o.model.wall_max_angle);
  p.get("wall_max_distance", o.model.wall_max_distance);
  p.get("wall_min_overlap", o.model.wall_min_overlap);
  p.get("wall_max_gain", o.model.wall_max_gain);
  // Hypotheses.
  p.get("max_hypotheses", o.hypotheses.max_hypotheses);
  p.get("prune_log_ratio", o.hypotheses.prune_log_ratio);
  p.get("kidnap_prior", o.hypotheses.kidnap_prior);
  p.get("merge_distance", o.hypotheses.merge_distance);
  p.get("evidence_distance", o.hypotheses.evidence_distance);
  p.get("evidence_turn", o.hypotheses.evidence_turn);
  p.get("min_evidence_weight", o.hypotheses.min_evidence_weight);
  p.get("merged_view_weight", o.hypotheses.merged_view_weight);
  p.get("fault_tolerance", o.hypotheses.fault_tolerance);
  p.validate(o);
  return o;
}

void allowRosKeys(ParamReader& p) {
  for (const char* k : {"base_frame",
                        "odom_frame",
                        "map_frame",
                        "queue_size",
                        "approximate_sync_slop",
                        "tf_timeout",
                        "watchdog_period",
                        "camera_frame",
                        "min_maps_to_publish",
                        "grid_resolution",
                        "tf_buffer_duration",
                        "transform_tolerance",
                        "tf_publish_rate",
                        "diagnostics_period",
                        "initial_std_xy",
                        "initial_std_yaw",
                        "map_file",
                        "initial_pose_known",
                        "initial_x",
                        "initial_y",
                        "initial_yaw",
                        "initial_pose_max_speed",
                        "initial_pose_max_yaw_rate",
                        "initial_pose_max_std"})
    p.allow(k);
}

}  // namespace edgeloc
