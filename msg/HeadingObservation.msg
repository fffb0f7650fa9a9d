# Heading of the robot from the vanishing point of the along-corridor lines (thesis eq. 3, 4).
# header.stamp: the image time; header.frame_id: the camera's optical frame the lines came from.
std_msgs/Header header
# Heading of base_link relative to the nearest Manhattan axis of the view [rad], in (-pi/4, pi/4].
float64 heading
# Variance of heading [rad^2].
float64 variance
# Roll and pitch of the camera relative to gravity, from the vertical vanishing point [rad].
float64 camera_roll
float64 camera_pitch
# Lines that support the estimate.
uint32 supporting_lines
# False when the evidence is too weak (people filling the view, too few edges): heading is then 0.
bool valid
