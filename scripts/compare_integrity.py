#!/usr/bin/env python3
"""Two bench_integrity --json-out files side by side, per scenario over all its map cells.

    /usr/bin/python3 scripts/compare_integrity.py A.json B.json [--names walls,no_walls]

For each scenario: the range over the cells of the mean and the max position error [cm], the
seconds of wrong pose while tracking, wrong commits and false kidnaps (summed), the poses outside
their own 3 sigma beyond carries [%] (max over the cells), the cycles in the lost state (summed),
the kidnap recovery and cover times [s] (max) and the localize_bag CPU per run [s] (mean).
"""
import argparse
import json
import sys


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit("compare_integrity: %s: %s" % (path, e))


def per_scenario(d):
    out = {}
    for sc in d.get("scenario_cells", []):
        out.setdefault(sc["scenario"], []).append(sc["metrics"])
    cpu = {}
    for r in d.get("runs", []):
        cpu.setdefault(r["scenario"], []).append(r.get("cpu_s", 0.0))
    return out, cpu


def rng(vals, scale=1.0, fmt="%.1f"):
    vals = [v * scale for v in vals if v is not None]
    if not vals:
        return "-"
    lo, hi = min(vals), max(vals)
    return (fmt % lo) if abs(hi - lo) < 1e-9 else (fmt + "-" + fmt) % (lo, hi)


def row(ms, cpu):
    g = lambda k: [m.get(k) for m in ms]
    rec = [v for v in g("max_kidnap_recovery_s") if v is not None and v > 0]
    cov = [v for v in g("max_kidnap_cover_s") if v is not None and v > 0]
    return [
        rng(g("mean_position_error_m"), 100),
        rng(g("max_position_error_m"), 100),
        "%.1f" % sum(g("wrong_pose_s")),
        "%d/%d" % (sum(g("wrong_commits")), sum(g("false_kidnaps"))),
        "%.2f" % (100 * max(g("fraction_outside_3sigma_uncarried"))),
        "%d" % sum(g("lost_state_cycles")),
        ("%.1f" % max(rec)) if rec else "-",
        ("%.1f" % max(cov)) if cov else "-",
        ("%.1f" % (sum(cpu) / len(cpu))) if cpu else "-",
    ]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--names", default="A,B")
    args = ap.parse_args()
    names = args.names.split(",")
    if len(names) != 2:
        sys.exit("compare_integrity: --names expects two comma-separated names")
    (sa, ca), (sb, cb) = per_scenario(load(args.a)), per_scenario(load(args.b))
    head = ["mean_cm", "max_cm", "wrong_s", "wcom/fkid", "oxcar_%", "lostst", "kid_rec",
            "kid_cov", "cpu_s"]
    print("| scenario | run | " + " | ".join(head) + " |")
    print("|---|---|" + "---|" * len(head))
    for sc in sorted(set(sa) | set(sb)):
        for name, s, c in ((names[0], sa, ca), (names[1], sb, cb)):
            if sc in s:
                print("| %s | %s | %s |" % (sc, name, " | ".join(row(s[sc], c.get(sc, [])))))


if __name__ == "__main__":
    main()
