#!/usr/bin/python3
"""Accumulates geometry_msgs/PoseStamped (e.g. /ground_truth/pose from a bag) into a nav_msgs/Path
for rviz. Params: ~input (default /ground_truth/pose), ~output (/ground_truth/path),
~min_spacing [m] (0.05)."""
import math
import sys

import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path


def main():
    # A ROS node: its settings are private parameters (~name), not options; --help needs no master.
    if "-h" in sys.argv[1:] or "--help" in sys.argv[1:]:
        print("usage: rosrun edgeloc pose_to_path.py [_param:=value ...]\n\n" + __doc__)
        return 0
    rospy.init_node("pose_to_path")
    spacing = rospy.get_param("~min_spacing", 0.05)
    pub = rospy.Publisher(rospy.get_param("~output", "/ground_truth/path"), Path, queue_size=1,
                          latch=True)
    path = Path()

    def cb(msg):
        if path.poses:
            last = path.poses[-1].pose.position
            if math.hypot(msg.pose.position.x - last.x, msg.pose.position.y - last.y) < spacing:
                return
        path.header = msg.header
        path.poses.append(msg)
        pub.publish(path)

    rospy.Subscriber(rospy.get_param("~input", "/ground_truth/pose"), PoseStamped, cb, queue_size=50)
    rospy.spin()


if __name__ == "__main__":
    main()
