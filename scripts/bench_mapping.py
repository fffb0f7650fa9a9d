#!/usr/bin/env python3
"""The mapping benchmark (issue 16): per site, one drive mapped with build_map from the plan's
walls alone, the learned map scored against the world (map_quality: precision, recall, error of
the edges seen from 1-4 m), then a second, different run localized on the learned map, side by
side with the same run on the exact map and on a hand-surveyed map (make_map: 2 cm survey noise,
10 % of the edges missing, 5 % spurious, seed 1: what a user measuring by hand gets).

The walls come from a plan image, as a user's would: the site's map exported with map_to_plan
(map_server format, 0.02 m per cell) and read back with plan_to_map (no edges).

A benchmark, not a test: it prints a table, or with --json one JSON object per run, one per line.
    scripts/bench_mapping.py [--json] [--bags DIR] [--build build]
Bags missing from DIR/<site>/<scenario>.bag are rendered with simulate first (a few minutes each).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))

# site, mapped drive, its start, second run, its start
RUNS = [
    ("mmw4f", "hallway_people", "1.0,1.0,0", "hallway_fast", "1.0,1.0,0"),
    ("mmw4f", "rectangle_person", "11.1,0.65,0", "hallway_people", "1.0,1.0,0"),
    ("office_l", "l_corridor_people", "1.0,0.9,0", "short", "1.0,0.9,0"),
    ("twin_wings", "loop_people", "1.0,1.0,0", "known_fast", "1.0,1.0,0"),
    # Built after the mapping run's constants were set (other materials, dimmer light).
    ("t_hall", "map_drive", "1.0,1.1,0", "second_run", "14.5,1.1,3.14159265"),
]


def run(cmd, **kw):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if r.returncode != 0:
        sys.exit("bench_mapping: %s failed (%d):\n%s" % (" ".join(cmd), r.returncode,
                                                        r.stderr[-2000:]))
    return r.stdout


def evaluate(tools, bag):
    out = run([os.path.join(tools, "evaluate"), "--bag", bag, "--json"])
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--bags", default=None, help="bag cache [BUILD/bench_mapping]")
    ap.add_argument("--build", default="build")
    ap.add_argument("--site", action="append", help="only these sites (repeatable)")
    a = ap.parse_args()
    build = a.build if os.path.isabs(a.build) else os.path.join(ROOT, a.build)
    tools = os.path.join(build, "devel", "lib", "edgeloc")
    bags = a.bags or os.path.join(build, "bench_mapping")
    work = os.path.join(bags, "runs")
    os.makedirs(work, exist_ok=True)
    calib = os.path.join(ROOT, "calib", "b21")
    params = os.path.join(ROOT, "launch", "params")
    common = ["--calib", calib, "--params", params]

    def bag(site, scen):
        p = os.path.join(bags, site, scen + ".bag")
        if not os.path.exists(p):
            os.makedirs(os.path.dirname(p), exist_ok=True)
            print("bench_mapping: rendering %s/%s" % (site, scen), file=sys.stderr)
            run([os.path.join(tools, "simulate"), "--world",
                 os.path.join(ROOT, "maps", site, "world.yaml"), "--scenario",
                 os.path.join(ROOT, "maps", site, "scenarios", scen + ".yaml"), "--calib", calib,
                 "--out", p + ".part", "--quiet"])
            os.rename(p + ".part", p)
        return p

    if not a.json:
        print("%-34s %5s %6s %6s %6s %7s %6s | %-12s %17s %17s %17s" % (
            "mapped drive", "edges", "prec%", "rec%", "medcm", "pathcm", "rt_x",
            "second run", "learned mean/max", "exact mean/max", "surveyed mean/max"))
    for site, scen, start, test, tstart in RUNS:
        if a.site and site not in a.site:
            continue
        tag = "%s_%s" % (site, scen)
        d = os.path.join(work, tag)
        os.makedirs(d, exist_ok=True)
        exact = os.path.join(ROOT, "maps", site, "map.yaml")
        world = os.path.join(ROOT, "maps", site, "world.yaml")
        # The plan image and its walls.
        run([os.path.join(tools, "map_to_plan"), "--map", exact, "--out",
             os.path.join(d, "plan", "plan.yaml"), "--resolution", "0.02"])
        walls = os.path.join(d, "walls.yaml")
        run([os.path.join(tools, "plan_to_map"), "--plan", os.path.join(d, "plan", "plan.yaml"),
             "--out", walls])
        # The mapping run (raw bag: the perception step included in the timing).
        learned = os.path.join(d, "learned.yaml")
        perc = os.path.join(d, "perception.bag")
        t0 = time.time()
        bm = json.loads(run([os.path.join(tools, "build_map"), "--bag", bag(site, scen), "--walls",
                             walls, "--initial", start, "--out", learned, "--keep-perception",
                             perc, "--png", os.path.join(d, "learned.png"), "--quiet",
                             "--json"] + common))
        build_s = time.time() - t0
        mq = json.loads(run([os.path.join(tools, "map_quality"), "--map", learned, "--truth",
                             world, "--bag", perc, "--json"]))
        # The surveyed map.
        surveyed = os.path.join(d, "surveyed.yaml")
        run([os.path.join(tools, "make_map"), "--world", world, "--out", surveyed,
             "--survey-noise", "0.02", "--missing", "0.1", "--extra", "0.05", "--seed", "1"])
        second = {}
        for name, m in (("learned", learned), ("exact", exact), ("surveyed", surveyed)):
            out = os.path.join(d, "%s_on_%s.bag" % (test, name))
            run([os.path.join(tools, "localize_bag"), "--bag", bag(site, test), "--out", out,
                 "--map", m, "--initial", tstart, "--quiet"] + common)
            second[name] = evaluate(tools, out)
        row = {
            "site": site, "mapped": scen, "second_run": test,
            "edges": bm["edges"], "keyframes": bm["keyframes"],
            "path_error_mean_m": bm["path_error_mean_m"],
            "path_error_max_m": bm["path_error_max_m"], "odom_scale": bm["odom_scale"],
            "build_map_s": round(build_s, 2), "drive_s": bm["drive_s"],
            "realtime_factor": round(bm["drive_s"] / max(build_s, 1e-9), 1),
            "precision": mq["precision"], "recall": mq["recall"],
            "seen_true_edges": mq["seen_truth_edges"],
            "error_median_m": mq["error_median_m"], "error_max_m": mq["error_max_m"],
        }
        for name, e in second.items():
            row[name] = {k: e.get(k) for k in ("mean_position_error_m", "max_position_error_m",
                                                "mean_heading_error_deg", "lost_cycles")}
        if a.json:
            print(json.dumps(row), flush=True)
            continue

        def mm(n):
            e = row[n]
            return "%5.1f/%5.1f cm L%d" % (100 * e["mean_position_error_m"],
                                           100 * e["max_position_error_m"], e["lost_cycles"] or 0)
        print("%-34s %5d %6.1f %6.1f %6.2f %7.2f %6.1f | %-12s %17s %17s %17s" % (
            site + "/" + scen, row["edges"], 100 * row["precision"], 100 * row["recall"],
            100 * row["error_median_m"], 100 * row["path_error_mean_m"], row["realtime_factor"],
            test, mm("learned"), mm("exact"), mm("surveyed")), flush=True)
    if not a.json:
        print("prec/rec: map_quality against the world (edges seen from 1-4 m); medcm: median "
              "edge error; pathcm: mean keyframe path error; rt_x: build_map (perception "
              "included) speed over real time; Ln: lost cycles of the second run")


if __name__ == "__main__":
    main()
