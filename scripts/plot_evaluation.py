#!/usr/bin/python3
"""Plots the per-cycle rows of `rosrun edgeloc evaluate --csv-out rows.csv`.

Left: odometry error and localized error [m] against distance travelled [m] (the thesis' Fig. of
Table 4). Right: the top view of the true, odometry and estimated paths, optionally over the walls
and edges of a global map (maps/<site>/map.yaml).

    /usr/bin/python3 scripts/plot_evaluation.py rows.csv --out evaluation.png \
        [--map maps/mmw4f/map.yaml] [--title "23 m hallway"]

Runs headless (matplotlib Agg backend).
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            need = {"distance", "truth_x", "truth_y", "est_x", "est_y", "position_error"}
            missing = need - set(reader.fieldnames or [])
            if missing:
                sys.exit("%s: not an evaluate --csv-out file (missing columns %s)"
                         % (path, ", ".join(sorted(missing))))
            rows = list(reader)
    except OSError as e:
        sys.exit("%s: cannot read: %s" % (path, e))
    if not rows:
        sys.exit("%s: no rows" % path)
    return rows


def num(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else math.nan


def read_map(path):
    try:
        import yaml
    except ImportError:
        sys.exit("--map needs python3-yaml")
    try:
        with open(path) as f:
            m = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        sys.exit("%s: cannot read the map: %s" % (path, e))
    if not isinstance(m, dict) or "walls" not in m or "edges" not in m:
        sys.exit("%s: not a global map (needs 'edges' and 'walls')" % path)
    walls = [(w["a"], w["b"]) for w in (m["walls"] or [])]
    edges = [e["p"] if isinstance(e, dict) else e for e in (m["edges"] or [])]
    return walls, edges


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rows", help="CSV from evaluate --csv-out")
    ap.add_argument("--out", default="evaluation.png", help="PNG to write")
    ap.add_argument("--map", help="map.yaml whose walls and edges are drawn under the paths")
    ap.add_argument("--title", default="", help="figure title")
    args = ap.parse_args()

    rows = read_rows(args.rows)
    d = [num(r, "distance") for r in rows]
    loc = [num(r, "position_error") for r in rows]
    odo = [num(r, "odom_position_error") for r in rows]
    has_odo = any(not math.isnan(v) for v in odo)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5))
    if has_odo:
        ax1.plot(d, odo, "-", color="tab:red", label="odometry error")
    ax1.plot(d, loc, "-", color="tab:blue", label="localized error")
    ax1.set_xlabel("distance travelled [m]")
    ax1.set_ylabel("position error [m]")
    ax1.grid(True, alpha=0.4)
    ax1.legend()
    ax1.set_ylim(bottom=0)

    if args.map:
        walls, edges = read_map(args.map)
        for a, b in walls:
            ax2.plot([a[0], b[0]], [a[1], b[1]], "-", color="0.3", lw=1)
        if edges:
            ax2.plot([p[0] for p in edges], [p[1] for p in edges], ".", color="0.5", ms=3,
                     label="map edges")
    ax2.plot([num(r, "truth_x") for r in rows], [num(r, "truth_y") for r in rows], "-",
             color="k", label="ground truth")
    if has_odo:
        ax2.plot([num(r, "odom_x") for r in rows], [num(r, "odom_y") for r in rows], "--",
                 color="tab:red", label="odometry")
    ax2.plot([num(r, "est_x") for r in rows], [num(r, "est_y") for r in rows], ".",
             color="tab:blue", ms=4, label="estimate")
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("y [m]")
    ax2.grid(True, alpha=0.4)
    ax2.legend(loc="best", fontsize=8)
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    try:
        fig.savefig(args.out, dpi=110)
    except OSError as e:
        sys.exit("%s: cannot write: %s" % (args.out, e))
    print("plot_evaluation: wrote %s (%d cycles)" % (args.out, len(rows)))


if __name__ == "__main__":
    main()
