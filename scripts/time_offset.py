#!/usr/bin/env python3
"""Whether a localizer's error is a time offset: its poses against the ground truth shifted in time.

    /usr/bin/python3 scripts/time_offset.py RESULT.bag [RESULT.bag ...] [--shifts -0.1,0,0.1]

RESULT.bag is a bag with /edgeloc/pose and /ground_truth/pose (localize_bag --out writes both).
For each time shift dt [s] the ground truth is interpolated at each pose's stamp + dt, and the
mean along-track difference (along the true heading, + ahead) and the mean position error [cm]
are printed. A stamp offset shows as the same along-track offset for runs at the same speed; a
bias from the scene differs between runs (docs/benchmarks.md, "Robustness matrix").
"""
import argparse
import bisect
import math
import sys


def yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def read(path):
    import rosbag
    truth, poses = [], []
    with rosbag.Bag(path) as b:
        for topic, m, _ in b.read_messages(topics=["/ground_truth/pose", "/edgeloc/pose"]):
            t = m.header.stamp.to_sec()
            if topic == "/ground_truth/pose":
                truth.append((t, m.pose.position.x, m.pose.position.y, yaw(m.pose.orientation)))
            else:
                poses.append((t, m.pose.pose.position.x, m.pose.pose.position.y))
    truth.sort()
    return truth, poses


def offsets(truth, poses, dt):
    ts = [g[0] for g in truth]
    along, err = [], []
    for t, x, y in poses:
        tq = t + dt
        i = bisect.bisect_left(ts, tq)
        if i == 0 or i >= len(truth):
            continue  # outside the ground truth: not extrapolated
        a, b = truth[i - 1], truth[i]
        f = (tq - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
        gx, gy = a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])
        dx, dy = x - gx, y - gy
        along.append(math.cos(a[3]) * dx + math.sin(a[3]) * dy)
        err.append(math.hypot(dx, dy))
    if not along:
        return None
    return 100.0 * sum(along) / len(along), 100.0 * sum(err) / len(err), len(along)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bags", nargs="+")
    ap.add_argument("--shifts", default="-0.1,-0.05,0,0.05,0.1,0.15,0.2",
                    help="time shifts of the ground truth [s], comma-separated")
    a = ap.parse_args()
    try:
        shifts = [float(s) for s in a.shifts.split(",")]
    except ValueError:
        print(f"time_offset.py: --shifts '{a.shifts}' is not a comma-separated list of seconds",
              file=sys.stderr)
        return 2
    status = 0
    for path in a.bags:
        try:
            truth, poses = read(path)
        except Exception as e:  # rosbag raises its own types for a bad file
            print(f"time_offset.py: {path}: cannot read the bag ({e})", file=sys.stderr)
            status = 1
            continue
        if len(truth) < 2 or not poses:
            print(f"time_offset.py: {path}: needs /ground_truth/pose and /edgeloc/pose "
                  f"({len(truth)} and {len(poses)} messages): is it a localize_bag result?",
                  file=sys.stderr)
            status = 1
            continue
        print(path)
        for dt in shifts:
            r = offsets(truth, poses, dt)
            if r is None:
                print(f"  dt {dt:+.2f} s: no pose inside the ground truth")
            else:
                print(f"  dt {dt:+.2f} s: along-track {r[0]:+.2f} cm, mean error {r[1]:.2f} cm "
                      f"({r[2]} poses)")
    return status


if __name__ == "__main__":
    sys.exit(main())
