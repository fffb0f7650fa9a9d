# Several local maps fused with odometry into the frame of the newest (thesis 5.2).
# header.stamp: stamp of the newest local map; header.frame_id: base_link at that stamp.
std_msgs/Header header
EdgePoint[] points
# Number of local maps merged into this one.
uint32 maps_merged
# Distance the robot travelled while they were gathered [m].
float64 distance_travelled
# Heading observation (if any) closest to header.stamp, forwarded for the registration.
HeadingObservation heading
# The views of the fused local maps, in header.frame_id at header.stamp.
FieldOfView[] views
# Floor-wall junctions seen (issue 17), in header.frame_id.
WallLine[] walls
