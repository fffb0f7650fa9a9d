#!/usr/bin/env bash
# Builds and runs every gtest and rostest of edgeloc, then prints `N passed, N failed` from the
# result files. Exits non-zero when a test fails or none ran. Called by `make test`, which
# configures the build directory first.
set -eo pipefail
BUILD=${BUILD:-build}
JOBS=${JOBS:-$(nproc)}
# ROS scripts (roslaunch-check, rostest) run with /usr/bin/python3, which has the ROS modules.
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost
# A free port for the masters that rostest starts, so tests never meet a running master.
PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("localhost",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:${PORT}
export EDGELOC_DATA_DIR=${EDGELOC_DATA_DIR:-$(cd "$(dirname "$0")/.." && pwd)/../shared/data}
rm -rf "${BUILD}/test_results"
# Everything and the tests (the test programs, rostest nodes, bags and maps) in one build run.
cmake --build "${BUILD}" -j"${JOBS}" --target all tests
# Every run_tests target, run by ctest side by side: two slots a core, a computing test takes
# two, a real-time rostest one (their slots and order: test/schedule.cmake). ctest runs the same
# commands as `make run_tests` (catkin registers each with it) and keeps going when a test
# fails; failures are counted from the XML below.
(cd "${BUILD}" && ctest -j"$((2 * JOBS))" --output-on-failure) || true
/usr/bin/python3 "$(dirname "$0")/test_summary.py" "${BUILD}/test_results"
