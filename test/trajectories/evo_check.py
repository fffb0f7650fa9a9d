#!/usr/bin/python3
"""evaluate --tum-out against evo (issue 18, docs/trajectories.md): a synthetic planar run (ground
truth, a noisy estimate, a drifting odometry, written as CSV) is scored by `evaluate`, its TUM
files by `evo_ape` (no alignment), and the mean / RMS / max position errors and the mean / max
heading errors must agree to 1e-5. Skipped when evo is not installed (`make evo`).

usage: evo_check.py --bin DIR --evo-venv DIR --work DIR [--xml FILE]
"""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import xml.sax.saxutils as sx


def write_csv(path, rows):
    with open(path, "w") as f:
        f.write("t,x,y,theta\n")
        for r in rows:
            f.write("%.9f,%.9f,%.9f,%.9f\n" % r)


def evo_stats(exe, args, env):
    p = subprocess.run([exe] + args, capture_output=True, text=True, env=env, timeout=300)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join([exe] + args)} exited {p.returncode}: {p.stderr[-500:]}")
    return {k: float(v) for k, v in re.findall(r"^\s*(max|mean|rmse|median|min)\s+([-\d.e+]+)",
                                               p.stdout, re.M)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--evo-venv", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--xml")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    evo_ape = os.path.join(a.evo_venv, "bin", "evo_ape")
    errors, skipped = [], None
    if not os.path.exists(evo_ape):
        skipped = f"evo is not installed in {a.evo_venv} (make evo)"
    else:
        rnd = random.Random(18)
        truth, est, odom = [], [], []
        t0 = 1700000000.0
        for i in range(400):  # 40 s at 10 Hz: a 0.2 m/s drive with a slow turn
            t = t0 + 0.1 * i
            th = 0.01 * i
            x, y = 2.0 + 0.02 * i * math.cos(th / 2), 1.0 + 0.02 * i * math.sin(th / 2)
            truth.append((t, x, y, th))
            est.append((t + 0.05, x + rnd.gauss(0, 0.02), y + rnd.gauss(0, 0.02),
                        th + rnd.gauss(0, 0.005)))
            odom.append((t, 1.01 * (x - 2.0), 0.98 * (y - 1.0), 1.02 * th))
        write_csv(os.path.join(a.work, "truth.csv"), truth)
        write_csv(os.path.join(a.work, "est.csv"), est)
        write_csv(os.path.join(a.work, "odom.csv"), odom)
        prefix = os.path.join(a.work, "synthetic")
        p = subprocess.run([os.path.join(a.bin, "evaluate"), "--truth-csv",
                            os.path.join(a.work, "truth.csv"), "--estimate-csv",
                            os.path.join(a.work, "est.csv"), "--odom-csv",
                            os.path.join(a.work, "odom.csv"), "--json", "--tum-out", prefix],
                           capture_output=True, text=True, timeout=120)
        if p.returncode != 0:
            errors.append(f"evaluate exited {p.returncode}: {p.stderr[-500:]}")
        else:
            ev = json.loads(p.stdout)
            env = dict(os.environ, MPLBACKEND="Agg")
            pos = evo_stats(evo_ape, ["tum", prefix + "_truth.tum", prefix + "_estimate.tum"], env)
            ang = evo_stats(evo_ape, ["tum", prefix + "_truth.tum", prefix + "_estimate.tum",
                                      "--pose_relation", "angle_deg"], env)
            pairs = [("mean_position_error_m", pos.get("mean")),
                     ("rms_position_error_m", pos.get("rmse")),
                     ("max_position_error_m", pos.get("max")),
                     ("mean_heading_error_deg", ang.get("mean")),
                     ("max_heading_error_deg", ang.get("max"))]
            for key, evo in pairs:
                print(f"{key}: evaluate {ev[key]:.6f}, evo {evo}")
                if evo is None or abs(ev[key] - evo) > 1e-5:
                    errors.append(f"{key}: evaluate {ev[key]} but evo_ape {evo}")
            if ev["cycles"] < 390:
                errors.append(f"evaluate compared only {ev['cycles']} cycles of 400")
    status = "skipped" if skipped else ("FAILED" if errors else "ok")
    print(f"{status} evo_reproduces_evaluate" + "".join("\n    " + e for e in errors)
          + (f" ({skipped})" if skipped else ""))
    if a.xml:
        body = (f"<skipped message={sx.quoteattr(skipped)}/>" if skipped else
                (f"<failure message={sx.quoteattr(errors[0][:200])}>"
                 f"{sx.escape(chr(10).join(errors))}</failure>" if errors else ""))
        os.makedirs(os.path.dirname(os.path.abspath(a.xml)), exist_ok=True)
        with open(a.xml, "w") as f:
            f.write('<?xml version="1.0" encoding="utf-8"?>\n<testsuite name="trajectories" '
                    f'tests="1" failures="{1 if errors else 0}" skipped="{1 if skipped else 0}" '
                    f'errors="0">\n  <testcase classname="trajectories" name="evo_reproduces_evaluate">'
                    f"{body}</testcase>\n</testsuite>\n")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
