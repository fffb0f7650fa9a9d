# The vertical edges of one stereo pair as floor points.
# header.stamp: the image time; header.frame_id: the robot frame (base_link).
std_msgs/Header header
EdgePoint[] points
