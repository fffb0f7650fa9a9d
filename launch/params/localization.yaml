# Localization nodelet (src/nodelets/localization_nodelet.cpp, core: include/edgeloc/core/localizer.h).
# Every key is optional; the values here are the defaults. Units: m, rad, s.
# map_file, frames and the initial pose come from the launch file's arguments.
# Live tuning: the keys of cfg/Localization.cfg can also be changed while running (the pose and
# the place hypotheses kept), with dynamic_reconfigure:
# rosrun dynamic_reconfigure dynparam set /edgeloc/localization KEY VALUE (docs/live_tuning.md).
# The score, registration and free-space keys, map_axis_offset and the ROS keys are read once.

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

# Tracking filter: one EKF per place hypothesis (include/edgeloc/core/pose_tracker.h).
odom_noise_xy: 0.05          # pose uncertainty growth with odometry [m per m]
odom_noise_xy_rw: 0.03       # [m per sqrt(m)] random walk: variance 0.03^2 per metre, whatever the cycle rate
odom_noise_theta: 0.05       # [rad per rad turned]
odom_noise_theta_per_m: 0.02 # [rad per m travelled]
fuse_odometry: true          # each registration is fused with the odometry prediction
measurement_correlation: 3.0 # registration covariance x this: mature maps share points
measurement_floor_xy: 0.02   # [m] std added to a registration (the map's survey error)
covariance_floor_xy: 0.025   # [m] systematic error added to the published x, y covariance
covariance_floor_theta: 0.0087 # [rad] (0.5 deg) the same for the heading
innovation_gate: 16.27       # chi2 (3 dof, 99.9 %): a registration farther off is an outlier
heading_gate: 10.83          # chi2 (1 dof, 99.9 %): a vanishing-point heading farther from the
                             # prediction is not used
max_outliers_in_row: 5       # outliers in a row before the robot counts as lost
heading_reset_after: 3       # refused vanishing-point headings in a row that agree with each
                             # other and with a heading-free registration: the tracker's
                             # heading is widened and the heading used (an odometry bump); 0: off
heading_reset_spread: 0.0262 # [rad] (1.5 deg) their innovations' max - min, at most
# The odometry's scale (true m per odometry m), learnt online from the registered displacement on
# straight stretches against the odometry's; the prediction drives with it.
odometry_scale_estimation: true
odometry_scale_min_stretch: 1.0     # [m] a stretch counts from this much odometry travel
odometry_scale_max_turn: 0.0873     # [rad] (5 deg) the odometry turned this much: a new stretch
odometry_scale_prior_length: 3.0    # [m] the prior (scale 1) weighs as one stretch this long
odometry_scale_max_correction: 0.05 # |scale - 1| at most; a stretch beyond it is not used
# The tracked heading's offset against the course over ground on straight stretches (a head yaw
# calibration error, the filter's own lean), learnt online and removed from the published heading.
heading_offset_estimation: true
heading_offset_min_stretch: 1.0      # [m] a stretch counts from this much odometry travel
heading_offset_max_turn: 0.0873      # [rad] (5 deg) the odometry turned this much: a new stretch
heading_offset_max_turn_step: 0.0087 # [rad] (0.5 deg) turned since the last fix: the stretch ends
heading_offset_prior_length: 3.0     # [m] the prior (offset 0) weighs as one stretch this long
heading_offset_max: 0.0524           # [rad] (3 deg) at most; a stretch beyond it is not used

# Observation model (include/edgeloc/core/observation_model.h, docs/localization.md): the
# log-likelihood of a mature map at a pose, with the map's own errors and negative evidence.
detection_probability: 0.5   # a visible map edge is in the mature map (measured recall 55-72 %)
spurious_probability: 0.05   # a map edge does not exist (surveyed plans)
missing_probability: 0.05    # a real edge is missing from the plan: a match weighs <= log(1/this)
clutter_density: 0.25        # unexplained edges per m^2 of view (people, furniture, mistakes)
position_sigma: 0.03         # [m] survey error + stereo range bias added to each point
max_match_distance: 0.3      # [m]
min_views_expected: 2        # a map edge must be inside this many fused views to be expected
robot_radius: 0.2            # [m] poses closer to a wall face are inside the wall (impossible)
door_close_radius: 0.5       # [m] gaps up to twice this are closed when flooding the outside
behind_wall_clutter_ratio: 0.1  # a point seen through a wall costs log(this)
heading_outlier_probability: 0.05  # a vanishing-point heading from a wrong frame
# Wall segments (floor-wall junctions, issue 17) in the likelihood and the tracker's update.
use_walls: true
wall_detection_probability: 0.5  # a wall face in view is seen as a junction line
wall_clutter_density: 0.5        # [1/m] junction lines no wall explains, per m of offset
wall_position_sigma: 0.02        # [m] a plan's wall face along its normal (+ height/tilt bias)
wall_max_angle: 0.14             # [rad] line vs wall direction at the pose, at most (8 deg)
wall_max_distance: 0.3           # [m] |offset from the face| at most
wall_min_overlap: 0.2            # [m] overlap along the face (or half the line when shorter)
wall_max_gain: 3.0               # [nats] cap of one wall's term

# Places compared over time (include/edgeloc/core/hypotheses.h).
max_hypotheses: 8
prune_log_ratio: 16.0        # [nats] places less likely than the best by more are dropped
kidnap_prior: 1.0e-5         # a new place found by the kidnap check (a carry per ~1e5 s)
merge_distance: 0.25         # [m] closer places are one (within the registration window)
# A view's log-likelihood counts as much as it is new: clamp(travel / evidence_distance +
# |turn| / evidence_turn, min_evidence_weight, 1) with the odometry since the previous view.
evidence_distance: 0.5       # [m] of travel per independent view
evidence_turn: 0.5236        # [rad] (30 deg) of turn per independent view
min_evidence_weight: 0.05    # standing still: new images of the same view
merged_view_weight: 1.0      # at most, a merged standstill view: min_evidence_weight per cycle + pan range / evidence_turn
fault_tolerance: 1           # map errors a commit, a switch or a tracked pose's integrity must survive (the edge carrying most of a lead)
ambiguous_posterior: 0.001   # a rival this probable: state ambiguous, covariance covers it
switch_posterior: 0.999      # a rival replaces the tracked place at this posterior
commit_posterior: 0.999      # a search (global, lost, vague initial pose) commits at this
min_explained_fraction: 0.5  # ... and only if it explains this fraction of the view's points
# Before a first commit (or a kidnap switch) to a place, the map is searched wide for the view's
# look-alikes; the places found compete until the views tell them apart.
lookalike_check: true
lookalike_history: 8            # a place found late is weighed on this many past views (one per 0.5 m or 30 deg)
lookalike_candidate_ratio: 0.4  # the wide search keeps places scoring this fraction of the best
lookalike_max_hypotheses: 16    # and reports this many
# A view that changes while the odometry stands still (a carry, a head turn) is new evidence:
# at a standstill a view weighs at least the fraction of its points that are new structure
# (explained by a map edge at some held place, farther than view_change_radius from every point
# seen in the last view_change_memory seconds); view_change_check of them new runs the kidnap check.
view_change_evidence: true
view_change_radius: 0.15     # [m]
view_change_memory: 1.0      # [s]
view_change_check: 0.25      # fraction of the view's points
# The ordinary global search (a fresh search, the kidnap check).
global_candidate_ratio: 0.7
global_max_hypotheses: 6

# Global search at a standstill: successive mature maps are merged into one view (a head sweep
# then shows the search all around the robot) while odometry moves less than these.
sweep_merge: true
sweep_max_travel: 0.01       # [m]
sweep_max_turn: 0.0087       # [rad]
# A search's bank is searched afresh when the mature map has grown this many times.
research_growth: 1.5
global_commit_points: 12     # a search commits only after its place explained this many points
global_confirm_cycles: 3     # and was the most likely place on this many cycles in a row

# Kidnap check while tracking: a global search every global_check_period cycles (and when the
# tracked place registers badly or explains less than min_explained_fraction of the view); the
# places found enter the hypothesis bank under kidnap_prior.
kidnap_check: true
global_check_period: 10      # [cycles]

# tf.
transform_tolerance: 0.1     # map -> odom is stamped this far ahead [s] (amcl's convention)
tf_publish_rate: 20.0        # map -> odom republish rate [Hz] (never twice with one stamp: no
                             # TF_REPEATED_DATA when sim time jumps by more than the period)
tf_buffer_duration: 60.0     # [s]
diagnostics_period: 1.0      # [s]
initial_std_xy: 0.1          # std of an initial pose given by parameters [m]
initial_std_yaw: 0.05        # [rad]
# An initial pose (parameters, /initialpose) whose odometry starts later than its time is widened
# by what the robot may have driven in the gap, and refused beyond initial_pose_max_std
# (core/initial_pose.h, docs/hardening.md).
initial_pose_max_speed: 0.5     # [m/s]
initial_pose_max_yaw_rate: 0.5  # [rad/s]
initial_pose_max_std: 5.0       # [m]
