# Mapping run (build_map; core: include/edgeloc/core/mapper.h; docs/mapping.md). The walls come
# from the plan (plan_to_map); the vertical edges are learned from one drive with the robot's path.
# Every key is optional; the values here are the defaults. Units: m, rad.
# Keyframes: a stereo pair becomes one after this much travel or turn.
keyframe_distance: 0.15
keyframe_angle: 0.10
# Odometry between keyframes (std): sqrt(rw^2 d + (per_m d)^2) [m] in x and y; in theta also the
# turn term per_rad |dtheta|. A B21 drifts about 1 m over 23 m, mostly its heading.
odom_xy_random_walk: 0.015   # [m/sqrt(m)]
odom_xy_per_m: 0.02          # [m/m] (wheel radius / scale error)
odom_yaw_random_walk: 0.005  # [rad/sqrt(m)]
odom_yaw_per_m: 0.005        # [rad/m]
odom_yaw_per_rad: 0.02       # [rad/rad]
odom_xy_min: 0.001           # [m]
odom_yaw_min: 0.0005         # [rad]
odom_scale_sigma: 0.05       # prior std of the odometry's distance scale, estimated (0: fixed at 1)
# The vanishing-point heading, resolved against the plan's Manhattan axes.
use_heading: true
heading_sigma_min: 0.004     # [rad]
heading_gate: 0.1            # a heading farther than this from the prediction is not used [rad]
map_axis_offset: 0.0         # the plan's axes relative to its x axis [rad]
# The plan's wall faces, matched as the localizer does (localization.yaml's wall_* keys).
use_walls: true
wall_sigma_min: 0.01         # [m]
# Edge sightings.
min_range: 0.3               # points nearer to the camera are not used [m]
max_range: 4.0               # nor farther [m]
point_sigma_min: 0.01        # added to each point's std [m]
association_gate: 0.15       # a point joins a learned edge within this [m]
association_sigma: 3.0       # and within this Mahalanobis distance
outlier_chi2: 9.21           # a sighting beyond this chi-square (2 dof, 99 %) is dropped
huber_sigma: 2.0             # Huber threshold of every factor [std]
iterations: 6                # Gauss-Newton iterations per solve
optimise_every: 10           # keyframes between solves of the whole problem
# Acceptance into the map.
min_sightings: 3             # keyframes that saw the edge
min_baseline: 0.4            # spread of the camera positions that saw it [m]
max_sigma: 0.05              # largest std of its position given the path [m]
min_detection_ratio: 0.4     # seen in at least this share of the keyframes whose view held it
merge_distance: 0.05         # two edges this close never seen in one keyframe are one [m]
min_separation: 0.03         # of two accepted edges this close, the one seen more often stays [m]
min_height_span: 0.55        # an edge shorter than this in all its sightings is clutter [m]
