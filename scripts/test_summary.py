#!/usr/bin/env python3
"""Counts test results from the JUnit XML files catkin writes and prints `N passed, N failed`.

catkin's `make run_tests` exits 0 even when tests fail, and a gtest inside a rostest shows up twice:
its cases in rosunit-*.xml and a wrapper in rostest-*.xml that says failures="0" even when the gtest
node failed. Cases are counted from every file except the rostest wrappers; from those only failing
cases count (a test node that crashed or timed out leaves nothing else behind).
Exit status: 0 when at least one test ran and none failed, 1 otherwise.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "build/test_results"
    passed, failed, names = 0, 0, []
    files = sorted(glob.glob(os.path.join(root, "**", "*.xml"), recursive=True))
    for path in files:
        base = os.path.basename(path)
        try:
            tree = ET.parse(path)
        except ET.ParseError as e:
            print(f"test_summary: {path}: unreadable result file ({e}): counted as a failure")
            failed += 1
            names.append(path)
            continue
        wrapper = base.startswith("rostest-")
        for case in tree.iter("testcase"):
            bad = case.find("failure") is not None or case.find("error") is not None
            skipped = case.find("skipped") is not None or case.get("status") == "notrun"
            if skipped:
                continue
            if bad:
                failed += 1
                names.append(f"{base}: {case.get('classname', '')}.{case.get('name', '')}")
            elif not wrapper:
                passed += 1
    for n in names:
        print(f"FAILED: {n}")
    print(f"{passed} passed, {failed} failed")
    return 0 if (passed > 0 and failed == 0) else 1


if __name__ == "__main__":
    sys.exit(main())
