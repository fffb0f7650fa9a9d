# EdgeStereo nodelet (src/nodelets/edge_stereo_nodelet.cpp, core: include/edgeloc/core/edge_stereo.h).
# Every key is optional; the values here are the defaults. Units: m, rad, s, px.
# Live tuning: the keys of cfg/EdgeStereo.cfg can also be changed while running, with
# dynamic_reconfigure: rosrun dynamic_reconfigure dynparam set /edgeloc/edge_stereo KEY VALUE
# (docs/live_tuning.md).

# Line segment detector: canny (the thesis: smoothing, Canny, orthogonal-regression fits), fld
# (FastLineDetector), lsd or edlines.
# docs/perception.md compares them.
detector: canny
min_length_px: 20.0          # shorter segments are dropped [px]
min_contrast: 6.0            # weaker edges are dropped [grey levels]
canny_low: 25.0              # Canny hysteresis thresholds (canny, fld) [gradient, grey levels];
canny_high: 50.0             # the thesis: 50 / 100 (docs/perception.md compares them)
subpixel: true               # canny: move each segment to the sub-pixel gradient peak across it

# Stereo matching of vertical segments on the rectified pair.
min_depth: 1.0               # nearest matched edge [m] (thesis: 1 m)
max_depth: 4.0               # farthest matched edge [m] (thesis: 4 m)
max_angle_diff: 0.035        # orientation difference of a left/right pair [rad]
max_contrast_diff: 0.4       # relative contrast difference of a pair [0..1]
max_end_row_diff_px: 6.0     # one end of a left/right pair on the same row within this [px]
match_min_contrast: 0.0      # weaker left vertical segments are not matched [grey levels]
ambiguity_margin: 0.3        # cost gap to the second-best candidate; closer ones are dropped
merge_sigma: 3.0             # floor points of one pair within this many sigma of each other and
                             # disjoint in height are one edge (split by a door handle or a
                             # person's leg); 0 disables merging
limb_max_width: 0.25         # two points of opposite contrast sign limb_min_width..limb_max_width
limb_min_width: 0.06         # apart, both shorter than limb_max_height and side by side in
limb_max_height: 0.9         # height, are a person's leg or arm and are dropped [m]; 0: off
pixel_noise_px: 0.3          # std of an edge's column, gives each point's covariance [px]

# Heading from the vanishing point.
vertical_tolerance: 0.07     # vertical lines within this of the tf gravity direction [rad]
min_supporting_lines: 8      # fewer lines give "no heading"
max_heading_std: 0.035       # a less certain heading is reported as "no heading" [rad]

# Floor-wall junctions (issue 17, include/edgeloc/core/wall_segments.h): horizontal lines put
# on the floor through the camera's height and tilt (tf), for the localizer's wall match.
walls_enabled: true
wall_min_range: 0.5          # [m] floor band kept, horizontal range from the camera
wall_max_range: 4.0          # [m]
wall_min_length: 0.4         # [m] shorter floor segments are refused (floor tile edges)
wall_min_length_px: 25.0     # [px]
wall_min_contrast: 8.0       # [grey levels]
wall_require_stereo: false   # true: refuse lines too close to horizontal to check in stereo
wall_behind_max: 0.3         # [m] unchecked lines this far behind another are baseboard tops
wall_behind_checked: true    # the behind rule also for stereo-confirmed lines
wall_beyond_min: 0.1         # [m] refuse a line behind which a floor line runs on this far (0: off)
wall_band_check: true        # refuse a line whose band above matches the floor better than a wall
wall_tilt_sigma: 0.003       # [rad] std of the camera's tilt (tf, pan-tilt unit)
wall_height_sigma: 0.003     # [m] std of the camera's height above the floor

min_image_stddev: 2.0        # flatter images (black, saturated, covered) are skipped [grey levels]

# ROS plumbing.
base_frame: base_link
queue_size: 5                # ApproximateTime queue
approximate_sync_slop: 0.02  # max stamp difference of left, right and camera_info [s]
tf_timeout: 0.2              # wait this long for base_link -> camera at the image stamp [s]
watchdog_period: 5.0         # report silent or unsynchronised inputs this often [s]
