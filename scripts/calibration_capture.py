#!/usr/bin/python3
"""Captures calibration data on a B21 (thesis A.5) from a live camera or a played bag: saves
left (and right) images of a still pattern and, for the wheel-eye calibration, the pan-tilt angles
of each station in the pose file that `calibrate_wheel_eye --pan-tilt` reads.

A station is saved when the pattern is in view (OpenCV's detector finds the board), the pan-tilt
unit has been still for ~still_time s and it moved by at least ~min_motion rad since the last
station (or ~min_interval s passed, for intrinsics with a hand-held board).

Params: ~out_dir, ~pattern (chessboard|circles), ~size (9x6), ~still_time [s] (0.5),
~min_motion [rad] (0.05), ~min_interval [s] (2.0), ~max_stations (30), ~stereo (false).
Topics: left/image, right/image (sensor_msgs/Image, mono8/bgr8), /ptu/state (JointState).
"""
import os
import sys

import cv2
import message_filters
import numpy as np
import rospy
from cv_bridge import CvBridge
from sensor_msgs.msg import Image, JointState


class Capture:
    def __init__(self):
        self.out = os.path.expanduser(rospy.get_param("~out_dir", "~/edgeloc_calibration"))
        self.pattern = rospy.get_param("~pattern", "chessboard")
        cols, rows = (int(v) for v in str(rospy.get_param("~size", "9x6")).lower().split("x"))
        self.size = (cols, rows)
        self.still_time = rospy.get_param("~still_time", 0.5)
        self.min_motion = rospy.get_param("~min_motion", 0.05)
        self.min_interval = rospy.get_param("~min_interval", 2.0)
        self.max_stations = rospy.get_param("~max_stations", 30)
        self.stereo = rospy.get_param("~stereo", False)
        if self.pattern not in ("chessboard", "circles"):
            raise ValueError(f"~pattern must be chessboard or circles, not '{self.pattern}'")
        os.makedirs(self.out, exist_ok=True)
        self.bridge = CvBridge()
        self.pan = self.tilt = None
        self.last_move = rospy.Time(0)
        self.saved = []  # (pan, tilt, time)
        self.poses = open(os.path.join(self.out, "stations.txt"), "w")
        self.poses.write("# image  pan [rad]  tilt [rad]  (calibrate_wheel_eye --pan-tilt)\n")
        rospy.Subscriber("/ptu/state", JointState, self.on_joints, queue_size=20)
        if self.stereo:
            subs = [message_filters.Subscriber(t, Image) for t in ("left/image", "right/image")]
            sync = message_filters.ApproximateTimeSynchronizer(subs, 5, 0.02)
            sync.registerCallback(self.on_images)
        else:
            rospy.Subscriber("left/image", Image, self.on_images, queue_size=2, buff_size=2 ** 24)
        rospy.loginfo("calibration_capture: saving stations to %s (pattern %s %dx%d)", self.out,
                      self.pattern, *self.size)

    def on_joints(self, m):
        d = dict(zip(m.name, m.position))
        pan, tilt = d.get("ptu_pan", 0.0), d.get("ptu_tilt", 0.0)
        if self.pan is None or abs(pan - self.pan) > 1e-3 or abs(tilt - self.tilt) > 1e-3:
            self.last_move = m.header.stamp
        self.pan, self.tilt = pan, tilt

    def found(self, grey):
        if self.pattern == "chessboard":
            ok, _ = cv2.findChessboardCorners(grey, self.size, cv2.CALIB_CB_FAST_CHECK)
        else:
            ok, _ = cv2.findCirclesGrid(grey, self.size, flags=cv2.CALIB_CB_SYMMETRIC_GRID)
        return ok

    def on_images(self, left, right=None):
        if len(self.saved) >= self.max_stations:
            return
        t = left.header.stamp
        pan = self.pan if self.pan is not None else 0.0
        tilt = self.tilt if self.tilt is not None else 0.0
        if self.pan is not None and (t - self.last_move).to_sec() < self.still_time:
            return
        if self.saved:
            lp, lt, ltime = self.saved[-1]
            moved = max(abs(pan - lp), abs(tilt - lt))
            if moved < self.min_motion and (t - ltime).to_sec() < self.min_interval:
                return
        grey = self.bridge.imgmsg_to_cv2(left, "mono8")
        if not self.found(grey):
            return
        n = len(self.saved) + 1
        cv2.imwrite(os.path.join(self.out, f"left{n:02d}.png"), grey)
        if right is not None:
            cv2.imwrite(os.path.join(self.out, f"right{n:02d}.png"),
                        self.bridge.imgmsg_to_cv2(right, "mono8"))
        self.poses.write(f"left{n:02d}.png {pan:.6f} {tilt:.6f}\n")
        self.poses.flush()
        self.saved.append((pan, tilt, t))
        rospy.loginfo("calibration_capture: station %d saved (pan %.3f, tilt %.3f rad)", n, pan, tilt)


def main():
    # A ROS node: its settings are private parameters (~name), not options; --help needs no master.
    if "-h" in sys.argv[1:] or "--help" in sys.argv[1:]:
        print("usage: rosrun edgeloc calibration_capture.py [_param:=value ...]\n\n" + __doc__)
        return 0
    rospy.init_node("calibration_capture")
    try:
        Capture()
    except ValueError as e:
        rospy.logfatal("calibration_capture: %s", e)
        return 1
    rospy.spin()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
