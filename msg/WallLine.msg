# A wall seen where it meets the floor (issue 17; core twin edgeloc::WallSegment in local_map.h):
# a floor-wall junction line of the left image put on the floor plane through the camera's height
# and tilt. Positions [m] in the frame of the enclosing message's header (base_link for local and
# mature maps).
float64 ax         # one floor end point [m]
float64 ay         # [m]
float64 bx         # the other end point [m]
float64 by         # [m]
float64 normal_x   # unit normal of the line on the floor, away from the camera (into the wall)
float64 normal_y
float64 sigma_normal  # std of the line's position along the normal at its middle [m]
float64 sigma_along   # std of each end point along the line [m]
# Row-major 2x2 covariance of the middle point [m^2].
float64[4] covariance
float32 length_px  # segment length in the left image [px]
float32 contrast   # mean grey step across the line [grey levels, 0..255]
int8 contrast_sign # +1 brighter to the right of the segment's direction, -1 darker
uint8 group        # Manhattan group of the left segment: 1 along, 2 across
# True when the right image confirmed the floor depth; then the measured minus floor-predicted
# disparity [px].
bool stereo_checked
float32 disparity_residual_px
uint32 observations  # local maps in which it was seen
