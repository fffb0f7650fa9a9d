#!/usr/bin/python3
"""Scores the vanishing-point heading observations of a result bag (localize_bag's output, or a
recording of /edgeloc/heading with /ground_truth/pose) against the true heading modulo the
Manhattan axes (thesis Tables 1-3): the fraction of frames with a valid heading, the mean and
max absolute error of the valid ones, and per true heading (rounded to 1 deg) for heading sweeps.

usage: heading_report.py RESULT.bag [--json]
"""
import bisect
import json
import math
import sys

import rosbag


def yaw(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


def manhattan(a):
    q = math.pi / 2
    r = math.fmod(a, q)
    if r > q / 2:
        r -= q
    if r <= -q / 2:
        r += q
    return r


def main():
    if "-h" in sys.argv[1:] or "--help" in sys.argv[1:]:
        print(__doc__)
        return 0
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    unknown = [a for a in sys.argv[1:] if a.startswith("-") and a != "--json"]
    if len(args) != 1 or unknown:
        sys.stderr.write(__doc__ + "\nheading_report: expected one RESULT.bag"
                         + (f" (unknown option {unknown[0]})" if unknown else "") + "\n")
        return 2
    try:
        bag = rosbag.Bag(args[0])
    except Exception as e:  # rosbag raises several types for unreadable files
        sys.stderr.write(f"heading_report: {args[0]}: cannot read the bag ({e})\n")
        return 1
    truth_t, truth_yaw, heads = [], [], []
    for topic, m, _ in bag.read_messages(topics=["/ground_truth/pose", "/edgeloc/heading"]):
        if topic == "/ground_truth/pose":
            truth_t.append(m.header.stamp.to_sec())
            truth_yaw.append(yaw(m.pose.orientation))
        else:
            heads.append(m)
    if not truth_t or not heads:
        sys.stderr.write("heading_report: the bag needs /ground_truth/pose and /edgeloc/heading "
                         "(run localize_bag on a simulated bag)\n")
        return 1
    order = sorted(range(len(truth_t)), key=lambda i: truth_t[i])
    truth_t = [truth_t[i] for i in order]
    truth_yaw = [truth_yaw[i] for i in order]
    errors, per = [], {}
    for h in heads:
        t = h.header.stamp.to_sec()
        i = bisect.bisect_left(truth_t, t)
        if i >= len(truth_t) or abs(truth_t[i] - t) > 0.06:
            if i == 0 or abs(truth_t[i - 1] - t) > 0.06:
                continue
            i -= 1
        true_yaw = truth_yaw[i]
        key = round(math.degrees(true_yaw))
        per.setdefault(key, [0, 0, []])
        per[key][0] += 1
        if not h.valid:
            continue
        e = abs(math.degrees(manhattan(h.heading - true_yaw)))
        errors.append(e)
        per[key][1] += 1
        per[key][2].append(e)
    n = sum(v[0] for v in per.values())
    out = {
        "frames": n,
        "valid_fraction": len(errors) / n if n else 0.0,
        "mean_abs_error_deg": sum(errors) / len(errors) if errors else None,
        "max_abs_error_deg": max(errors) if errors else None,
        "per_heading": {str(k): {"frames": v[0], "valid": v[1],
                                 "mean_abs_error_deg": (sum(v[2]) / len(v[2])) if v[2] else None}
                        for k, v in sorted(per.items())},
    }
    if "--json" in sys.argv:
        print(json.dumps(out))
        return 0
    print("true heading [deg]  frames  valid  mean |error| [deg]")
    for k, v in sorted(per.items()):
        m = f"{sum(v[2]) / len(v[2]):.3f}" if v[2] else "-"
        print(f"{k:18d}  {v[0]:6d}  {v[1]:5d}  {m:>18}")
    if errors:
        print(f"{n} frames, {100 * len(errors) / n:.0f} % valid; mean |error| "
              f"{out['mean_abs_error_deg']:.3f} deg, max {out['max_abs_error_deg']:.3f} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
