#!/usr/bin/python3
"""The project's dependency declarations against what it uses (issue 18), without a ROS master:

  package_xml_keys    every rosdep key of package.xml resolves (test/deps/rosdep_keys.yaml, an
                      excerpt of rosdep's databases; checked against Debian's debian.yaml where
                      python3-rosdep2 is installed) to a Debian package that
                      scripts/install_deps.sh installs
  cmake_declared      every package CMakeLists.txt (and the files it includes) finds with
                      find_package, and every catkin component, is declared in package.xml
  command_<name>      every command README.md and docs/ show (in code) is one this script knows,
                      its Debian package is in scripts/install_deps.sh, and its --help (or a dry
                      form) runs; `rosrun edgeloc X` names a tool or script that exists and whose
                      --help exits 0; `roslaunch edgeloc X.launch` names a launch file that exists
(Every tool's --help and an unknown option are the bad-input suite's cases cli_<tool>_help and
cli_<tool>_unknown_option, test/bad_inputs/bad_inputs.py.)

usage: deps_check.py --src DIR [--bin DIR] [--xml FILE] [--evo-venv DIR]
One JUnit testcase per check (scripts/test_summary.py counts them).
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import xml.sax.saxutils as sx

import catkin_pkg.package
import yaml

# Command word in the docs -> (Debian package, dry form). A dry form of None: the executable
# must exist (GUI programs need a display for anything else).
SYSTEM_COMMANDS = {
    "rosservice": ("python3-rosservice", ["rosservice", "call", "-h"]),
    "rostopic": ("python3-rostopic", ["rostopic", "hz", "-h"]),
    "rosnode": ("python3-rosnode", ["rosnode", "list", "-h"]),
    "rosparam": ("python3-rosparam", ["rosparam", "load", "-h"]),
    "rosbag": ("python3-rosbag", ["rosbag", "reindex", "-h"]),
    "roslaunch": ("python3-roslaunch", ["roslaunch", "-h"]),
    "rostest": ("python3-rostest", ["rostest", "-h"]),
    "rosrun": ("rosbash", ["rosrun", "-h"]),
    "catkin_test_results": ("catkin", ["catkin_test_results", "-h"]),
    "catkin_make": ("catkin", ["catkin_make", "-h"]),
    "ctest": ("cmake", ["ctest", "--version"]),
    "cmake": ("cmake", ["cmake", "--version"]),
    "rviz": ("rviz", None),
    "Xvfb": ("xvfb", ["Xvfb", "-help"]),
    "xwd": ("x11-apps", None),
    "clang-format": ("clang-format", ["clang-format", "--version"]),
    # `rosrun dynamic_reconfigure dynparam ...` (docs/live_tuning.md)
    "dynparam": ("python3-dynamic-reconfigure",
                 ["/usr/lib/dynamic_reconfigure/dynparam", "set", "-h"]),
}
# Commands the docs show that `make deps` deliberately does not install: word -> why.
NOT_BY_MAKE_DEPS = {
    "rosdep": "python3-rosdep2 (for a catkin workspace user): until `rosdep update` has run (it "
              "needs the network) rospkg prints 'the rosdep view is empty' on every manifest it "
              "parses, so the project's machines go without it",
    "rqt_reconfigure": "not packaged in Debian 12 (no rqt); docs/live_tuning.md says to run it "
                       "from a ROS installation that has it, and shows dynparam, which is",
}
# `rosrun PKG EXE` of another package in the docs -> the command word checked for it.
ROSRUN_OTHER = {("dynamic_reconfigure", "dynparam"): "dynparam",
                ("rqt_reconfigure", "rqt_reconfigure"): "rqt_reconfigure"}
# Python modules the README's service calls need from a script (std_srvs from Python).
PYTHON_MODULES = {"std_srvs.srv": "python3-std-srvs", "dynamic_reconfigure.client":
                  "python3-dynamic-reconfigure", "rosbag": "python3-rosbag"}
# evo is a pip package (scripts/install_evo.sh, `make evo`), not a Debian one.
EVO_COMMANDS = {"evo_ape", "evo_rpe", "evo_traj", "evo_res", "evo_config"}
# A rosdep key whose Debian package is a metapackage of which install_deps.sh installs the parts
# the build uses: key -> those parts.
METAPACKAGE_PARTS = {"mrpt": ["libmrpt-maps-dev", "libmrpt-opengl-dev", "libmrpt-ros1bridge-dev"]}
# CMake package names (find_package) -> rosdep key; None: part of the toolchain.
CMAKE_TO_KEY = {"OpenCV": "libopencv-dev", "Eigen3": "eigen", "yaml-cpp": "yaml-cpp",
                "mrpt-maps": "mrpt", "mrpt-opengl": "mrpt", "mrpt-ros1bridge": "mrpt",
                "VISP": "visp", "Threads": None, "catkin": "catkin", "GTest": "gtest"}
DOCS = ["README.md", "maps/README.md", "launch/params/README.md"]


def install_deps_packages(src):
    text = open(os.path.join(src, "scripts/install_deps.sh")).read()
    m = re.search(r"^PKGS=\((.*?)^\)", text, re.S | re.M)
    return set(re.sub(r"#[^\n]*", "", m.group(1)).split())


def package_keys(src):
    pk = catkin_pkg.package.parse_package(os.path.join(src, "package.xml"))
    deps = (pk.buildtool_depends + pk.build_depends + pk.build_export_depends +
            pk.exec_depends + pk.test_depends)
    return sorted({d.name for d in deps})


def check_package_xml(src):
    errors = []
    table = yaml.safe_load(open(os.path.join(src, "test/deps/rosdep_keys.yaml")))
    pkgs = install_deps_packages(src)
    debian_db = "/usr/share/python3-rosdep2/debian.yaml"
    deb = yaml.safe_load(open(debian_db)) if os.path.exists(debian_db) else {}
    for key in package_keys(src):
        if key not in table:
            errors.append(f"package.xml key '{key}' is not in test/deps/rosdep_keys.yaml (look it "
                          "up in rosdep's debian.yaml / base.yaml and add it)")
            continue
        if key in deb and deb[key].get("debian") != table[key]:
            errors.append(f"'{key}': rosdep_keys.yaml says {table[key]}, {debian_db} says "
                          f"{deb[key].get('debian')}")
        have = [p for p in table[key] + METAPACKAGE_PARTS.get(key, []) if p in pkgs]
        if not have:
            errors.append(f"rosdep key '{key}' -> {table[key]}: none of them is installed by "
                          "scripts/install_deps.sh")
    return errors


def cmake_packages(src):
    text = ""
    for f in ["CMakeLists.txt"] + glob.glob(os.path.join(src, "test/**/*.cmake"), recursive=True):
        text += open(os.path.join(src, f)).read() + "\n"
    text = re.sub(r"#[^\n]*", "", text)
    variables = {m.group(1): m.group(2).split()
                 for m in re.finditer(r"set\((\w+)\s+([^)]*)\)", text)}
    found = set()
    for m in re.finditer(r"find_package\(\s*([\w-]+)([^)]*)\)", text):
        name, rest = m.group(1), m.group(2)
        if name == "catkin" and "COMPONENTS" in rest:
            for w in rest.split("COMPONENTS", 1)[1].split():
                v = re.fullmatch(r"\$\{(\w+)\}", w)
                found.update(variables.get(v.group(1), []) if v else [w])
        found.add(name)
    if "catkin_add_gtest" in text:
        found.add("GTest")
    return found


def check_cmake(src):
    keys = set(package_keys(src))
    errors = []
    for name in sorted(cmake_packages(src)):
        key = CMAKE_TO_KEY.get(name, name if name.islower() else "?")
        if key is None:
            continue
        if key == "?":
            errors.append(f"CMakeLists.txt finds {name}: add its rosdep key to CMAKE_TO_KEY in "
                          "test/deps/deps_check.py and to package.xml")
        elif key not in keys:
            errors.append(f"CMakeLists.txt finds {name} but package.xml does not declare '{key}'")
    return errors


def code_text(src):
    """The code of the docs: fenced blocks and inline `code`, one string per file."""
    out = {}
    for f in DOCS + sorted(os.path.relpath(p, src) for p in glob.glob(os.path.join(src, "docs/*.md"))):
        path = os.path.join(src, f)
        if not os.path.exists(path):
            continue
        t = open(path).read()
        blocks = re.findall(r"```[^\n]*\n(.*?)```", t, re.S)
        rest = re.sub(r"```[^\n]*\n.*?```", "", t, flags=re.S)
        spans = re.findall(r"`([^`\n]+)`", rest)
        out[f] = "\n".join(blocks + spans)
    return out


def doc_commands(src, tools):
    """{command: [files]} for system commands, edgeloc tools/scripts and launch files."""
    found = {}
    words = sorted(set(SYSTEM_COMMANDS) | EVO_COMMANDS | set(NOT_BY_MAKE_DEPS), key=len,
                   reverse=True)
    word_re = re.compile(r"(?:^|[\s;|&(])(" + "|".join(map(re.escape, words)) + r")(?=\s|$)", re.M)
    for f, code in code_text(src).items():
        for m in word_re.finditer(code):
            found.setdefault(m.group(1), set()).add(f)
        for m in re.finditer(r"rosrun\s+edgeloc\s+([\w.]+)", code):
            found.setdefault("edgeloc:" + m.group(1), set()).add(f)
        for m in re.finditer(r"rosrun[ \t]+(\w+)[ \t]+([\w.]+)", code):
            if m.group(1) != "edgeloc":
                found.setdefault(ROSRUN_OTHER.get((m.group(1), m.group(2)),
                                                  f"rosrun:{m.group(1)}/{m.group(2)}"),
                                 set()).add(f)
        for m in re.finditer(r"(?:^|\s)(?:[\w.-]+/)*devel/lib/edgeloc/(\w+)", code, re.M):
            found.setdefault("edgeloc:" + m.group(1), set()).add(f)
        for m in re.finditer(r"(?:^|[\s(])scripts/([\w]+\.(?:py|sh))", code, re.M):
            found.setdefault("script:" + m.group(1), set()).add(f)
        for m in re.finditer(r"(?:^|[\s(])(\w+\.py)(?=[\s)]|$)", code, re.M):
            if os.path.exists(os.path.join(src, "scripts", m.group(1))):
                found.setdefault("script:" + m.group(1), set()).add(f)
        for m in re.finditer(r"roslaunch\s+edgeloc\s+([\w.]+\.launch)", code):
            found.setdefault("launch:" + m.group(1), set()).add(f)
        for line in code.splitlines():  # a code line that starts with a tool's name
            w = line.strip().split()
            if w and w[0] in tools:
                found.setdefault("edgeloc:" + w[0], set()).add(f)
    return found


def run(cmd, env=None, timeout=60):
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                           timeout=timeout, stdin=subprocess.DEVNULL)
        return p.returncode, p.stdout.decode(errors="replace")
    except FileNotFoundError:
        return 127, f"{cmd[0]}: not found"
    except subprocess.TimeoutExpired:
        return 124, f"{' '.join(cmd)}: timed out after {timeout} s"


def check_command(name, src, bin_dir, evo_venv, pkgs, env):
    if name.startswith("launch:"):
        f = os.path.join(src, "launch", name.split(":", 1)[1])
        return [] if os.path.exists(f) else [f"{f} does not exist"]
    if name.startswith("edgeloc:") or name.startswith("script:"):
        exe = name.split(":", 1)[1]
        if exe.endswith(".py"):
            cmd = ["/usr/bin/python3", os.path.join(src, "scripts", exe), "--help"]
        elif exe.endswith(".sh"):
            return [] if os.path.exists(os.path.join(src, "scripts", exe)) else [
                f"scripts/{exe} does not exist"]
        else:
            if not bin_dir:
                return []
            cmd = [os.path.join(bin_dir, exe), "--help"]
            if not os.path.exists(cmd[0]):
                return [f"{exe}: no such tool in {bin_dir}"]
            if exe.endswith("_tests"):  # a gtest program (CMakeLists.txt): it lists its tests
                rc, out = run([cmd[0], "--gtest_list_tests"], env)
                return [] if rc == 0 and "." in out else [
                    f"{cmd[0]} --gtest_list_tests exited {rc}: {out[-300:]}"]
        rc, out = run(cmd, env)
        if rc != 0 or "usage" not in out.lower():
            return [f"{' '.join(cmd)} exited {rc} (want 0 and a usage text): {out[-300:]}"]
        return []
    if name in EVO_COMMANDS:
        exe = os.path.join(evo_venv, "bin", name) if evo_venv else ""
        if not exe or not os.path.exists(exe):
            return ["SKIP: evo is not installed (make evo)"]
        rc, out = run([exe, "-h"], env, timeout=120)
        return [] if rc == 0 else [f"{exe} -h exited {rc}: {out[-300:]}"]
    if name.startswith("rosrun:"):
        return [f"`rosrun {name[7:].replace('/', ' ')}` in the docs: add it to ROSRUN_OTHER in "
                "test/deps/deps_check.py with the package that provides it"]
    if name in NOT_BY_MAKE_DEPS:
        print(f"note: {name}: not installed by make deps: {NOT_BY_MAKE_DEPS[name]}")
        return []
    pkg, dry = SYSTEM_COMMANDS[name]
    errors = []
    if pkg not in pkgs:
        errors.append(f"{name} needs Debian's {pkg}, which scripts/install_deps.sh does not install")
    if dry is None:
        rc, out = run(["sh", "-c", f"command -v {name}"], env)
        if rc != 0:
            errors.append(f"{name}: not on PATH (install {pkg})")
    else:
        rc, out = run(dry, env)
        if rc != 0:
            errors.append(f"{' '.join(dry)} exited {rc} (install {pkg}): {out[-300:]}")
    return errors


def check_python_modules(pkgs, env):
    errors = []
    for mod, pkg in PYTHON_MODULES.items():
        if pkg not in pkgs:
            errors.append(f"Python module {mod} needs {pkg}, not in scripts/install_deps.sh")
        rc, out = run(["/usr/bin/python3", "-c", f"import {mod}"], env)
        if rc != 0:
            errors.append(f"/usr/bin/python3 cannot import {mod} (install {pkg}): {out[-200:]}")
    return errors


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--src", required=True, help="the repository")
    ap.add_argument("--bin", help="the built tools (build/devel/lib/edgeloc)")
    ap.add_argument("--xml", help="JUnit result file")
    ap.add_argument("--evo-venv", help="evo's virtual environment (scripts/install_evo.sh)")
    a = ap.parse_args()
    env = dict(os.environ, PATH="/usr/bin:/bin:" + os.environ.get("PATH", ""),
               ROS_HOSTNAME="localhost", QT_QPA_PLATFORM="offscreen")
    tools = {os.path.splitext(os.path.basename(p))[0]
             for p in glob.glob(os.path.join(a.src, "src/tools/*.cpp"))}
    pkgs = install_deps_packages(a.src)
    cases = [("package_xml_keys", check_package_xml(a.src)), ("cmake_declared", check_cmake(a.src)),
             ("python_modules", check_python_modules(pkgs, env))]
    found = doc_commands(a.src, tools)
    for name in sorted(found):
        errs = check_command(name, a.src, a.bin, a.evo_venv, pkgs, env)
        cases.append(("command_" + re.sub(r"\W", "_", name), errs))
    failed = skipped = 0
    xml = []
    for case, errs in cases:
        skip = errs and all(e.startswith("SKIP") for e in errs)
        status = "skipped" if skip else ("FAILED" if errs else "ok")
        print(f"{status:8} {case}" + ("" if not errs else "\n    " + "\n    ".join(errs)))
        body = ""
        if skip:
            skipped += 1
            body = f'<skipped message={sx.quoteattr(errs[0])}/>'
        elif errs:
            failed += 1
            body = f'<failure message={sx.quoteattr(errs[0][:200])}>{sx.escape(chr(10).join(errs))}</failure>'
        xml.append(f'  <testcase classname="deps" name="{case}">{body}</testcase>')
    print(f"deps_check: {len(cases) - failed - skipped} passed, {failed} failed, {skipped} skipped")
    if a.xml:
        os.makedirs(os.path.dirname(os.path.abspath(a.xml)), exist_ok=True)
        with open(a.xml, "w") as f:
            f.write(f'<?xml version="1.0" encoding="utf-8"?>\n<testsuite name="deps" tests="{len(cases)}" '
                    f'failures="{failed}" skipped="{skipped}" errors="0">\n' + "\n".join(xml) +
                    "\n</testsuite>\n")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
