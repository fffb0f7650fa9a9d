#!/usr/bin/env python3
"""Stereo precision and recall by cause (issue 15, item 4): the local edge maps of each run scored
against the world's true vertical edges (eval_perception), with and without the scenario's
people, broken down by what the edges and the false points are.

Per run (site/scenario): localize_bag --perception-only on the rendered bag and on the same
scenario rendered without its `people:` list (same seed, path and odometry), then eval_perception
--csv --images (each visible true edge's contrast in the left image, trueEdgeImageContrast).
  - overall precision / recall (1-4 m) / median error at 1.75-2.25 m, with and without people,
    and what people cost;
  - false points by cause (with people): on a person (within --person-radius of a walking
    person's floor position, from the scenario), near a true edge (10-25 cm: a range error or a
    second point of one edge), far from every true edge;
  - recall and precision by the true edge's source kind (door_frame, pillar, notice_board...;
    a false point counts against the source of its nearest true edge within 25 cm);
  - recall by the true edge's image contrast (< 8, 8-16, >= 16 grey levels: about Canny's
    25 / 50 after the 1 px smoothing) and precision by the points' own contrast;
  - recall, precision and median error by range.

A benchmark, not a test (not in make test); it takes about 2-4 minutes per bag, plus the renders
without people (a few minutes each, once; kept in --work).
    scripts/bench_stereo_causes.py [--json] [--bags DIR] [--site S] [--work DIR] [--params DIR]
Bags: DIR/<site>/<scenario>.bag (rendered with simulate when missing, into --work).
"""
import argparse
import bisect
import csv
import json
import math
import os
import statistics
import subprocess
import sys

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
EPOCH = 1700000000.0  # simulate: bag time of scenario time 0

# site, scenario, start pose (the scenario's start), role
RUNS = [
    ("mmw4f", "hallway_people", "1.0,1.0,0", "tuned on"),
    ("office_l", "l_corridor_people", "1.0,0.9,0", "tuned on"),
    ("mmw4f", "rectangle_person", "11.1,0.65,0", "held out"),
    ("twin_wings", "loop_people", "1.0,1.0,0", "held out"),
    # Built after the stereo's constants were set: other materials, dimmer light.
    ("t_hall", "map_drive", "1.0,1.1,0", "held out"),
]
CONTRAST_BINS = [("<8", 0, 8), ("8-16", 8, 16), (">=16", 16, 1e9)]
RANGE_BINS = [("1-2m", 1, 2), ("2-3m", 2, 3), ("3-4m", 3, 4)]
NEAR_EDGE = 0.25  # a false point within this of a true edge is "near" it [m]
CROWDED_PX = 3.0  # a visible edge this near another in the image is one image edge [px]
HIDDEN_BY_PERSON = 0.3  # a sight line passing this near a person's floor position is hidden [m]


def log(msg):
    print("bench_stereo_causes: " + msg, file=sys.stderr, flush=True)


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit("bench_stereo_causes: %s failed (%d):\n%s" % (" ".join(cmd), r.returncode,
                                                              r.stderr[-2000:]))
    return r.stdout


# --- walking people, as src/sim/people.cpp personStateAt ------------------------------------
def person_at(p, t):
    pts = [tuple(q) for q in p["path"]]
    if p.get("loop", False):
        pts.append(pts[0])
    cum = [0.0]
    for i in range(1, len(pts)):
        cum.append(cum[-1] + math.dist(pts[i], pts[i - 1]))
    L = cum[-1]
    walked = max(0.0, t - p.get("start_time", 0.0)) * p.get("speed", 1.0)
    if p.get("loop", False):
        s = math.fmod(walked, L)
    else:
        m = math.fmod(walked, 2 * L)
        s = 2 * L - m if m > L else m
    i = 1
    while i + 1 < len(pts) and cum[i] < s:
        i += 1
    f = (s - cum[i - 1]) / max(1e-12, cum[i] - cum[i - 1])
    return (pts[i - 1][0] + f * (pts[i][0] - pts[i - 1][0]),
            pts[i - 1][1] + f * (pts[i][1] - pts[i - 1][1]))


def seg_dist(p, a, b):
    """Distance from p to the segment a-b (2D)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    L2 = dx * dx + dy * dy
    t = 0.0 if L2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / L2))
    return math.dist(p, (a[0] + t * dx, a[1] + t * dy))


def ratio(a, b):
    return a / b if b else float("nan")


def median(xs):
    return statistics.median(xs) if xs else float("nan")


def analyse(csv_path, people, person_radius):
    """Per-cause figures from eval_perception's CSV (one row per match, false point, missed
    edge). Recall counts the edges at 1-4 m, as eval_perception does."""
    rows = list(csv.DictReader(open(csv_path)))
    out = {}
    frames = {}
    for r in rows:
        frames.setdefault(r["stamp"], []).append(r)
    matched_edges = {st: {r["edge"] for r in rs if r["kind"] == "match"} for st, rs in
                     frames.items()}
    # Causes of the missed sightings (first that applies) and of the false points.
    miss_causes = {"hidden by a person": 0, "crowded in the image (< %g px)" % CROWDED_PX: 0,
                   "contrast < 8": 0, "contrast 8-16": 0, "contrast >= 16": 0}
    sep_vis = sep_hit = 0
    src_vis, src_hit, src_pts, src_ok = {}, {}, {}, {}
    con_vis, con_hit = [0] * 3, [0] * 3
    pcon_pts, pcon_ok = [0] * 3, [0] * 3
    rng_vis, rng_hit, rng_pts, rng_ok = [0] * 3, [0] * 3, [0] * 3, [0] * 3
    rng_err = [[] for _ in RANGE_BINS]
    false_people = false_near = false_far = false_dup = 0
    unknown_contrast = 0

    def cbin(c):
        for k, (_, lo, hi) in enumerate(CONTRAST_BINS):
            if lo <= c < hi:
                return k
        return None

    def rbin(r):
        for k, (_, lo, hi) in enumerate(RANGE_BINS):
            if lo <= r < hi or (k == len(RANGE_BINS) - 1 and r == hi):
                return k
        return None

    for r in rows:
        kind = r["kind"]
        rng = float(r["range"])
        if kind in ("match", "missed") and int(r["edge"]) >= 0 and 1.0 <= rng <= 4.0:
            src = r["source"]
            hit = kind == "match"
            u = float(r["u"])
            crowded = any(abs(u - float(o["u"])) < CROWDED_PX for o in frames[r["stamp"]]
                          if o is not r and o["kind"] != "false" and o["edge"] != r["edge"])
            if not crowded:
                sep_vis += 1
                sep_hit += hit
            if not hit:
                t = float(r["stamp"]) - EPOCH
                cam = (float(r["cam_x"]), float(r["cam_y"]))
                e = (float(r["x"]), float(r["y"]))
                c = r["edge_contrast"]
                if any(seg_dist(person_at(p, t), cam, e) <= HIDDEN_BY_PERSON for p in people):
                    miss_causes["hidden by a person"] += 1
                elif crowded:
                    miss_causes["crowded in the image (< %g px)" % CROWDED_PX] += 1
                elif c != "" and float(c) < 8:
                    miss_causes["contrast < 8"] += 1
                elif c != "" and float(c) < 16:
                    miss_causes["contrast 8-16"] += 1
                else:
                    miss_causes["contrast >= 16"] += 1
            src_vis[src] = src_vis.get(src, 0) + 1
            src_hit[src] = src_hit.get(src, 0) + hit
            if r["edge_contrast"] != "":
                k = cbin(float(r["edge_contrast"]))
                con_vis[k] += 1
                con_hit[k] += hit
            else:
                unknown_contrast += 1
            k = rbin(rng)
            rng_vis[k] += 1
            rng_hit[k] += hit
        if kind == "missed":
            continue
        # a point: matched or false
        ok = kind == "match"
        k = cbin(float(r["contrast"]))
        pcon_pts[k] += 1
        pcon_ok[k] += ok
        k = rbin(rng)
        if k is not None:
            rng_pts[k] += 1
            rng_ok[k] += ok
            if ok:
                rng_err[k].append(float(r["error"]))
        if ok:
            src = r["source"] or "unmapped furniture"
            src_pts[src] = src_pts.get(src, 0) + 1
            src_ok[src] = src_ok.get(src, 0) + 1
            continue
        x, y, t = float(r["x"]), float(r["y"]), float(r["stamp"]) - EPOCH
        on_person = any(math.dist((x, y), person_at(p, t)) <= person_radius for p in people)
        near = r["near_dist"] != "" and float(r["near_dist"]) <= NEAR_EDGE
        if on_person:
            false_people += 1
        elif near and r["near_edge"] in matched_edges[r["stamp"]]:
            false_dup += 1
        elif near:
            false_near += 1
        else:
            false_far += 1
        if near and not on_person:
            s = r["near_source"]
            src_pts[s] = src_pts.get(s, 0) + 1
    points = sum(pcon_pts)
    out["false_points"] = {"total": false_people + false_dup + false_near + false_far,
                           "on_people": false_people, "second_on_matched_edge": false_dup,
                           "near_unmatched_edge": false_near, "far": false_far,
                           "points": points}
    out["missed_by_cause"] = miss_causes
    out["recall_separable"] = ratio(sep_hit, sep_vis)
    out["separable_visible"] = sep_vis
    out["precision_lost_to_people"] = ratio(false_people, points)
    out["by_source"] = {s: {"visible": src_vis.get(s, 0),
                            "recall": ratio(src_hit.get(s, 0), src_vis.get(s, 0)),
                            "points": src_pts.get(s, 0),
                            "precision": ratio(src_ok.get(s, 0), src_pts.get(s, 0))}
                        for s in sorted(set(src_vis) | set(src_pts))}
    out["by_contrast"] = {name: {"visible": con_vis[k], "recall": ratio(con_hit[k], con_vis[k]),
                                 "points": pcon_pts[k],
                                 "precision": ratio(pcon_ok[k], pcon_pts[k])}
                          for k, (name, _, _) in enumerate(CONTRAST_BINS)}
    out["visible_without_contrast"] = unknown_contrast
    out["by_range"] = {name: {"visible": rng_vis[k], "recall": ratio(rng_hit[k], rng_vis[k]),
                              "points": rng_pts[k], "precision": ratio(rng_ok[k], rng_pts[k]),
                              "median_error_m": median(rng_err[k])}
                       for k, (name, _, _) in enumerate(RANGE_BINS)}
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", action="store_true", help="one JSON object per run, one a line")
    ap.add_argument("--bags", default=None,
                    help="rendered bags DIR/<site>/<scenario>.bag [WORK]; missing ones are "
                         "rendered into WORK")
    ap.add_argument("--work", default=None,
                    help="renders without people, result bags and CSVs [BUILD/bench_stereo]")
    ap.add_argument("--build", default="build")
    ap.add_argument("--params", default=None, help="parameter directory [launch/params]")
    ap.add_argument("--site", action="append", help="only these sites (repeatable)")
    ap.add_argument("--scenario", action="append", help="only these scenarios (repeatable)")
    ap.add_argument("--no-people-runs", action="store_true",
                    help="skip the renders and runs without people")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse the result bags (and scores) already in WORK (same --params "
                         "and build!)")
    ap.add_argument("--tag", default="", help="suffix of the result files in WORK")
    ap.add_argument("--person-radius", type=float, default=0.5,
                    help="a false point this near a person's floor position is theirs [m]")
    a = ap.parse_args()
    build = a.build if os.path.isabs(a.build) else os.path.join(ROOT, a.build)
    tools = os.path.join(build, "devel", "lib", "edgeloc")
    work = a.work or os.path.join(build, "bench_stereo")
    bags = a.bags or work
    os.makedirs(work, exist_ok=True)
    calib = os.path.join(ROOT, "calib", "b21")
    params = a.params or os.path.join(ROOT, "launch", "params")

    def render(site, scen_yaml, out):
        if os.path.exists(out):
            return out
        os.makedirs(os.path.dirname(out), exist_ok=True)
        log("rendering %s" % out)
        run([os.path.join(tools, "simulate"), "--world",
             os.path.join(ROOT, "maps", site, "world.yaml"), "--scenario", scen_yaml, "--calib",
             calib, "--out", out + ".part", "--quiet"])
        os.rename(out + ".part", out)
        return out

    def score(site, bag, name, start):
        res = os.path.join(work, "%s%s.res.bag" % (name, a.tag))
        out_csv = os.path.join(work, "%s%s.csv" % (name, a.tag))
        out_json = os.path.join(work, "%s%s.json" % (name, a.tag))
        world = os.path.join(ROOT, "maps", site, "world.yaml")
        if not (a.reuse and os.path.exists(res)):
            log("replaying %s" % name)
            run([os.path.join(tools, "localize_bag"), "--bag", bag, "--out", res + ".part",
                 "--calib", calib, "--params", params, "--map",
                 os.path.join(ROOT, "maps", site, "map.yaml"), "--initial", start,
                 "--perception-only", "--quiet"])
            os.rename(res + ".part", res)
        if not (a.reuse and os.path.exists(out_json)):
            log("scoring %s" % name)
            j = run([os.path.join(tools, "eval_perception"), "--bag", res, "--world", world,
                     "--calib", calib, "--csv", out_csv, "--images", bag, "--json"])
            open(out_json, "w").write(j)
        return json.load(open(out_json)), out_csv

    results = []
    for site, scen, start, role in RUNS:
        if a.site and site not in a.site:
            continue
        if a.scenario and scen not in a.scenario:
            continue
        scen_path = os.path.join(ROOT, "maps", site, "scenarios", scen + ".yaml")
        spec = yaml.safe_load(open(scen_path))
        people = spec.get("people") or []
        bag = os.path.join(bags, site, scen + ".bag")
        if not os.path.exists(bag):
            bag = render(site, scen_path, os.path.join(work, site, scen + ".bag"))
        j, c = score(site, bag, "%s_%s" % (site, scen), start)
        r = {"site": site, "scenario": scen, "role": role, "people": len(people),
             "params": os.path.relpath(params, ROOT) if params.startswith(ROOT) else params,
             "frames": j["frames"], "points_per_frame": ratio(j["points"], j["frames"]),
             "precision": j["precision"], "recall": j["recall"],
             "median_error_2m_m": j["median_error_2m_m"], "median_error_m": j["median_error_m"],
             "recall_isolated": j["recall_isolated"]}
        r.update(analyse(c, people, a.person_radius))
        if people and not a.no_people_runs:
            text = open(scen_path).read()
            cut = text.find("\npeople:")
            np_yaml = os.path.join(work, "scenarios", "%s_%s_nopeople.yaml" % (site, scen))
            os.makedirs(os.path.dirname(np_yaml), exist_ok=True)
            if not os.path.exists(np_yaml):
                open(np_yaml, "w").write(text[:cut + 1])
            np_bag = render(site, np_yaml, os.path.join(work, site, scen + "_nopeople.bag"))
            jn, cn = score(site, np_bag, "%s_%s_nopeople" % (site, scen), start)
            rn = analyse(cn, [], a.person_radius)
            r["without_people"] = {
                "precision": jn["precision"], "recall": jn["recall"],
                "median_error_2m_m": jn["median_error_2m_m"],
                "points_per_frame": ratio(jn["points"], jn["frames"]),
                "false_points": rn["false_points"], "by_source": rn["by_source"],
                "missed_by_cause": rn["missed_by_cause"],
                "recall_separable": rn["recall_separable"],
                "by_contrast": rn["by_contrast"], "by_range": rn["by_range"]}
            r["people_cost_precision"] = jn["precision"] - j["precision"]
            r["people_cost_recall"] = jn["recall"] - j["recall"]
        results.append(r)
        if a.json:
            print(json.dumps(r), flush=True)
    if not a.json:
        print_tables(results)


def pct(v):
    return "   -  " if v is None or (isinstance(v, float) and math.isnan(v)) else "%5.1f%%" % (
        100 * v)


def cm(v):
    return "  -  " if v is None or (isinstance(v, float) and math.isnan(v)) else "%4.2f" % (
        100 * v)


def print_tables(results):
    print("Overall (precision / recall 1-4 m / median error at 2 m [cm]); people's cost = "
          "without - with")
    print("%-30s %-9s %7s %7s %5s | %7s %7s %5s | %6s %6s | %s" % (
        "run", "role", "prec", "recall", "2m", "prec-np", "rec-np", "2m-np", "dP", "dR",
        "false: people / 2nd point / near / far"))
    for r in results:
        w = r.get("without_people", {})
        f = r["false_points"]
        print("%-30s %-9s %7s %7s %5s | %7s %7s %5s | %6s %6s | %d / %d / %d / %d of %d" % (
            r["site"] + " " + r["scenario"], r["role"], pct(r["precision"]), pct(r["recall"]),
            cm(r["median_error_2m_m"]), pct(w.get("precision")), pct(w.get("recall")),
            cm(w.get("median_error_2m_m")), pct(r.get("people_cost_precision")),
            pct(r.get("people_cost_recall")), f["on_people"], f["second_on_matched_edge"],
            f["near_unmatched_edge"], f["far"], f["points"]))
    print("\nMissed sightings by cause (first that applies), with people; recall of the "
          "separable edges (none within %g px in the image)" % CROWDED_PX)
    for r in results:
        m = r["missed_by_cause"]
        tot = sum(m.values()) or 1
        print("%-30s %s | separable %s" % (
            r["site"] + " " + r["scenario"],
            "; ".join("%s %d (%.0f%%)" % (k, v, 100.0 * v / tot) for k, v in m.items()),
            pct(r["recall_separable"])))
    print("\nBy image contrast of the true edge (recall) and of the point (precision), "
          "with people; [without]")
    print("%-30s %s" % ("run", "   ".join("%-27s" % ("contrast " + n) for n, _, _ in
                                          CONTRAST_BINS)))
    for r in results:
        w = r.get("without_people", {}).get("by_contrast", {})
        cells = []
        for n, _, _ in CONTRAST_BINS:
            b = r["by_contrast"][n]
            cells.append("R %s [%s] of %5d, P %s" % (pct(b["recall"]),
                                                     pct(w.get(n, {}).get("recall")),
                                                     b["visible"], pct(b["precision"])))
        print("%-30s %s" % (r["site"] + " " + r["scenario"], " | ".join(cells)))
    print("\nBy range (with people): recall, precision, median error [cm]")
    for r in results:
        cells = ["%s R %s P %s %s" % (n, pct(r["by_range"][n]["recall"]),
                                      pct(r["by_range"][n]["precision"]),
                                      cm(r["by_range"][n]["median_error_m"]))
                 for n, _, _ in RANGE_BINS]
        print("%-30s %s" % (r["site"] + " " + r["scenario"], " | ".join(cells)))
    print("\nBy source of the true edge (with people): recall of the visible (share of the "
          "sightings), precision")
    for r in results:
        tot = sum(b["visible"] for b in r["by_source"].values()) or 1
        cells = ["%s %s (%2.0f%%) P %s" % (s, pct(b["recall"]).strip(), 100.0 * b["visible"] / tot,
                                          pct(b["precision"]).strip())
                 for s, b in sorted(r["by_source"].items(), key=lambda kv: -kv[1]["visible"])
                 if b["visible"] or b["points"]]
        print("%s %s:\n    %s" % (r["site"], r["scenario"], "; ".join(cells)))


if __name__ == "__main__":
    main()
