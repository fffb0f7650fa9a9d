#!/usr/bin/env python3
"""rosbag play, started once the nodes under test are up (the rostests' player).

A fixed `rosbag play -d SEC` races the stack's start: on a loaded machine (tests side by side,
other work) the nodelets may still be loading their map when the bag starts, and a run with a
known start then anchors its launch-parameter pose on the odometry of a later time, 15 cm off.
This waits (polling the master) until every --publisher topic has a publisher and every
--subscriber topic a subscriber, then runs rosbag's play with the remaining arguments, in this
process (the node keeps its name). After --timeout seconds it plays anyway and says so: the test
then fails or passes on what it sees, as before.

usage (a launch file's node): play_when_ready.py [--publisher TOPIC]... [--subscriber TOPIC]...
        [--timeout SEC] -- ROSBAG_PLAY_ARGS...
"""
import argparse
import os
import sys
import time


def main():
    argv = sys.argv[1:]
    ours, play = (argv[: argv.index("--")], argv[argv.index("--") + 1 :]) if "--" in argv else (argv, [])
    # roslaunch appends __name:= and __log:= remappings: they belong to rosbag play.
    remaps = [a for a in ours if a.startswith("__") or ":=" in a]
    ours = [a for a in ours if a not in remaps]
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--publisher", action="append", default=[], help="wait for a publisher of TOPIC")
    p.add_argument("--subscriber", action="append", default=[], help="wait for a subscriber of TOPIC")
    p.add_argument("--timeout", type=float, default=120.0, help="play anyway after SEC (wall time)")
    a = p.parse_args(ours)

    import rosgraph
    import roslib.packages

    master = rosgraph.Master("/play_when_ready")
    start = time.monotonic()
    missing = a.publisher + a.subscriber
    while time.monotonic() - start < a.timeout:
        try:
            pubs, subs, _ = master.getSystemState()
        except Exception:  # the master is starting
            time.sleep(0.1)
            continue
        pubs = {t for t, nodes in pubs if nodes}
        subs = {t for t, nodes in subs if nodes}
        missing = [t for t in a.publisher if t not in pubs] + [t for t in a.subscriber if t not in subs]
        if not missing:
            break
        time.sleep(0.1)
    waited = time.monotonic() - start
    if missing:
        print(f"play_when_ready: still missing after {waited:.0f} s: {' '.join(missing)}; playing",
              file=sys.stderr)
    play_exe = roslib.packages.find_node("rosbag", "play")
    if not play_exe:
        sys.exit("play_when_ready: rosbag's play not found")
    sys.stdout.flush()
    os.execv(play_exe[0], [play_exe[0]] + play + remaps)


if __name__ == "__main__":
    main()
