# MapFusion nodelet (src/nodelets/map_fusion_nodelet.cpp, core: include/edgeloc/core/fusion.h).
# Every key is optional; the values here are the defaults. Units: m, rad, s.
# Live tuning: the keys of cfg/MapFusion.cfg can also be changed while running, with
# dynamic_reconfigure: rosrun dynamic_reconfigure dynparam set /edgeloc/map_fusion KEY VALUE
# (docs/live_tuning.md).
max_maps: 3                  # local maps fused into the mature local map (thesis: 3)
max_travel: 0.5              # path length the kept local maps may span [m] (thesis: 0.5)
gate_mahalanobis: 3.0        # points closer than this (Mahalanobis) are paired and averaged
gate_euclidean_max: 0.3      # and never farther apart than this [m]
min_observations: 2          # points seen in fewer local maps are dropped (capped at maps held)
odom_noise_per_m: 0.02       # odometry uncertainty added to moved points [m per m]
heading_max_age: 1.0         # headings farther than this from the map's stamp are not used [s]
wall_min_observations: 2     # wall segments no other fused local map saw are dropped (capped)
wall_gate_angle: 0.05        # [rad] two sightings of one wall line are this parallel
wall_gate_sigma: 3.0         # and this close along the normal (combined stds)
min_maps_to_publish: 1       # publish once this many local maps are held
grid_resolution: 0.02        # cell of the mature_map_grid for rviz [m]
tf_buffer_duration: 30.0     # [s]
odom_frame: odom
base_frame: base_link
camera_frame: left_camera_optical_frame  # checked by the input watchdog: base_link -> it in tf
watchdog_period: 5.0         # [s] say which input (odometry tf, pan-tilt tf, local maps) is missing
