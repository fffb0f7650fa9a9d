#!/usr/bin/python3
"""Keyboard tele-operation of a B21 and its PTU-46 (the thesis' tele-operation interface, A.5).

Publishes geometry_msgs/Twist on ~cmd_vel (default /b21/cmd_vel, the rflex b21 node) and
sensor_msgs/JointState position commands on ~ptu_cmd (default /ptu/cmd, the ptu46 node).
Keys: w/x faster/slower forward, a/d turn left/right, s stop; j/l pan left/right, i/k tilt
up/down, c centre the head; q quit. Params: ~max_speed [m/s] (0.3), ~max_turn [rad/s] (0.5),
~speed_step (0.05), ~turn_step (0.1), ~ptu_step [rad] (0.1).
"""
import select
import sys
import termios
import tty

import rospy
from geometry_msgs.msg import Twist
from sensor_msgs.msg import JointState


def clamp(v, lo, hi):
    return max(lo, min(hi, v))


def main():
    # A ROS node: its settings are private parameters (~name), not options; --help needs no master.
    if "-h" in sys.argv[1:] or "--help" in sys.argv[1:]:
        print("usage: rosrun edgeloc teleop_keyboard.py [_param:=value ...]\n\n" + __doc__)
        return 0
    rospy.init_node("teleop_keyboard")
    max_speed = rospy.get_param("~max_speed", 0.3)
    max_turn = rospy.get_param("~max_turn", 0.5)
    speed_step = rospy.get_param("~speed_step", 0.05)
    turn_step = rospy.get_param("~turn_step", 0.1)
    ptu_step = rospy.get_param("~ptu_step", 0.1)
    vel_pub = rospy.Publisher(rospy.get_param("~cmd_vel", "/b21/cmd_vel"), Twist, queue_size=1)
    ptu_pub = rospy.Publisher(rospy.get_param("~ptu_cmd", "/ptu/cmd"), JointState, queue_size=1)
    if not sys.stdin.isatty():
        rospy.logfatal("teleop_keyboard needs a terminal: run it with launch-prefix or in its own "
                       "terminal (roslaunch edgeloc teleop_record.launch opens one)")
        return 1
    print(__doc__)
    speed, turn, pan, tilt = 0.0, 0.0, 0.0, 0.0
    old = termios.tcgetattr(sys.stdin)
    try:
        tty.setcbreak(sys.stdin.fileno())
        rate = rospy.Rate(10)
        while not rospy.is_shutdown():
            if select.select([sys.stdin], [], [], 0)[0]:
                k = sys.stdin.read(1)
                if k == "q":
                    break
                speed += {"w": speed_step, "x": -speed_step}.get(k, 0.0)
                turn += {"a": turn_step, "d": -turn_step}.get(k, 0.0)
                pan += {"j": ptu_step, "l": -ptu_step}.get(k, 0.0)
                tilt += {"k": ptu_step, "i": -ptu_step}.get(k, 0.0)
                if k == "s":
                    speed, turn = 0.0, 0.0
                if k == "c":
                    pan, tilt = 0.0, 0.0
                speed = clamp(speed, -max_speed, max_speed)
                turn = clamp(turn, -max_turn, max_turn)
                pan, tilt = clamp(pan, -2.7, 2.7), clamp(tilt, -0.8, 0.5)
                if k in "jlikc":
                    cmd = JointState(name=["ptu_pan", "ptu_tilt"], position=[pan, tilt])
                    cmd.header.stamp = rospy.Time.now()
                    ptu_pub.publish(cmd)
                sys.stdout.write(f"\rspeed {speed:+.2f} m/s  turn {turn:+.2f} rad/s  "
                                 f"pan {pan:+.2f}  tilt {tilt:+.2f} rad   ")
                sys.stdout.flush()
            t = Twist()
            t.linear.x, t.angular.z = speed, turn
            vel_pub.publish(t)
            rate.sleep()
    finally:
        termios.tcsetattr(sys.stdin, termios.TCSADRAIN, old)
        vel_pub.publish(Twist())
    return 0


if __name__ == "__main__":
    sys.exit(main())
