#!/usr/bin/env python3
"""The bad-input suite of the offline tools (issue 13): bad bags and files are written here, at
test time, from one small simulated bag, and every tool is run on them with a timeout.

Each case asserts that the tool
  - ends (no hang) without a crash (no signal, no 134 / 139), with the expected exit status
    (non-zero for refused input; 0 or 1 for input that is handled, e.g. stamps going back),
  - prints a message that names the source (the file, topic, option or key) and what is wrong,
  - with --json, prints exactly one JSON object on stdout (with "error" on failure),
  - writes no non-finite pose into a result bag.
One JUnit testcase per case, so scripts/test_summary.py counts them in `N passed, N failed`.

usage: bad_inputs.py --bin DIR --src DIR --work DIR --xml FILE [--data DIR] [--only SUBSTR]
Run with /usr/bin/python3 (python3-rosbag).
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
import xml.sax.saxutils as sx

import rosbag
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from sensor_msgs.msg import CompressedImage, Image
from std_msgs.msg import String

CRASH_CODES = {134, 136, 139, 124}  # abort, SIGFPE, SIGSEGV, timeout(1)


class Case:
    def __init__(self, name, cmd, expect, rc="fail", json_mode=False, cwd=None, check=None,
                 timeout=120):
        self.name, self.cmd, self.expect, self.rc = name, cmd, expect, rc
        self.json_mode, self.cwd, self.check, self.timeout = json_mode, cwd, check, timeout


def read_base(path):
    with rosbag.Bag(path) as b:
        return [(t, m, ts) for t, m, ts in b.read_messages()]


def write_bag(path, msgs):
    with rosbag.Bag(path, "w") as b:
        for t, m, ts in msgs:
            b.write(t, m, ts)
    return path


def derive(base, path, fn):
    """fn(topic, msg, t) -> list of (topic, msg, t) (the message changed, dropped or added)."""
    out = []
    for i, (t, m, ts) in enumerate(base):
        r = fn(t, m, ts, i)
        if r is None:
            out.append((t, m, ts))
        else:
            out.extend(r)
    return write_bag(path, out)


def copy_msg(m):
    c = type(m)()
    buf = __import__("io").BytesIO()
    m.serialize(buf)
    c.deserialize(buf.getvalue())
    return c


def finite_poses(bag_path, topic="/edgeloc/pose"):
    """None when every pose on topic is finite, else a message."""
    if not os.path.exists(bag_path):
        return None
    try:
        with rosbag.Bag(bag_path) as b:
            for _, m, _ in b.read_messages(topics=[topic]):
                p = m.pose.pose
                vals = [p.position.x, p.position.y, p.orientation.z, p.orientation.w] + list(
                    m.pose.covariance)
                if not all(math.isfinite(v) for v in vals):
                    return f"{bag_path}: non-finite pose on {topic}"
            for _, m, _ in b.read_messages(topics=["/tf"]):
                for x in m.transforms:
                    v = x.transform.translation
                    if x.header.frame_id == "map" and not all(
                            math.isfinite(q) for q in (v.x, v.y, v.z)):
                        return f"{bag_path}: non-finite map -> odom"
    except Exception as e:  # an unreadable result bag is a failure of the tool too
        return f"{bag_path}: result bag unreadable: {e}"
    return None


def xml_text(s):
    """Characters XML 1.0 allows (tool output may carry control bytes)."""
    return "".join(ch for ch in s if ch in "\t\n\r" or ord(ch) >= 0x20)


# Runs of a command that the suite needs both to build cases and as a case of its own (a tool's
# --help): command -> (exit status, stdout, stderr, seconds), so that it runs once.
_RUNS = {}


def run_once(cmd, timeout=60):
    key = tuple(cmd)
    if key not in _RUNS:
        t0 = time.time()
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
        _RUNS[key] = (p.returncode, p.stdout.decode(errors="replace"),
                      p.stderr.decode(errors="replace"), time.time() - t0)
    return _RUNS[key]


def run_case(c):
    t0 = time.time()
    if c.cwd is None and tuple(c.cmd) in _RUNS:
        rc, out, err, dt = _RUNS[tuple(c.cmd)]
        t0 -= dt
    else:
        try:
            p = subprocess.run(c.cmd, cwd=c.cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               timeout=c.timeout)
        except subprocess.TimeoutExpired:
            return f"hang: no exit after {c.timeout} s", "", "", time.time() - t0, None
        out = p.stdout.decode(errors="replace")
        err = p.stderr.decode(errors="replace")
        rc = p.returncode
    problems = []
    if rc < 0 or rc in CRASH_CODES:
        problems.append(f"crashed: exit status {rc}")
    elif c.rc == "fail" and rc == 0:
        problems.append("exit status 0 for bad input")
    elif c.rc == "handled" and rc not in (0, 1):
        problems.append(f"exit status {rc} (expected 0 or 1: handled input)")
    elif c.rc == "ok" and rc != 0:
        problems.append(f"exit status {rc} (expected 0)")
    elif isinstance(c.rc, int) and rc != c.rc:
        problems.append(f"exit status {rc}, expected {c.rc}")
    text = out + err
    for e in c.expect:
        alts = e if isinstance(e, (list, tuple)) else [e]
        if not any(a in text for a in alts):
            problems.append("message lacks " + " or ".join(repr(a) for a in alts))
    if c.json_mode:
        try:
            obj = json.loads(out)
            if not isinstance(obj, dict):
                problems.append("--json stdout is not one JSON object")
            elif rc != 0 and "error" not in obj:
                problems.append("--json on failure without an \"error\" key")
            elif rc == 0 and "error" in obj:
                problems.append("--json has \"error\" but the exit status is 0")
        except ValueError as e:
            problems.append(f"--json stdout is not exactly one JSON object ({e}): {out[:300]!r}")
    if c.check and not problems:
        r = c.check(out, err, rc)
        if r:
            problems.append(r)
    return "; ".join(problems), out, err, time.time() - t0, rc


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--src", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--xml", required=True)
    ap.add_argument("--data", default=None)
    ap.add_argument("--only", default=None)
    a = ap.parse_args()
    B, S, W = os.path.abspath(a.bin), os.path.abspath(a.src), os.path.abspath(a.work)
    data = a.data or os.environ.get("EDGELOC_DATA_DIR") or os.path.join(S, "..", "shared", "data")
    shutil.rmtree(W, ignore_errors=True)
    os.makedirs(W)
    J = lambda *p: os.path.join(W, *p)  # noqa: E731
    tool = lambda n: os.path.join(B, n)  # noqa: E731
    mp = os.path.join(S, "maps", "mmw4f", "map.yaml")
    world = os.path.join(S, "maps", "mmw4f", "world.yaml")
    calib = os.path.join(S, "calib", "b21")
    params = os.path.join(S, "launch", "params")
    common = ["--map", mp, "--calib", calib, "--params", params, "--quiet"]

    # The one good input everything is derived from: 30 simulated stereo frames (3 s).
    base_bag = J("base.bag")
    subprocess.run([tool("simulate"), "--world", world, "--scenario",
                    os.path.join(S, "maps", "mmw4f", "scenarios", "short.yaml"), "--calib", calib,
                    "--out", base_bag, "--max-frames", "30", "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    base = read_base(base_bag)
    L, R = "/stereo/left", "/stereo/right"

    def lb(name, bag, expect, extra=None, rc="fail", json_mode=True, check=None, cwd=None,
           args=None):
        out = J(name + "_out.bag")
        cmd = [tool("localize_bag"), "--bag", bag, "--out", out] + (
            common if args is None else args) + (extra or []) + (["--json"] if json_mode else [])

        def chk(o, e, r):
            bad = finite_poses(out)
            if bad:
                return bad
            return check(o, e, r) if check else None
        return Case(name, cmd, expect, rc=rc, json_mode=json_mode, check=chk, cwd=cwd)

    def json_key(key, pred, what):
        def f(o, e, r):
            try:
                v = json.loads(o).get(key)
            except ValueError:
                return "no JSON"
            return None if pred(v) else f"JSON {key} = {v!r}, expected {what}"
        return f

    cases = []
    # --- wrong message types --------------------------------------------------------------
    def compressed(t, m, ts, i):
        if t == L + "/image_raw":
            c = CompressedImage(header=m.header, format="png", data=b"\x89PNG not really")
            return [(t, c, ts)]
    cases.append(lb("lb_compressed_image_on_image_raw", derive(base, J("compressed.bag"), compressed),
                    ["wrong message type", L + "/image_raw", "sensor_msgs/CompressedImage",
                     "compressed.bag"]))

    nleft = [0]

    def corrupt(t, m, ts, i):
        # Bytes of another type under the Image connection: undecodable messages.
        if t == L + "/image_raw":
            nleft[0] += 1
            if nleft[0] % 3 == 0:
                return [(t, CompressedImage(header=m.header, format="png", data=b"x"), ts)]
    cases.append(lb("lb_corrupt_image_messages", derive(base, J("corrupt.bag"), corrupt),
                    ["could not be decoded", L + "/image_raw"], extra=["--initial", "1.0,1.0,0"],
                    rc="handled"))

    def info_as_image(t, m, ts, i):
        if t == R + "/camera_info":
            return [(t, Image(header=m.header, height=1, width=1, encoding="mono8", step=1,
                              data=b"\x00"), ts)]
    cases.append(lb("lb_image_on_camera_info", derive(base, J("info_as_image.bag"), info_as_image),
                    ["wrong message type", R + "/camera_info", "sensor_msgs/CameraInfo"]))

    def tf_as_string(t, m, ts, i):
        if t == "/tf":
            return [(t, String(data="odom base_link"), ts)]
    cases.append(lb("lb_string_on_tf", derive(base, J("tf_string.bag"), tf_as_string),
                    ["/tf", "tf2_msgs/TFMessage", "tf_string.bag"]))

    # --- wrong topic names ------------------------------------------------------------------
    def renamed(t, m, ts, i):
        if t.startswith("/stereo/"):
            return [(t.replace("/stereo/", "/cam/"), m, ts)]
    ren = derive(base, J("renamed.bag"), renamed)
    cases.append(lb("lb_wrong_topic_names", ren,
                    ["missing topics", L + "/image_raw", "expected:", "/cam/left/image_raw",
                     "renamed.bag", "--left"]))
    cases.append(lb("lb_wrong_namespace_option", base_bag,
                    ["missing topics", "/nowhere/image_raw", "/stereo/left/image_raw"],
                    extra=["--left", "/nowhere"]))
    cases.append(lb("lb_no_images", derive(base, J("no_images.bag"),
                                           lambda t, m, ts, i: [] if "image_raw" in t else None),
                    ["missing topics", "image_raw", "no_images.bag"]))
    cases.append(lb("lb_missing_camera_info", derive(
        base, J("no_info.bag"), lambda t, m, ts, i: [] if t == R + "/camera_info" else None),
        ["missing topic", R + "/camera_info"]))

    # --- empty, truncated and non-bag files -------------------------------------------------
    write_bag(J("empty.bag"), [])
    cases.append(lb("lb_empty_bag", J("empty.bag"), ["empty.bag", "holds no messages"]))
    open(J("zero.bag"), "wb").close()
    cases.append(lb("lb_zero_byte_file", J("zero.bag"), ["zero.bag", "empty file"]))
    with open(J("text.bag"), "w") as f:
        f.write("this is not a bag\n")
    cases.append(lb("lb_not_a_bag", J("text.bag"), ["text.bag", "not a ROS bag"]))
    size = os.path.getsize(base_bag)
    with open(base_bag, "rb") as f, open(J("truncated.bag"), "wb") as g:
        g.write(f.read(int(size * 0.6)))
    cases.append(lb("lb_truncated_bag", J("truncated.bag"), ["truncated.bag", "rosbag reindex"]))
    # A recording killed before it closed the bag: chunks but no index.
    subprocess.run([sys.executable, "-c",
                    "import os, rosbag\nfrom std_msgs.msg import String\n"
                    f"b = rosbag.Bag({J('unindexed.bag')!r}, 'w')\n"
                    "b.write('/x', String(data='x'))\nb.flush()\nos._exit(0)\n"], check=True)
    cases.append(lb("lb_unindexed_bag", J("unindexed.bag"),
                    ["unindexed.bag", "rosbag reindex"]))
    cases.append(lb("lb_missing_file", J("nothing_here.bag"), ["nothing_here.bag", "no such file"]))
    os.makedirs(J("adir.bag"))
    cases.append(lb("lb_directory_as_bag", J("adir.bag"), ["adir.bag", "directory"]))

    # --- wrong encodings and sizes ----------------------------------------------------------
    def encoding(enc, bpp=1):
        def f(t, m, ts, i):
            if t.endswith("image_raw"):
                c = copy_msg(m)
                c.encoding = enc
                if bpp != 1:
                    c.step = c.width * bpp
                    c.data = bytes(c.step * c.height)
                return [(t, c, ts)]
        return f
    cases.append(lb("lb_bayer_encoding", derive(base, J("bayer.bag"), encoding("bayer_rggb8")),
                    ["unsupported image encoding 'bayer_rggb8'", "debayer"]))
    cases.append(lb("lb_32fc1_encoding", derive(base, J("float.bag"), encoding("32FC1", 4)),
                    ["unsupported image encoding '32FC1'"]))
    cases.append(lb("lb_8uc1_encoding_is_accepted", derive(base, J("8uc1.bag"), encoding("8UC1")),
                    [], rc="ok", extra=["--initial", "1.0,1.0,0"],
                    check=json_key("poses", lambda v: v and v > 0, "> 0")))

    def short_data(t, m, ts, i):
        if t == L + "/image_raw":
            c = copy_msg(m)
            c.data = c.data[: len(c.data) // 2]
            return [(t, c, ts)]
    cases.append(lb("lb_image_data_too_short", derive(base, J("short.bag"), short_data),
                    ["do not match its size", "left"]))

    def info_size(t, m, ts, i):
        if t == L + "/camera_info":
            c = copy_msg(m)
            c.width, c.height = 320, 240
            return [(t, c, ts)]
    cases.append(lb("lb_camera_info_size_mismatch", derive(base, J("info_size.bag"), info_size),
                    ["but its camera_info says 320x240"]))

    def zero_size(t, m, ts, i):
        if t == R + "/image_raw":
            c = copy_msg(m)
            c.width = c.height = c.step = 0
            c.data = b""
            return [(t, c, ts)]
    cases.append(lb("lb_zero_size_image", derive(base, J("zero_size.bag"), zero_size),
                    [["empty image", "image is 0x0"]]))

    # --- missing / uncalibrated / non-finite camera_info ------------------------------------
    def info_edit(edit):
        def f(t, m, ts, i):
            if t == L + "/camera_info":
                c = copy_msg(m)
                edit(c)
                return [(t, c, ts)]
        return f

    def uncal(c):
        c.K = [0.0] * 9
        c.P = [0.0] * 12
    cases.append(lb("lb_uncalibrated_camera_info", derive(base, J("uncal.bag"), info_edit(uncal)),
                    ["left camera_info is uncalibrated"]))

    def nan_k(c):
        k = list(c.K)
        k[2] = float("nan")
        c.K = k
    cases.append(lb("lb_nan_camera_info", derive(base, J("nan_info.bag"), info_edit(nan_k)),
                    ["left camera_info has non-finite values"]))

    def unknown_model(c):
        c.distortion_model = "kannala_brandt"
        c.D = [0.1, 0.0, 0.0, 0.0]
    cases.append(lb("lb_unknown_distortion_model", derive(base, J("kb.bag"), info_edit(unknown_model)),
                    ["distortion_model 'kannala_brandt' is not supported"]))

    def equi5(c):
        c.distortion_model = "equidistant"
        c.D = [0.1, 0.01, 0.0, 0.0, 0.0]
    cases.append(lb("lb_equidistant_wrong_coefficients", derive(base, J("equi5.bag"), info_edit(equi5)),
                    ["equidistant needs 4 coefficients"]))

    # --- NaN / inf values in tf and joint states --------------------------------------------
    def tf_edit(pred, value):
        def f(t, m, ts, i):
            if t == "/tf":
                c = copy_msg(m)
                for x in c.transforms:
                    if x.child_frame_id == "base_link" and pred(x):
                        x.transform.translation.y = value
                return [(t, c, ts)]
        return f
    t_mid = base[0][2].to_sec() + 1.0
    cases.append(lb("lb_inf_odometry_for_a_while", derive(
        base, J("inf_odom.bag"),
        tf_edit(lambda x: t_mid <= x.header.stamp.to_sec() < t_mid + 0.5, float("inf"))),
        ["/tf: transform odom -> base_link dropped: translation is not finite"],
        extra=["--initial", "1.0,1.0,0"], rc="handled",
        check=json_key("dropped_transforms", lambda v: v and v > 0, "> 0")))
    cases.append(lb("lb_nan_odometry_always", derive(
        base, J("nan_odom.bag"), tf_edit(lambda x: True, float("nan"))),
        ["translation is not finite", "no pose written"], extra=["--initial", "1.0,1.0,0"]))

    def ptu_nan(t, m, ts, i):
        if t == "/ptu/state":
            c = copy_msg(m)
            c.position = [float("nan")] * len(c.position)
            return [(t, c, ts)]
    cases.append(lb("lb_nan_pan_tilt", derive(base, J("ptu_nan.bag"), ptu_nan),
                    ["/ptu/state", "no pose written"], extra=["--initial", "1.0,1.0,0"]))

    # --- stamps backwards, out of order, zero ---------------------------------------------
    # The bag played twice (a loop under sim time): the same stamps again, later in the bag.
    span = base[-1][2] - base[0][2]
    twice = list(base) + [(t, m, ts + span + __import__("rospy").Duration(0.5))
                          for t, m, ts in base if t != "/tf_static" and t != "/ground_truth/world"]
    write_bag(J("twice.bag"), twice)
    cases.append(lb("lb_bag_played_twice", J("twice.bag"),
                    ["time jumped back", "fusion reset, searching globally"],
                    extra=["--initial", "1.0,1.0,0"], rc="handled",
                    check=json_key("time_jumps", lambda v: v == 1, "1")))

    # Two stereo frames recorded in the wrong order (a driver's queue).
    frames = sorted({m.header.stamp for t, m, ts in base if t == L + "/image_raw"})
    s5, s6 = frames[5], frames[6]
    swapped = []
    for t, m, ts in base:
        if t.startswith("/stereo/") and m.header.stamp in (s5, s6):
            c = copy_msg(m)
            c.header.stamp = s6 if m.header.stamp == s5 else s5
            swapped.append((t, c, ts))
        else:
            swapped.append((t, m, ts))
    write_bag(J("out_of_order.bag"), swapped)
    cases.append(lb("lb_frames_out_of_order", J("out_of_order.bag"),
                    ["out of order"], extra=["--initial", "1.0,1.0,0"], rc="handled"))

    def zero_stamp(t, m, ts, i):
        if t == L + "/image_raw":
            c = copy_msg(m)
            c.header.stamp = __import__("rospy").Time(0)
            return [(t, c, ts)]
    cases.append(lb("lb_zero_stamps", derive(base, J("zero_stamp.bag"), zero_stamp),
                    [L + "/image_raw: message with a zero stamp"]))

    # --- frames named as another robot names them -------------------------------------------
    def reframe(t, m, ts, i):
        if t in ("/tf", "/tf_static"):
            c = copy_msg(m)
            for x in c.transforms:
                x.header.frame_id = {"odom": "odom_combined", "base_link": "base_footprint"}.get(
                    x.header.frame_id, x.header.frame_id)
                x.child_frame_id = {"odom": "odom_combined", "base_link": "base_footprint"}.get(
                    x.child_frame_id, x.child_frame_id)
            return [(t, c, ts)]
    refr = derive(base, J("odom_combined.bag"), reframe)
    cases.append(lb("lb_other_frame_names_with_options", refr, [], rc="ok",
                    extra=["--initial", "1.0,1.0,0", "--odom-frame", "odom_combined",
                           "--base-frame", "base_footprint"],
                    check=json_key("poses", lambda v: v and v > 0, "> 0")))
    cases.append(lb("lb_other_frame_names_without_options", refr,
                    ["no pose written", "--odom-frame odom"], extra=["--initial", "1.0,1.0,0"]))

    # --- bad command-line values -----------------------------------------------------------
    for nm, val, exp in [("nan", "nan,nan,nan", "--initial expects X,Y,YAW"),
                         ("inf", "inf,0,0", "--initial expects X,Y,YAW"),
                         ("two_numbers", "1,2", "--initial expects X,Y,YAW"),
                         ("text", "one,two,three", "--initial expects X,Y,YAW"),
                         ("far_away", "10000,0,0", "outside the map"),
                         ("degrees", "1,1,90", "radians, not degrees")]:
        cases.append(lb("lb_initial_" + nm, base_bag, [exp], extra=["--initial", val], rc=2))
    cases.append(lb("lb_max_frames_negative", base_bag, ["--max-frames expects a whole number"],
                    extra=["--max-frames", "-3"], rc=2))
    cases.append(lb("lb_max_frames_nan", base_bag, ["--max-frames expects a finite number"],
                    extra=["--max-frames", "nan"], rc=2))
    cases.append(lb("lb_same_camera_twice", base_bag, ["two different camera namespaces"],
                    extra=["--right", L], rc=2))
    cases.append(lb("lb_unknown_option", base_bag, ["unknown option '--fast'"], extra=["--fast"],
                    rc=2))
    cases.append(Case("lb_out_is_the_input", [tool("localize_bag"), "--bag", base_bag, "--out",
                                              base_bag, "--json"] + common,
                      ["would be overwritten"], rc=2, json_mode=True))
    cases.append(Case("lb_unwritable_output",
                      [tool("localize_bag"), "--bag", base_bag, "--out",
                       J("no_such_dir", "out.bag"), "--json"] + common,
                      ["no_such_dir", "cannot write the result bag"], json_mode=True))
    # Default map, calibration and parameters come from the package, whatever the cwd.
    cases.append(Case("lb_defaults_found_from_the_package",
                      [tool("localize_bag"), "--bag", base_bag, "--out", J("defaults_out.bag"),
                       "--initial", "1.0,1.0,0", "--quiet", "--json"], [], rc="ok",
                      json_mode=True, cwd="/"))

    # --- malformed files given to localize_bag ---------------------------------------------
    def bad_calib(name, text):
        d = J(name)
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "head.yaml"), "w") as f:
            f.write(text)
        return d
    head = open(os.path.join(calib, "head.yaml")).read()
    cases.append(lb("lb_head_yaml_nan", base_bag, ["head.yaml", "baseline"],
                    args=["--map", mp, "--params", params, "--quiet", "--calib",
                          bad_calib("head_nan", head.replace("baseline:", "baseline: .nan\n#"))]))
    cases.append(lb("lb_head_yaml_duplicate_key", base_bag, ["head.yaml", "baseline: duplicate key"],
                    args=["--map", mp, "--params", params, "--quiet", "--calib",
                          bad_calib("head_dup", head + "\nbaseline: 0.5\n")]))
    cases.append(lb("lb_head_yaml_not_a_map", base_bag, ["head.yaml", "expected a map"],
                    args=["--map", mp, "--params", params, "--quiet", "--calib",
                          bad_calib("head_scalar", "just a string\n")]))
    pdir = J("params_bad")
    shutil.copytree(params, pdir)
    es = open(os.path.join(params, "edge_stereo.yaml")).read()
    es2 = re.sub(r"(?m)^min_length_px:.*$", "min_length_px: [not, a, number]", es)
    assert es2 != es, "edge_stereo.yaml has no min_length_px line"
    with open(os.path.join(pdir, "edge_stereo.yaml"), "w") as f:
        f.write(es2)
    cases.append(lb("lb_params_bad_value", base_bag, ["edge_stereo.yaml", "min_length_px"],
                    args=["--map", mp, "--calib", calib, "--quiet", "--params", pdir]))
    with open(J("map_bad.yaml"), "w") as f:
        f.write("edges: {oops\n")
    cases.append(lb("lb_map_not_yaml", base_bag, ["map_bad.yaml"],
                    args=["--calib", calib, "--params", params, "--quiet", "--map",
                          J("map_bad.yaml")]))

    # --- the oracle: check_poses and evaluate on result bags with bad poses -----------------
    truth = [(t, m, ts) for t, m, ts in base if t == "/ground_truth/pose"]

    def result_bag(path, edit=None, est_type=PoseWithCovarianceStamped):
        msgs = list(truth)
        for k, (t, m, ts) in enumerate(truth[::2]):
            if est_type is PoseStamped:
                e = PoseStamped(header=copy_msg(m.header), pose=copy_msg(m.pose))
            else:
                e = PoseWithCovarianceStamped()
                e.header = copy_msg(m.header)
                e.pose.pose = copy_msg(m.pose)
                cov = [0.0] * 36
                cov[0] = cov[7] = 0.0004
                cov[35] = 0.0001
                e.pose.covariance = cov
            if edit:
                edit(k, e)
            msgs.append(("/edgeloc/pose", e, ts))
        msgs.sort(key=lambda x: x[2])
        return write_bag(path, msgs)

    def nan_x(k, e):
        if k == 10:
            e.pose.pose.position.x = float("nan")

    def neg_var(k, e):
        if k == 10:
            c = list(e.pose.covariance)
            c[7] = -0.01
            e.pose.covariance = c

    def nan_q(k, e):
        if k == 10:
            e.pose.pose.orientation.w = float("nan")

    def nan_cov(k, e):
        if k == 10:
            c = list(e.pose.covariance)
            c[35] = float("nan")
            e.pose.covariance = c
    good_res = result_bag(J("res_good.bag"))
    cp = lambda bag, *x: [tool("check_poses"), "--bag", bag, "--min-poses", "5"] + list(x)  # noqa
    cases.append(Case("cp_good_result_passes", cp(good_res), [], rc="ok"))
    cases.append(Case("cp_nan_position", cp(result_bag(J("res_nan_x.bag"), nan_x)),
                      ["invalid estimate", "non-finite position", "res_nan_x.bag"]))
    cases.append(Case("cp_negative_variance", cp(result_bag(J("res_neg.bag"), neg_var)),
                      ["not positive definite"]))
    cases.append(Case("cp_nan_orientation", cp(result_bag(J("res_nan_q.bag"), nan_q)),
                      ["non-finite orientation"]))
    cases.append(Case("cp_nan_covariance", cp(result_bag(J("res_nan_cov.bag"), nan_cov)),
                      ["non-finite covariance"]))
    cases.append(Case("cp_estimates_of_wrong_type",
                      cp(result_bag(J("res_type.bag"), est_type=PoseStamped)),
                      ["/edgeloc/pose", "geometry_msgs/PoseWithCovarianceStamped",
                       "res_type.bag"]))
    cases.append(Case("cp_truncated_bag", cp(J("truncated.bag")), ["truncated.bag", "rosbag reindex"]))
    cases.append(Case("cp_empty_bag", cp(J("empty.bag")), ["empty.bag", "holds no messages"]))
    cases.append(Case("cp_bad_threshold", cp(good_res, "--max-position-error", "nan"),
                      ["--max-position-error expects a finite number"], rc=2))

    def xml_written(o, e, r):
        try:
            import xml.etree.ElementTree as ET
            root = ET.parse(J("cp_missing.xml")).getroot()
            return None if root.find(".//failure") is not None else "no <failure> in the XML"
        except Exception as ex:
            return f"no JUnit XML written on a read error: {ex}"
    cases.append(Case("cp_xml_on_read_error", cp(J("nothing.bag"), "--xml", J("cp_missing.xml")),
                      ["nothing.bag"], check=xml_written))

    # --- the configured building size reaches the map loader ------------------------------
    # A 600 m map (the office plus one far edge) with max_building_size 1000 in the parameters
    # loads; with the loader's default bound (500 m) it was refused although configured larger.
    def params_with(name, size):
        d = J(name)
        shutil.copytree(params, d)
        with open(os.path.join(d, "localization.yaml")) as f:
            txt = f.read()
        txt = re.sub(r"(?m)^max_building_size:.*$", f"max_building_size: {size}", txt)
        with open(os.path.join(d, "localization.yaml"), "w") as f:
            f.write(txt)
        return d
    with open(mp) as f:
        big = f.read().replace("edges:\n", "edges:\n  - {p: [600, 3], source: far_test_edge}\n", 1)
    with open(J("map_600m.yaml"), "w") as f:
        f.write(big)
    big_args = ["--map", J("map_600m.yaml"), "--calib", calib, "--params",
                params_with("params_size_1000", 1000.0), "--quiet"]
    cases.append(lb("lb_max_building_size_reaches_map_loader", base_bag, [],
                    extra=["--initial", "1.0,1.0,0"], rc="ok", args=big_args,
                    check=lambda o, e, r: "largest building" in o + e and
                    "a 600 m map was refused with max_building_size 1000" or None))
    small_args = ["--map", mp, "--calib", calib, "--params", params_with("params_size_10", 10.0),
                  "--quiet"]
    cases.append(lb("lb_map_beyond_max_building_size", base_bag,
                    ["map.yaml", "largest building accepted (10 m", "max_building_size"],
                    extra=["--initial", "1.0,1.0,0"], args=small_args))

    ev = lambda *x: [tool("evaluate")] + list(x) + ["--json"]  # noqa: E731
    cases.append(Case("ev_nan_estimate", ev("--bag", J("res_nan_x.bag")),
                      ["invalid estimate", "non-finite position"], json_mode=True,
                      check=json_key("invalid_estimates", lambda v: v == 1, "1")))
    cases.append(Case("ev_negative_variance", ev("--bag", J("res_neg.bag")),
                      ["positive definite"], json_mode=True))
    cases.append(Case("ev_nan_orientation", ev("--bag", J("res_nan_q.bag")),
                      ["res_nan_q.bag", "non-finite heading"], json_mode=True,
                      check=json_key("invalid_estimates", lambda v: v == 1, "1")))
    cases.append(Case("ev_nan_covariance", ev("--bag", J("res_nan_cov.bag")),
                      ["res_nan_cov.bag", "non-finite covariance"], json_mode=True,
                      check=json_key("invalid_estimates", lambda v: v == 1, "1")))
    cases.append(Case("ev_truncated_bag", ev("--bag", J("truncated.bag")),
                      ["truncated.bag", "rosbag reindex"], json_mode=True))
    cases.append(Case("ev_empty_bag", ev("--bag", J("empty.bag")), ["empty.bag"], json_mode=True))
    cases.append(Case("ev_wrong_topics", ev("--bag", J("res_good.bag"), "--truth-topic", "/gt"),
                      ["/gt", "expected:", "/ground_truth/pose"], json_mode=True))
    with open(J("truth_nan.csv"), "w") as f:
        f.write("t,x,y,theta\n0,0,0,0\n1,nan,0,0\n2,2,0,0\n")
    with open(J("est.csv"), "w") as f:
        f.write("0.5,0.5,0,0\n1.5,1.5,0,0\n")
    cases.append(Case("ev_csv_nan_truth", ev("--truth-csv", J("truth_nan.csv"), "--estimate-csv",
                                             J("est.csv")),
                      ["truth_nan.csv", "not finite"], json_mode=True))
    with open(J("est_nan.csv"), "w") as f:
        f.write("0.5,0.5,0,0\n1.5,nan,0,0\n")
    # The invalid estimate is named by its own file (it was named by the truth CSV).
    cases.append(Case("ev_csv_nan_estimate", ev("--truth-csv", J("est.csv"), "--estimate-csv",
                                                J("est_nan.csv")),
                      ["est_nan.csv: 1 invalid estimate", "non-finite position"], json_mode=True,
                      check=json_key("invalid_estimates", lambda v: v == 1, "1")))
    with open(J("est_junk.csv"), "w") as f:
        f.write("t,x,y,theta\n0.5,0.5abc,0,0\n")
    cases.append(Case("ev_csv_trailing_junk", ev("--truth-csv", J("est.csv"), "--estimate-csv",
                                                 J("est_junk.csv")),
                      ["est_junk.csv:2", "0.5abc"], json_mode=True))
    cases.append(Case("ev_bad_option_value", ev("--bag", good_res, "--good-fix", "inf"),
                      ["--good-fix expects a finite number"], rc=2, json_mode=True))

    ep = lambda *x: [tool("eval_perception"), "--world", world, "--calib", calib] + list(x) + [  # noqa
        "--json"]
    lm_string = write_bag(J("lm_string.bag"), list(truth) + [
        ("/edgeloc/local_map", String(data="x"), truth[0][2])])
    cases.append(Case("ep_local_map_of_wrong_type", ep("--bag", lm_string),
                      ["/edgeloc/local_map", "std_msgs/String"], json_mode=True))
    cases.append(Case("ep_truncated_bag", ep("--bag", J("truncated.bag")),
                      ["truncated.bag", "rosbag reindex"], json_mode=True))
    cases.append(Case("ep_bad_option_value", ep("--bag", good_res, "--gate", "nan"),
                      ["--gate expects a finite number"], rc=2, json_mode=True))

    # --- calibration files and tools -------------------------------------------------------
    st = os.path.join(data, "calib", "opencv_chessboard_stereo")
    if os.path.isdir(st):
        cs = lambda l, r: [tool("calibrate_stereo"), "--left", l, "--right", r, "--out",  # noqa
                           J("cs_out"), "--no-joint"]
        cases.append(Case("cs_left_and_right_swapped",
                          cs(os.path.join(st, "right0[1-6].jpg"), os.path.join(st, "left0[1-6].jpg"))
                          + ["--json"], ["swapped", "right P[0][3]"], json_mode=True, timeout=300))
        cases.append(Case("cs_bad_option_value",
                          cs(os.path.join(st, "left0[1-6].jpg"), os.path.join(st, "right0[1-6].jpg"))
                          + ["--alpha", "nan", "--json"],
                          ["--alpha expects a finite number, got 'nan'",
                           "(see calibrate_stereo --help)"],
                          rc=2, json_mode=True))
        # --json lists in "warnings" every warning it printed on stderr (issue 18: it printed
        # "warnings": [] beside board-coverage warnings on stderr).
        def warnings_listed(o, e, r):
            printed = [ln[len("warning: "):] for ln in e.splitlines() if ln.startswith("warning: ")]
            listed = json.loads(o).get("warnings")
            if not printed:
                return "no warning printed on stderr: the case tests nothing"
            return None if listed == printed else (
                f"stderr warnings {printed!r} but JSON \"warnings\" {listed!r}")
        cases.append(Case("cs_json_lists_every_warning",
                          cs(os.path.join(st, "left0[1-6].jpg"), os.path.join(st, "right0[1-6].jpg"))
                          + ["--json"], [], rc="ok", json_mode=True, check=warnings_listed,
                          timeout=300))
        cases.append(Case("cs_same_images_for_both",
                          cs(os.path.join(st, "left0[1-6].jpg"), os.path.join(st, "left0[1-6].jpg")),
                          ["same images were given for both cameras"], timeout=300))
    # calib_benchmark on a copy of the data whose left03.jpg is warped (barrel): the board is
    # found, the image is rejected as an outlier, and the "all 13 images" RMS misses its target.
    # It exited 1 with --json printing the figures and no "error", and said nothing on stderr.
    # Only the first 6 pairs (left03 among them) are given (make test's time, issue 14): the
    # outcome is the one of all 13 pairs (left03 found and rejected, the other targets met, "1 of
    # 10 targets missed") in 4 s of CPU instead of 35 s; the tool's row keeps its name "all 13
    # images" whatever the number of images.
    if os.path.isdir(st) and all(os.path.isdir(os.path.join(data, "calib", d))
                                 for d in ("visp_circles", "visp_eye_in_hand", "visp_grid36")):
        import cv2
        import numpy as np
        cbd = J("cb_data", "calib")
        os.makedirs(os.path.join(cbd, "opencv_chessboard_stereo"))
        for d in ("visp_circles", "visp_eye_in_hand", "visp_grid36"):
            os.symlink(os.path.join(data, "calib", d), os.path.join(cbd, d))
        pairs = {f"{side}0{i}.jpg" for side in ("left", "right") for i in range(1, 7)}
        for f in os.listdir(st):
            if f.endswith(".jpg") and f not in pairs:
                continue
            dst = os.path.join(cbd, "opencv_chessboard_stereo", f)
            if f != "left03.jpg":
                os.symlink(os.path.join(st, f), dst)
                continue
            img = cv2.imread(os.path.join(st, f))
            h, w = img.shape[:2]
            ys, xs = np.indices((h, w), dtype=np.float32)
            rad = min(w, h) / 2.0
            dx, dy = (xs - w / 2.0) / rad, (ys - h / 2.0) / rad
            g = 0.85 + 0.15 * np.sqrt(dx * dx + dy * dy)  # ImageMagick's Barrel "0 0 0.15"
            cv2.imwrite(dst, cv2.remap(img, (w / 2.0 + dx * g * rad).astype(np.float32),
                                       (h / 2.0 + dy * g * rad).astype(np.float32),
                                       cv2.INTER_LINEAR))
        cases.append(Case("cb_target_missed_json",
                          [tool("calib_benchmark"), "--data", J("cb_data"), "--json", "--quiet"],
                          ["calib_benchmark: 1 of", "targets missed", "all 13 images"], rc=1,
                          json_mode=True, timeout=300,
                          check=json_key("all_targets_met", lambda v: v is False, "false")))
    eih = os.path.join(data, "calib", "visp_eye_in_hand")
    if os.path.isdir(eih):
        with open(J("pose_nan.yaml"), "w") as f:
            f.write("rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [.nan]\n  - [0.3]\n  - [0]\n  - [0]\n"
                    "  - [0]\n")
        we = [tool("calibrate_wheel_eye"), "--intrinsics", os.path.join(calib, "left.yaml"),
              "--images", os.path.join(eih, "franka_image-1.png"), "--out", J("we_out")]
        cases.append(Case("we_pose_vector_nan", we + ["--poses", J("pose_nan.yaml")],
                          ["pose_nan.yaml", "values must be finite"]))
        with open(J("pose_scalar.yaml"), "w") as f:
            f.write("42\n")
        with open(J("pose_dup.yaml"), "w") as f:
            f.write("rows: 6\ncols: 1\ndata: [0, 0, 0, 0, 0, 0]\ndata: [1, 1, 1, 0, 0, 0]\n")
        cases.append(Case("we_pose_vector_duplicate_key", we + ["--poses", J("pose_dup.yaml")],
                          ["pose_dup.yaml", "data: duplicate key"]))
        with open(J("intrinsics_dup.yaml"), "w") as f:
            f.write(open(os.path.join(calib, "left.yaml")).read() + "image_width: 320\n")
        cases.append(Case("we_intrinsics_duplicate_key",
                          [tool("calibrate_wheel_eye"), "--intrinsics", J("intrinsics_dup.yaml"),
                           "--images", os.path.join(eih, "franka_image-1.png"), "--poses",
                           J("pose_nan.yaml"), "--out", J("we_out")],
                          ["intrinsics_dup.yaml", "image_width: duplicate key"]))
        cases.append(Case("we_pose_vector_not_a_map", we + ["--poses", J("pose_scalar.yaml")],
                          ["pose_scalar.yaml", "vpPoseVector"]))
        equi = open(os.path.join(calib, "left.yaml")).read().replace(
            "distortion_model: plumb_bob", "distortion_model: equidistant").replace(
            "cols: 5\n  data: [0, 0, 0, 0, 0]", "cols: 4\n  data: [0.1, 0, 0, 0]")
        with open(J("equidistant.yaml"), "w") as f:
            f.write(equi)
        cases.append(Case("we_equidistant_intrinsics_refused",
                          [tool("calibrate_wheel_eye"), "--intrinsics", J("equidistant.yaml"),
                           "--images", os.path.join(eih, "franka_image-1.png"), "--poses",
                           J("pose_nan.yaml"), "--out", J("we_out")],
                          ["equidistant.yaml", "distortion_model 'equidistant' is not supported"]))

    for t, extra, exp in [("calibrate_intrinsics", ["--images", "x.png", "--square", "inf"],
                           "--square"),
                          ("calibrate_wheel_eye", ["--intrinsics", "x.yaml", "--pan-tilt"],
                           "--pan-tilt")]:
        cases.append(Case(t.replace("calibrate_", "c") + "_bad_arguments_json",
                          [tool(t)] + extra + ["--json"], [exp], rc=2, json_mode=True))

    # --- floor plans (issue 16): plan_to_map, map_to_plan ---------------------------------------
    import cv2
    import numpy as np
    os.makedirs(J("plans"), exist_ok=True)
    room = np.full((40, 60), 205, np.uint8)
    room[5:35, 5:55] = 0
    room[8:32, 8:52] = 254
    cv2.imwrite(J("plans", "room.pgm"), room)
    cv2.imwrite(J("plans", "free.pgm"), np.full((20, 20), 254, np.uint8))
    good_fields = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"

    def plan_yaml(name, text):
        with open(J("plans", name), "w") as f:
            f.write(text)
        return J("plans", name)
    ptm = lambda *x: [tool("plan_to_map")] + list(x) + ["--out", J("plans", "out_map.yaml"),  # noqa
                                                         "--json"]
    cases.append(Case("ptm_good_plan", ptm("--plan", plan_yaml(
        "good.yaml", "image: room.pgm\nresolution: 0.05\norigin: [-1, -1, 0]\n" + good_fields)),
        [], rc="ok", json_mode=True, check=json_key("walls", lambda v: v == 4, "4")))
    cases.append(Case("ptm_missing_image", ptm("--plan", plan_yaml(
        "noimg.yaml", "image: nothing.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + good_fields)),
        ["noimg.yaml", "nothing.pgm' does not exist"], json_mode=True))
    cases.append(Case("ptm_zero_resolution", ptm("--plan", plan_yaml(
        "zero.yaml", "image: room.pgm\nresolution: 0\norigin: [0, 0, 0]\n" + good_fields)),
        ["zero.yaml", "resolution: must be > 0"], json_mode=True))
    cases.append(Case("ptm_bad_yaml", ptm("--plan", plan_yaml("bad.yaml", "image: [room.pgm\n")),
                      ["bad.yaml", "not valid YAML"], json_mode=True))
    cases.append(Case("ptm_bad_field", ptm("--plan", plan_yaml(
        "thr.yaml", "image: room.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\n")), ["thr.yaml", "free_thresh: missing"], json_mode=True))
    cases.append(Case("ptm_raw_mode", ptm("--plan", plan_yaml(
        "raw.yaml", "image: room.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + good_fields +
        "mode: raw\n")), ["raw.yaml", "mode: 'raw' is not supported"], json_mode=True))
    cases.append(Case("ptm_empty_plan", ptm("--plan", plan_yaml(
        "free.yaml", "image: free.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + good_fields)),
        ["free.yaml", "no boundary between free and occupied cells"], json_mode=True))
    cases.append(Case("ptm_image_without_resolution", ptm("--image", J("plans", "room.pgm")),
                      ["--image needs --resolution"], rc=2, json_mode=True))
    cases.append(Case("ptm_image_zero_resolution",
                      ptm("--image", J("plans", "room.pgm"), "--resolution", "0"),
                      ["--resolution must be > 0"], rc=2, json_mode=True))
    cases.append(Case("ptm_image_missing", ptm("--image", J("plans", "none.png"), "--resolution",
                                               "0.05"), ["none.png' does not exist"],
                      json_mode=True))
    cases.append(Case("ptm_merge_edges_missing",
                      ptm("--image", J("plans", "room.pgm"), "--resolution", "0.05",
                          "--merge-edges", J("plans", "no_map.yaml")),
                      ["no_map.yaml", "cannot open the global map"], json_mode=True))
    mtp = lambda *x: [tool("map_to_plan")] + list(x) + ["--json"]  # noqa: E731
    cases.append(Case("mtp_good_map", mtp("--map", mp, "--out", J("plans", "mmw4f", "plan.yaml")),
                      [], rc="ok", json_mode=True,
                      check=json_key("walls", lambda v: v and v > 100, "> 100")))
    cases.append(Case("mtp_zero_resolution", mtp("--map", mp, "--out", J("plans", "p.yaml"),
                                                 "--resolution", "0"),
                      ["--resolution must be > 0"], rc=2, json_mode=True))
    with open(J("plans", "no_walls.yaml"), "w") as f:
        f.write("name: empty\nedges:\n  - [1, 1]\nwalls: []\n")
    cases.append(Case("mtp_map_without_walls", mtp("--map", J("plans", "no_walls.yaml"), "--out",
                                                   J("plans", "p.yaml")),
                      ["no_walls.yaml", "no walls"], json_mode=True))
    cases.append(Case("mtp_out_not_yaml", mtp("--map", mp, "--out", J("plans", "plan.png")),
                      ["plan.png", "must end in .yaml"], json_mode=True))

    # --- map quality (issue 16 item 3): map_quality --------------------------------------------
    mq = lambda *x: [tool("map_quality")] + list(x) + ["--json"]  # noqa: E731
    cases.append(Case("mq_bundled_map_against_its_world", mq("--map", mp, "--truth", world), [],
                      rc="ok", json_mode=True,
                      check=json_key("precision", lambda v: v == 1.0, "1.0")))
    cases.append(Case("mq_missing_map", mq("--map", J("no_such_learned.yaml"), "--truth", world),
                      ["--map", "no_such_learned.yaml", "no such file"], json_mode=True))
    cases.append(Case("mq_missing_truth", mq("--map", mp, "--truth", J("no_such_world.yaml")),
                      ["--truth", "no_such_world.yaml", "no such file"], json_mode=True))
    os.makedirs(J("mq"), exist_ok=True)
    with open(J("mq", "broken.yaml"), "w") as f:
        f.write("name: learned\nedges:\n  - {p: [1, 2], source: learned\n")
    cases.append(Case("mq_malformed_map", mq("--map", J("mq", "broken.yaml"), "--truth", world),
                      ["--map", "broken.yaml", "not valid YAML"], json_mode=True))
    with open(J("mq", "short_point.yaml"), "w") as f:
        f.write("name: learned\nedges:\n  - {p: [1], source: learned}\nwalls: []\n")
    cases.append(Case("mq_map_edge_one_coordinate",
                      mq("--map", J("mq", "short_point.yaml"), "--truth", world),
                      ["--map", "short_point.yaml", "edges[0]"], json_mode=True))
    cases.append(Case("mq_gate_negative", mq("--map", mp, "--truth", world, "--gate", "-0.1"),
                      ["--gate must be > 0"], rc=2, json_mode=True))
    cases.append(Case("mq_gate_nan", mq("--map", mp, "--truth", world, "--gate", "nan"),
                      ["--gate expects a finite number"], rc=2, json_mode=True))
    cases.append(Case("mq_range_without_bag",
                      mq("--map", mp, "--truth", world, "--max-range", "5"),
                      ["--max-range is for --bag"], rc=2, json_mode=True))
    cases.append(Case("mq_max_range_below_min_range",
                      mq("--map", mp, "--truth", world, "--bag", base_bag, "--max-range", "0.5"),
                      ["--max-range", "must be greater than --min-range"], rc=2, json_mode=True))
    # The input bag has /ground_truth/pose but no /edgeloc/local_map (not a result bag).
    cases.append(Case("mq_bag_without_local_map",
                      mq("--map", mp, "--truth", world, "--bag", base_bag),
                      ["base.bag", "missing topic /edgeloc/local_map", "localize_bag --out"],
                      json_mode=True))
    cases.append(Case("mq_bag_missing", mq("--map", mp, "--truth", world, "--bag",
                                           J("no_such_result.bag")),
                      ["no_such_result.bag"], json_mode=True))
    # A result bag of the 30 frames: views in the map frame, the bundled map scores 100 %.
    mq_result = J("mq", "result.bag")
    cases.append(Case("mq_result_bag", ["/bin/sh", "-c", " ".join(
        [tool("localize_bag"), "--bag", base_bag, "--out", mq_result] + common +
        ["--initial", "1.0,1.0,0", ">/dev/null", "2>&1", "&&"] +
        mq("--map", mp, "--truth", world, "--bag", mq_result))], [], rc="ok", json_mode=True,
        check=lambda o, e, r: None if json.loads(o).get("views", 0) > 0 and json.loads(o).get(
            "recall") == 1.0 else f"expected views > 0 and recall 1.0: {o[:300]!r}"))

    # --- mapping run (issue 16 item 2): build_map, localize_bag --perception-only --------------
    os.makedirs(J("bm"), exist_ok=True)
    bm_out = J("bm", "learned.yaml")
    bm = lambda *x: [tool("build_map")] + list(x) + ["--calib", calib, "--params", params,  # noqa
                                                     "--quiet", "--json"]
    cases.append(Case("bm_no_initial", bm("--bag", base_bag, "--walls", mp, "--out", bm_out),
                      ["--initial X,Y,YAW is required"], rc=2, json_mode=True))
    cases.append(Case("bm_missing_bag", bm("--bag", J("no_such_drive.bag"), "--walls", mp,
                                           "--initial", "1,1,0", "--out", bm_out),
                      ["no_such_drive.bag"], json_mode=True))
    cases.append(Case("bm_missing_walls", bm("--bag", base_bag, "--walls", J("no_plan.yaml"),
                                             "--initial", "1,1,0", "--out", bm_out),
                      ["no_plan.yaml"], json_mode=True))
    cases.append(Case("bm_plan_without_walls", bm("--bag", base_bag, "--walls",
                                                  J("plans", "no_walls.yaml"), "--initial",
                                                  "1,1,0", "--out", bm_out),
                      ["no_walls.yaml", "no walls", "plan_to_map"], json_mode=True))
    cases.append(Case("bm_initial_outside_plan", bm("--bag", base_bag, "--walls", mp, "--initial",
                                                    "500,1,0", "--out", bm_out),
                      ["--initial", "outside the plan"], rc=2, json_mode=True))
    cases.append(Case("bm_initial_degrees", bm("--bag", base_bag, "--walls", mp, "--initial",
                                               "1,1,90", "--out", bm_out),
                      ["--initial yaw", "radians, not degrees"], rc=2, json_mode=True))
    # 3 s of the short run: the robot has not moved yet, nothing can be learned.
    cases.append(Case("bm_drive_too_short", bm("--bag", base_bag, "--walls", mp, "--initial",
                                               "1,1,0", "--out", bm_out),
                      ["base.bag", "no edge learned", "did the robot move?"], json_mode=True,
                      timeout=180))
    no_cam = J("bm", "no_cameras.bag")
    with rosbag.Bag(no_cam, "w") as b:
        b.write("/chatter", String(data="hello"), __import__("rospy").Time(1.0))
    cases.append(Case("bm_bag_without_cameras", bm("--bag", no_cam, "--walls", mp, "--initial",
                                                   "1,1,0", "--out", bm_out),
                      ["no_cameras.bag", "perception step", "failed"], json_mode=True))
    cases.append(lb("lb_perception_only", base_bag, [], extra=["--perception-only"], rc="ok",
                    check=json_key("frames", lambda v: v and v > 10, "> 10")))

    # --- one CLI style (issue 18): every tool of src/tools ------------------------------------
    def help_on_stdout(o, e, r):
        return None if "usage" in o.lower() else f"--help: no usage text on stdout: {o[:200]!r}"

    def quiet_stdout(o, e, r):
        return None if not o else f"printed on stdout: {o[:200]!r}"
    for src in sorted(os.listdir(os.path.join(S, "src", "tools"))):
        if not src.endswith(".cpp"):
            continue
        t = src[:-4]
        cases.append(Case(f"cli_{t}_help", [tool(t), "--help"], [], rc=0, check=help_on_stdout,
                          timeout=60))
        cases.append(Case(f"cli_{t}_unknown_option", [tool(t), "--no-such-option"],
                          [f"{t}: unknown option '--no-such-option' (see {t} --help)"], rc=2,
                          check=quiet_stdout, timeout=60))

    # --- --json on failure (issue 13): every tool with --json prints exactly one
    # {"error": "<tool>: <message>"} on stdout, the message it printed on stderr, with exit 2 for
    # bad arguments (an unknown option before --json: the parser stops before it sees --json)
    # and 1 for a run that fails. A tool that gains --json needs a failing run here.
    json_failures = {  # tool: (arguments of a run that fails, a word its message must hold)
        "bench_integrity": (["--maps", J("no_such_maps")], "no_such_maps"),
        "bench_localization": (["--map", J("no_such_map.yaml")], "no_such_map.yaml"),
        "bench_perception": (["--pairs", "1", "--repeats", "1", "--yud", J("no_such_yud")],
                             "no_such_yud"),
        "bench_plan": (["--maps", J("no_such_maps")], "no_such_maps"),
        "bench_render": (["--world", J("no_such_world.yaml"), "--scenario", J("no_such.yaml")],
                         "no_such_world.yaml"),
        "calib_benchmark": (["--data", J("no_such_data")], "no_such_data"),
        "calibrate_intrinsics": (["--images", J("no_such_image*.png"), "--out", J("ci_out")],
                                 "no_such_image"),
        "calibrate_stereo": (["--left", J("no_such_left*.png"), "--right",
                              J("no_such_right*.png"), "--out", J("cs_out")], "no_such_left"),
        "calibrate_wheel_eye": (["--intrinsics", J("no_such_intrinsics.yaml"), "--pan-tilt",
                                 J("no_such_pan_tilt.yaml"), "--out", J("we_out")],
                                "no_such_intrinsics.yaml"),
        "edge_stereo_pair": (["--left", J("no_such_left.png"), "--right", J("no_such_right.png"),
                              "--calib", calib], "no_such_left.png"),
        "eval_perception": (["--world", world, "--calib", calib, "--bag", J("no_such.bag")],
                            "no_such.bag"),
        "evaluate": (["--bag", J("no_such.bag")], "no_such.bag"),
        "localize_bag": (["--bag", J("no_such.bag"), "--out", J("no_such_out.bag")] + common,
                         "no_such.bag"),
        "build_map": (["--bag", J("no_such.bag"), "--walls", mp, "--initial", "1,1,0", "--out",
                       J("bm", "x.yaml")], "no_such.bag"),
        "map_quality": (["--map", J("no_such_map.yaml"), "--truth", world],
                        "no_such_map.yaml"),
        "map_to_plan": (["--map", J("no_such_map.yaml"), "--out", J("plans", "x.yaml")],
                        "no_such_map.yaml"),
        "plan_to_map": (["--plan", J("no_such_plan.yaml"), "--out", J("plans", "x_map.yaml")],
                        "no_such_plan.yaml"),
        "vp_benchmark": (["--yud", J("no_such_yud")], "no_such_yud"),
    }

    def json_error_as_stderr(t, word):
        def f(o, e, r):
            msg = json.loads(o).get("error")
            if not isinstance(msg, str) or not msg.startswith(t + ": "):
                return f"JSON \"error\" {msg!r} does not start with '{t}: '"
            if word not in msg:
                return f"JSON \"error\" {msg!r} lacks {word!r}"
            if msg not in e:
                return f"JSON \"error\" {msg!r} is not the message printed on stderr"
            return None
        return f
    # A York Urban ground truth whose image has no name: vp_benchmark aborted (YAML::InvalidNode
    # thrown outside any try, exit 134).
    os.makedirs(J("yud_no_name"), exist_ok=True)
    with open(J("yud_no_name", "ground_truth.yaml"), "w") as f:
        f.write("camera: {fx: 674.9, fy: 674.9, cx: 307.5, cy: 251.5}\n"
                "images:\n  - {vp_dirs: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n")
    cases.append(Case("vp_ground_truth_image_without_name",
                      [tool("vp_benchmark"), "--yud", J("yud_no_name"), "--json"],
                      ["yud_no_name/ground_truth.yaml", "name"], rc=1, json_mode=True))
    json_tools = []  # the tools whose --help offers --json (the run is case cli_<tool>_help's)
    for src in sorted(os.listdir(os.path.join(S, "src", "tools"))):
        if src.endswith(".cpp") and "--json" in run_once([tool(src[:-4]), "--help"])[1]:
            json_tools.append(src[:-4])
    for t in json_tools:
        cases.append(Case(f"cli_{t}_unknown_option_json", [tool(t), "--no-such-option", "--json"],
                          [f"{t}: unknown option '--no-such-option' (see {t} --help)"], rc=2,
                          json_mode=True, timeout=60,
                          check=json_error_as_stderr(t, "unknown option '--no-such-option'")))
        if t not in json_failures:
            cases.append(Case(f"cli_{t}_failure_json", ["/bin/false"], [f"a failing run of {t}"],
                              rc=0))  # fails: the suite lacks a failing run of this tool
            continue
        args, word = json_failures[t]
        cases.append(Case(f"cli_{t}_failure_json", [tool(t)] + args + ["--json"], [word], rc=1,
                          json_mode=True, timeout=120, check=json_error_as_stderr(t, word)))

    if a.only:
        cases = [c for c in cases if a.only in c.name]
    # --- run ---------------------------------------------------------------------------------
    results = []
    failed = 0
    for c in cases:
        problem, out, err, dt, rc = run_case(c)
        results.append((c, problem, out, err, dt))
        status = "FAIL" if problem else "ok"
        failed += bool(problem)
        name = os.path.basename(c.cmd[0]) + ":"
        lines = [ln for ln in (err + "\n" + out).splitlines()
                 if ln.startswith(name) or ln.startswith("{\"error")]
        print(f"[{status}] {c.name} (exit {rc}, {dt:.1f} s){': ' + problem if problem else ''}")
        if lines:
            print("       " + lines[-1][:400])
    os.makedirs(os.path.dirname(os.path.abspath(a.xml)), exist_ok=True)
    with open(a.xml, "w") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n')
        f.write(f'<testsuite name="bad_inputs" tests="{len(results)}" failures="{failed}" '
                f'errors="0">\n')
        for c, problem, out, err, dt in results:
            f.write(f'  <testcase classname="bad_inputs" name="{sx.escape(c.name)}" '
                    f'time="{dt:.2f}">\n')
            if problem:
                detail = (" ".join(c.cmd) + "\n--- stdout\n" + out[-1500:] + "\n--- stderr\n" +
                          err[-3000:])
                f.write(f'    <failure message={sx.quoteattr(xml_text(problem))}>'
                        f'{sx.escape(xml_text(detail))}'
                        f'</failure>\n')
            f.write("  </testcase>\n")
        f.write("</testsuite>\n")
    print(f"bad_inputs: {len(results) - failed} passed, {failed} failed ({len(results)} cases)")
    return 1 if failed else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Exception as e:  # the suite itself could not be set up: one failing case says why
        import traceback
        xml = sys.argv[sys.argv.index("--xml") + 1] if "--xml" in sys.argv else None
        if xml:
            os.makedirs(os.path.dirname(os.path.abspath(xml)), exist_ok=True)
            with open(xml, "w") as f:
                f.write('<?xml version="1.0" encoding="UTF-8"?>\n<testsuite name="bad_inputs" '
                        'tests="1" failures="1" errors="0">\n  <testcase classname="bad_inputs" '
                        'name="setup">\n    <failure message=' +
                        sx.quoteattr(xml_text(f"bad_inputs setup failed: {e}")) + ">" +
                        sx.escape(xml_text(traceback.format_exc())) +
                        "</failure>\n  </testcase>\n</testsuite>\n")
        raise
