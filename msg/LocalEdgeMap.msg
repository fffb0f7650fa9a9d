# The vertical edges of one stereo pair as floor points.
# header.stamp: the image time; header.frame_id: the robot frame (base_link).
std_msgs/Header header
EdgePoint[] points
# The pair's stereo field of view on the floor (one; empty when unknown).
FieldOfView[] views
# Floor-wall junctions seen (issue 17), in header.frame_id.
WallLine[] walls
