# Localization nodelet (src/nodelets/localization_nodelet.cpp, core: include/edgeloc/core/localizer.h).
# Every key is optional; the values here are the defaults. Units: m, rad, s.
# map_file, frames and the initial pose come from the launch file's arguments.

# Score (thesis eq. 1, 2, 6).
sigma_global: 0.05           # Gaussian of a global map vertical edge [m]
sigma_local: 0.05            # Gaussian of a mature local map point [m]
max_building_size: 500.0     # a map wider or longer than this is refused, naming the stray
                             # coordinate (a typo or a unit error) [m]. The nodelet's map loader
                             # uses the same default (include/edgeloc/core/global_map.h)

# Hill climbing (thesis: +-30 cm, 8 cm step refined to 1 cm).
window_xy: 0.30              # [m]
step_initial: 0.08           # [m]
step_final: 0.01             # [m]
window_theta: 0.1047         # x, y, theta search half-width without a vanishing point [rad]
map_axis_offset: 0.0         # the map's Manhattan axes relative to its x axis [rad]

global_on_start: true        # without an initial pose, search the whole map
min_points: 3                # fewer vertical edges: heading-only correction or dead reckoning

# Lost detection and recovery.
lost_score: 0.3              # cycles scoring below are bad [0..1]
lost_sharpness: 0.15         # cycles whose score peak is flatter are bad [0..1]
lost_after: 3                # bad cycles in a row before the robot counts as lost
lost_search_radius: 1.0      # widened search when lost [m]
global_when_lost: true       # then search globally

detect_changes: true         # collect persistent unmapped vertical edges (thesis 5.3)
odom_noise_xy: 0.05          # pose uncertainty growth with odometry [m per m]
odom_noise_theta: 0.05       # [rad per rad turned]
odom_noise_theta_per_m: 0.02 # [rad per m travelled]

# Each registration is fused with the odometry prediction (Kalman update on x, y, theta).
fuse_odometry: true
measurement_correlation: 3.0 # registration covariance x this: mature maps share points
covariance_floor_xy: 0.025   # [m] systematic error added to the published x, y covariance
covariance_floor_theta: 0.0087 # [rad] (0.5 deg) the same for the heading
innovation_gate: 16.27       # chi2 (3 dof, 99.9 %): a registration farther off is an outlier
heading_gate: 10.83          # chi2 (1 dof, 99.9 %): while tracking, a vanishing-point heading
                             # farther from the odometry prediction is not used
max_outliers_in_row: 5       # outliers in a row before the robot counts as lost

# Global search at a standstill: successive mature maps are merged into one view (a head sweep
# then shows the search all around the robot) while odometry moves less than these.
sweep_merge: true
sweep_max_travel: 0.01       # [m]
sweep_max_turn: 0.0087       # [rad]
# Global search: hypotheses held while ambiguous are dropped and the map searched afresh when the
# mature map has grown this many times (a head sweep at a standstill).
research_growth: 1.5
global_commit_points: 12     # a fresh search commits only on at least this many edges
global_confirm_cycles: 3     # and only after the unique pose repeated on this many cycles

# Kidnap check while tracking: a global search every global_check_period cycles, and at once
# when the score drops below kidnap_drop_ratio x its running mean; a distinct, clearly better
# pose is tracked beside the current one for challenge_cycles cycles and wins if it still leads.
kidnap_check: true
global_check_period: 10      # [cycles]
kidnap_drop_ratio: 0.7
challenge_cycles: 5          # [cycles] the challenger must lead on each
challenge_min_points: 5      # fewer mature-map edges: no check
# A carried robot sees an ordinary view of another place, which the right pose explains about as
# well as normal tracking does; a challenger that leads in a poor view (few, partly false edges)
# explains it clearly worse. So it is adopted only when its mean score over the last
# challenge_cycles cycles reaches challenge_min_level x the normal score level (else followed
# while it leads, dropped when it stops; 0 disables). The level is the running mean of the
# tracked cycles' scores over about score_level_cycles cycles.
challenge_min_level: 0.85    # [fraction of the normal score level]
score_level_cycles: 100      # [cycles] (10 s at 10 Hz)
# The tracked pose must have failed as well: its mean score over the same cycles below this x
# the normal level (a carried robot's old pose explains little; a look-alike place that only
# explains a good view a little better is no kidnap). 1 disables it.
challenge_max_incumbent_level: 0.7   # [fraction of the normal score level]

# tf.
transform_tolerance: 0.1     # map -> odom is stamped this far ahead [s] (amcl's convention)
tf_publish_rate: 20.0        # map -> odom republish rate [Hz]
tf_buffer_duration: 60.0     # [s]
diagnostics_period: 1.0      # [s]
initial_std_xy: 0.1          # std of an initial pose given by parameters [m]
initial_std_yaw: 0.05        # [rad]
