#!/usr/bin/python3
"""Accumulates geometry_msgs/PoseStamped (e.g. /ground_truth/pose from a bag) into a nav_msgs/Path
for rviz. Params: ~input (default /ground_truth/pose), ~output (/ground_truth/path),
~min_spacing [m] (0.05)."""
import math

import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path


def main():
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
