# One vertical edge seen as a point on the floor plane (REP-103 units).
# Position [m] in the frame of the enclosing message's header (base_link for local maps).
float64 x
float64 y
# Row-major 2x2 covariance of (x, y) [m^2].
float64[4] covariance
# Mean absolute grey-level step across the edge [grey levels, 0..255]; the sign says whether the
# image gets brighter (+1) or darker (-1) from left to right.
float32 contrast
int8 contrast_sign
# Image support: segment length in the left image [px] and the height span it covers [m].
float32 length_px
float32 height_span
# Score of the point, 0..10 (thesis eq. 2).
float32 score
# Number of local maps in which the point was observed (1 for a single stereo pair).
uint32 observations
