#!/usr/bin/env python3
"""Writes a fault bag for the live-fault rostests (issue 13) from a recorded or simulated bag:
the same messages with one fault put in, optionally cut to the first --end seconds.

Faults (times in seconds from the bag's first message):
  late_cameras     no /stereo/... message before --start (the robot drives meanwhile)
  late_tf          no odom -> base_link on /tf before --start
  inf_odom         odom -> base_link with y = inf in [--start, --start + --duration)
  nan_initialpose  /initialpose with a NaN position at --start, a NaN orientation 1 s later and
                   a NaN covariance 2 s later (frame map)
  dead_camera      no /stereo/right/... message in [--start, --start + --duration)
  none             only the cut (the looped-bag test plays it with rosbag play --loop)

usage: fault_bag.py --in BAG --out BAG --fault KIND [--start S] [--duration D] [--end E]
Run with /usr/bin/python3 (python3-rosbag).
"""
import argparse
import math
import os
import sys

import rosbag
from geometry_msgs.msg import PoseWithCovarianceStamped
import rospy

FAULTS = ("late_cameras", "late_tf", "inf_odom", "nan_initialpose", "dead_camera", "none")


def is_odom_tf(tr, odom, base):
    return tr.header.frame_id.lstrip("/") == odom and tr.child_frame_id.lstrip("/") == base


def initial_pose(stamp, what):
    m = PoseWithCovarianceStamped()
    m.header.stamp = stamp
    m.header.frame_id = "map"
    m.pose.pose.position.x, m.pose.pose.position.y = 1.0, 1.0
    m.pose.pose.orientation.w = 1.0
    cov = [0.0] * 36
    cov[0] = cov[7] = 0.0625
    cov[35] = 0.01
    if what == "position":
        m.pose.pose.position.x = float("nan")
    elif what == "orientation":
        m.pose.pose.orientation.z = m.pose.pose.orientation.w = float("nan")
    else:
        cov[0] = float("nan")
    m.pose.covariance = cov
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--in", dest="inp", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--fault", required=True, choices=FAULTS)
    ap.add_argument("--start", type=float, default=0.0)
    ap.add_argument("--duration", type=float, default=0.0)
    ap.add_argument("--end", type=float, default=None, help="cut after this many seconds")
    ap.add_argument("--odom-frame", default="odom")
    ap.add_argument("--base-frame", default="base_link")
    a = ap.parse_args()
    for k in ("start", "duration", "end"):
        v = getattr(a, k)
        if v is not None and not (math.isfinite(v) and v >= 0):
            sys.exit(f"fault_bag: --{k} must be a finite number >= 0, got {v}")
    if not os.path.isfile(a.inp):
        sys.exit(f"fault_bag: {a.inp}: no such bag (render it first: cmake --build build --target tests)")
    tmp = a.out + ".tmp"
    try:
        src = rosbag.Bag(a.inp)
    except Exception as e:  # noqa: BLE001 - rosbag raises several kinds
        sys.exit(f"fault_bag: {a.inp}: cannot read the bag ({e}); try rosbag reindex {a.inp}")
    t0 = src.get_start_time()
    t_start, t_stop = t0 + a.start, t0 + a.start + a.duration
    end = rospy.Time.from_sec(t0 + a.end) if a.end is not None else None
    counts = {"written": 0, "dropped": 0, "changed": 0, "added": 0}
    try:
        comp = rosbag.Compression.LZ4
        out = rosbag.Bag(tmp, "w", compression=comp)
    except Exception:  # noqa: BLE001 - no roslz4: uncompressed
        out = rosbag.Bag(tmp, "w")
    pending = []
    if a.fault == "nan_initialpose":
        for i, what in enumerate(("position", "orientation", "covariance")):
            st = rospy.Time.from_sec(t_start + i)
            pending.append((st, initial_pose(st, what)))
    with src, out:
        for topic, m, t in src.read_messages(end_time=end):
            while pending and pending[0][0] <= t:
                st, pm = pending.pop(0)
                out.write("/initialpose", pm, st)
                counts["added"] += 1
            ts = t.to_sec()
            if a.fault == "late_cameras" and topic.startswith("/stereo/") and ts < t_start:
                counts["dropped"] += 1
                continue
            if a.fault == "dead_camera" and topic.startswith("/stereo/right/") and \
                    t_start <= ts < t_stop:
                counts["dropped"] += 1
                continue
            if topic == "/tf" and a.fault in ("late_tf", "inf_odom"):
                keep = []
                for tr in m.transforms:
                    if not is_odom_tf(tr, a.odom_frame, a.base_frame):
                        keep.append(tr)
                        continue
                    st = tr.header.stamp.to_sec()
                    if a.fault == "late_tf" and st < t_start:
                        counts["dropped"] += 1
                        continue
                    if a.fault == "inf_odom" and t_start <= st < t_stop:
                        tr.transform.translation.y = float("inf")
                        counts["changed"] += 1
                    keep.append(tr)
                if not keep:
                    continue
                m.transforms = keep
            out.write(topic, m, t)
            counts["written"] += 1
    if counts["dropped"] + counts["changed"] + counts["added"] == 0 and a.fault != "none":
        os.remove(tmp)
        sys.exit(f"fault_bag: {a.inp}: the fault {a.fault} at {a.start} s changed nothing "
                 f"(check the topics, frames and times)")
    os.replace(tmp, a.out)
    print(f"fault_bag: {a.out}: {a.fault} from {a.start} s for {a.duration} s: "
          f"{counts['written']} written, {counts['dropped']} dropped, {counts['changed']} "
          f"changed, {counts['added']} added")


if __name__ == "__main__":
    main()
