#!/usr/bin/env python3
"""The robustness matrix (issue 14): each effect of a real camera, calibration, base and map alone
at a realistic and at a harsh level, then all realistic effects together and all harsh ones
together, on the hallway with people, the office corridor and a kidnap.

    /usr/bin/python3 scripts/bench_robustness.py [--json] [--out DIR] [--runs hallway,office,kidnap]
        [--effects noise,exposure,...] [--levels realistic,harsh] [--max-frames N] [--jobs N]
        [--keep] [--list]

Per cell it renders the scenario with the effect (simulate; scenario keys of docs/simulator.md,
a calibration directory with lens distortion, or a surveyed map from make_map), replays it
(localize_bag), and prints mean / max position error [cm], mean / max heading error [deg], lost
cycles (error > 0.3 m), seconds of wrong pose while tracking (> 0.5 m), poses outside their own 3
sigma [%], the cycles in the ambiguous and lost states, and the local maps' precision and
recall (eval_perception). Results are kept in DIR (default build/robustness) and a cell whose
metrics exist is not run again (delete DIR/<run>/<cell> to redo it). Run from the repository
root after `make build`; figures and the command are in docs/benchmarks.md.
"""
import argparse
import copy
import json
import os
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

RUNS = {
    "hallway": ("mmw4f", "hallway_people"),
    "office": ("office_l", "l_corridor_people"),
    "kidnap": ("mmw4f", "kidnap"),
}

# Light switched at fixed times: a bank of lights off at 20 s, back on at 45 s.
LIGHT_REAL = [{"time": 20.0, "factor": 0.6}, {"time": 45.0, "factor": 1.0 / 0.6}]
LIGHT_HARSH = [{"time": 20.0, "factor": 0.2}, {"time": 45.0, "factor": 5.0}]


def bumps(every, forward, yaw_deg, first=20.0, until=1200.0):
    out, t = [], first
    while t < until:
        out.append({"time": t, "forward": forward, "yaw_deg": yaw_deg})
        t += every
    return out


# Each effect: for each level, what changes. "sensor"/"calibration_error"/"odometry" are merged
# into the scenario's keys, "distortion" makes a calibration directory with that plumb_bob
# (k1, k2), "map" are make_map options for a surveyed map instead of the site's map.yaml.
EFFECTS = {
    "noise": {  # shot and read noise (EMVA 1288) instead of the flat Gaussian
        "realistic": {"sensor": {"noise_sigma": 0.0, "electrons_per_dn": 45.0, "read_noise_e": 30.0}},
        "harsh": {"sensor": {"noise_sigma": 0.0, "electrons_per_dn": 10.0, "read_noise_e": 60.0}},
    },
    "exposure": {  # auto-exposure with a light switched off and on
        "realistic": {"sensor": {"exposure_jitter": 0.0, "auto_exposure": True,
                                 "light_events": LIGHT_REAL}},
        "harsh": {"sensor": {"exposure_jitter": 0.0, "auto_exposure": True, "ae_rate": 0.1,
                             "light_events": LIGHT_HARSH}},
    },
    "motion_blur": {  # the camera's motion over a 10 ms / 30 ms exposure
        "realistic": {"sensor": {"motion_blur": True, "exposure_time": 0.010,
                                 "exposure_ref": 0.010}},
        "harsh": {"sensor": {"motion_blur": True, "exposure_time": 0.030, "exposure_ref": 0.030}},
    },
    "vignetting": {
        "realistic": {"sensor": {"vignetting": 0.3}},
        "harsh": {"sensor": {"vignetting": 0.6}},
    },
    "distortion": {  # raw images distorted, rectified at replay from camera_info
        "realistic": {"distortion": [-0.28, 0.08]},
        "harsh": {"distortion": [-0.45, 0.20]},
    },
    "stereo_sync": {  # right camera's response offset and trigger jitter
        "realistic": {"sensor": {"right_gain_offset": 0.03, "sync_jitter": 0.001}},
        "harsh": {"sensor": {"right_gain_offset": 0.15, "sync_jitter": 0.010}},
    },
    "drops": {
        "realistic": {"sensor": {"drop_rate": 0.005}},
        "harsh": {"sensor": {"drop_rate": 0.10}},
    },
    "calibration": {  # the replay's calibration is not the true one
        "realistic": {"calibration_error": {"baseline_rel": 0.005, "head_yaw_deg": 0.3}},
        "harsh": {"calibration_error": {"baseline_rel": 0.02, "focal_rel": 0.01, "cx_px": 2.0,
                                        "head_yaw_deg": 1.0, "head_pitch_deg": 1.0,
                                        "head_roll_deg": 0.5}},
    },
    "odometry": {  # one-sided wheel radius error and bumps, on top of the scenario's slips
        "realistic": {"odometry": {"wheel_radius_error": 0.001, "bumps": bumps(40.0, 0.01, 1.0)}},
        "harsh": {"odometry": {"wheel_radius_error": 0.005, "slip_rate": 0.1, "slip_max": 0.05,
                               "slip_yaw_max_deg": 3.0, "bumps": bumps(20.0, 0.03, 5.0)}},
    },
    "map": {  # a surveyed map: noise, missing and spurious edges (issue 12's)
        "realistic": {"map": ["--survey-noise", "0.02", "--missing", "0.10", "--extra", "0.05"]},
        "harsh": {"map": ["--survey-noise", "0.03", "--missing", "0.20", "--extra", "0.15"]},
    },
}
SENSOR_EFFECTS = ["noise", "exposure", "motion_blur", "vignetting", "distortion", "stereo_sync",
                  "drops"]


def merge(dst, src):
    for k, v in src.items():
        if isinstance(v, dict) and isinstance(dst.get(k), dict):
            merge(dst[k], v)
        else:
            dst[k] = copy.deepcopy(v)
    return dst


def combined(level):
    """Every effect's overlay at one level in one (the realistic sensor preset for 'realistic')."""
    out = {}
    for name in EFFECTS:
        merge(out, EFFECTS[name][level])
    if level == "realistic":
        # The preset (docs/simulator.md) rather than the sum of the single rows: the same values
        # plus the optics' blur, as `simulate --realistic` uses them.
        out["sensor"] = merge({"preset": "realistic"}, {"light_events": LIGHT_REAL})
    return out


def cells(effects, levels):
    out = [("baseline", None)]
    for e in effects:
        for lv in levels:
            out.append(("%s_%s" % (e, lv), EFFECTS[e][lv]))
    for lv in levels:
        out.append(("all_%s" % lv, combined(lv)))
    return out


def run(cmd, log):
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=f, text=True)
        f.write(r.stdout)
    if r.returncode != 0:
        raise RuntimeError("%s failed (exit %d), log %s" % (os.path.basename(cmd[0]), r.returncode,
                                                            log))
    return r.stdout


def write_calib(src, dst, k12):
    os.makedirs(dst, exist_ok=True)
    for name in ("left.yaml", "right.yaml", "head.yaml"):
        with open(os.path.join(src, name)) as f:
            d = yaml.safe_load(f)
        if name != "head.yaml":
            d["distortion_model"] = "plumb_bob"
            d["distortion_coefficients"] = {"rows": 1, "cols": 5,
                                            "data": [k12[0], k12[1], 0.0, 0.0, 0.0]}
        with open(os.path.join(dst, name), "w") as f:
            yaml.safe_dump(d, f, default_flow_style=None, sort_keys=False)


def one_cell(args, run_name, cell, overlay):
    site, scen = RUNS[run_name]
    d = os.path.join(args.out, run_name + ("_f%d" % args.max_frames if args.max_frames else ""), cell)
    metrics_path = os.path.join(d, "metrics.json")
    if os.path.exists(metrics_path):
        with open(metrics_path) as f:
            return json.load(f)
    os.makedirs(d, exist_ok=True)
    log = os.path.join(d, "log.txt")
    b = lambda t: os.path.join(args.bin, t)  # noqa: E731
    with open(os.path.join("maps", site, "scenarios", scen + ".yaml")) as f:
        sc = yaml.safe_load(f)
    overlay = overlay or {}
    for key in ("sensor", "calibration_error", "odometry"):
        if key in overlay:
            sc[key] = merge(sc.get(key) or {}, overlay[key])
    if "sensor" in sc and sc["sensor"].get("preset"):
        # A preset must come first; keys of the shipped scenario are not carried over it.
        sc["sensor"] = merge({"preset": sc["sensor"]["preset"]},
                             {k: v for k, v in overlay["sensor"].items() if k != "preset"})
    scen_path = os.path.join(d, "scenario.yaml")
    with open(scen_path, "w") as f:
        yaml.safe_dump(sc, f, default_flow_style=None, sort_keys=False)
    calib = args.calib
    if "distortion" in overlay:
        calib = os.path.join(d, "calib")
        write_calib(args.calib, calib, overlay["distortion"])
    map_path = os.path.join("maps", site, "map.yaml")
    if "map" in overlay:
        map_path = os.path.join(d, "map.yaml")
        run([b("make_map"), "--world", os.path.join("maps", site, "world.yaml"), "--out", map_path,
             "--seed", "1"] + overlay["map"], log)
    sim_bag, res_bag = os.path.join(d, "sim.bag"), os.path.join(d, "res.bag")
    t0 = time.time()
    cmd = [b("simulate"), "--world", os.path.join("maps", site, "world.yaml"), "--scenario",
           scen_path, "--out", sim_bag, "--calib", calib, "--quiet"]
    if args.max_frames:
        cmd += ["--max-frames", str(args.max_frames)]
    run(cmd, log)
    t_sim = time.time() - t0
    start = sc["start"]
    initial = "%g,%g,%g" % (start["x"], start["y"], start.get("theta_deg", 0.0) * 3.141592653589793
                            / 180.0)
    cmd = [b("localize_bag"), "--bag", sim_bag, "--out", res_bag, "--map", map_path, "--calib",
           calib, "--params", args.params, "--quiet"]
    if sc.get("start_known", True):
        cmd += ["--initial", initial]
    t0 = time.time()
    run(cmd, log)
    t_loc = time.time() - t0
    ev = json.loads(run([b("evaluate"), "--bag", res_bag, "--json"], log))
    integ = json.loads(run([b("bench_integrity"), "--score", res_bag, "--json"], log))
    perc = json.loads(run([b("eval_perception"), "--bag", res_bag, "--world",
                           os.path.join("maps", site, "world.yaml"), "--json"], log))
    m = {
        "run": run_name, "cell": cell, "site": site, "scenario": scen,
        "max_frames": args.max_frames,
        "cycles": ev["cycles"],
        "mean_cm": 100 * ev["mean_position_error_m"], "max_cm": 100 * ev["max_position_error_m"],
        "mean_heading_deg": ev["mean_heading_error_deg"],
        "max_heading_deg": ev["max_heading_error_deg"], "lost_cycles": ev["lost_cycles"],
        "wrong_pose_s": integ["wrong_pose_s"], "wrong_commits": integ["wrong_commits"],
        "outside_3sigma_pct": 100 * integ["fraction_outside_3sigma"],
        "ambiguous_cycles": integ["ambiguous_cycles"],
        "lost_state_cycles": integ["lost_state_cycles"],
        "precision": perc["precision"], "recall": perc["recall"],
        "median_2m_cm": 100 * perc["median_error_2m_m"],
        "simulate_s": round(t_sim, 1), "localize_s": round(t_loc, 1),
    }
    with open(metrics_path, "w") as f:
        json.dump(m, f)
    if not args.keep:
        for p in (sim_bag, res_bag):
            if os.path.exists(p):
                os.remove(p)
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default="hallway,office,kidnap")
    ap.add_argument("--effects", default=",".join(EFFECTS))
    ap.add_argument("--levels", default="realistic,harsh")
    ap.add_argument("--cells", default="", help="only these cells (e.g. baseline,all_realistic)")
    ap.add_argument("--out", default="build/robustness")
    ap.add_argument("--bin", default="build/devel/lib/edgeloc")
    ap.add_argument("--calib", default="calib/b21")
    ap.add_argument("--params", default="launch/params")
    ap.add_argument("--max-frames", type=int, default=0, help="render only the first N frames")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--keep", action="store_true", help="keep the rendered and result bags")
    ap.add_argument("--list", action="store_true", help="print the cells and exit")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    runs = [r for r in a.runs.split(",") if r]
    effects = [e for e in a.effects.split(",") if e]
    levels = [lv for lv in a.levels.split(",") if lv]
    for r in runs:
        if r not in RUNS:
            sys.exit("bench_robustness: unknown run '%s' (expected %s)" % (r, ", ".join(RUNS)))
    for e in effects:
        if e not in EFFECTS:
            sys.exit("bench_robustness: unknown effect '%s' (expected %s)" % (e, ", ".join(EFFECTS)))
    for lv in levels:
        if lv not in ("realistic", "harsh"):
            sys.exit("bench_robustness: unknown level '%s' (realistic, harsh)" % lv)
    for t in ("simulate", "localize_bag", "evaluate", "eval_perception", "bench_integrity",
              "make_map"):
        if not os.access(os.path.join(a.bin, t), os.X_OK):
            sys.exit("bench_robustness: no %s in %s (run `make build` first, or give --bin)"
                     % (t, a.bin))
    todo = [(r, c, o) for r in runs for c, o in cells(effects, levels)]
    if a.cells:
        keep = set(a.cells.split(","))
        todo = [t for t in todo if t[1] in keep]
    if a.list:
        for r, c, o in todo:
            print(r, c, json.dumps(o or {}))
        return 0
    results, failed = [], []

    def job(t):
        try:
            m = one_cell(a, *t)
            print("bench_robustness: %s %s: mean %.1f cm, max %.1f cm, lost %d" %
                  (t[0], t[1], m["mean_cm"], m["max_cm"], m["lost_cycles"]), file=sys.stderr)
            return m
        except Exception as e:  # one failed cell is reported, the others still run
            failed.append({"run": t[0], "cell": t[1], "error": str(e)})
            print("bench_robustness: %s %s FAILED: %s" % (t[0], t[1], e), file=sys.stderr)
            return None

    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        for m in ex.map(job, todo):
            if m:
                results.append(m)
    if a.json:
        print(json.dumps({"cells": results, "failed": failed, "max_frames": a.max_frames}))
        return 1 if failed else 0
    cols = ["mean_cm", "max_cm", "mean_heading_deg", "max_heading_deg", "lost_cycles",
            "wrong_pose_s", "outside_3sigma_pct", "ambiguous_cycles", "lost_state_cycles",
            "precision", "recall"]
    head = ["mean cm", "max cm", "hdg mean", "hdg max", "lost", "wrong s", "out 3s %", "ambig",
            "lost st", "prec", "recall"]
    print("| run | cell | " + " | ".join(head) + " |")
    print("|---|---|" + "---|" * len(head))
    for m in results:
        vals = []
        for c in cols:
            v = m[c]
            if c in ("precision", "recall"):
                vals.append("%.1f %%" % (100 * v))
            elif isinstance(v, int):
                vals.append(str(v))
            else:
                vals.append("%.2f" % v if "heading" in c else "%.1f" % v)
        print("| %s | %s | %s |" % (m["run"], m["cell"], " | ".join(vals)))
    for f in failed:
        print("FAILED %s %s: %s" % (f["run"], f["cell"], f["error"]))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
