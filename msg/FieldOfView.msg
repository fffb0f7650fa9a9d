# Where a stereo pair could see vertical edges, on the floor of the message's frame: the stereo
# field of view of the left camera between the matcher's depth limits. A map edge inside it that
# no wall hides should have been seen (negative evidence for the localizer).
float64 x          # camera position on the floor [m]
float64 y          # [m]
float64 yaw        # optical axis on the floor [rad]
float64 half_fov   # half the horizontal stereo field of view [rad]
float64 min_depth  # [m] along the axis
float64 max_depth  # [m] along the axis
