#!/usr/bin/env bash
# The offline runner's test: localize_bag on a simulated bag, then check_poses on its output (the
# core PoseChecker that the rostests' pose_checker_node uses). Registered in
# test/rostest/rostests.cmake; writes a JUnit result for catkin's run_tests.
# usage: offline_check.sh BIN_DIR IN.bag OUT.bag RESULT.xml NAME [localize_bag args] -- [check_poses args]
set -eo pipefail
bin=$1 in=$2 out=$3 xml=$4 name=$5
shift 5
loc=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do loc+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
mkdir -p "$(dirname "$xml")"
# localize_bag exits 1 when it wrote no pose; check_poses then says so in the result.
"$bin/localize_bag" --bag "$in" --out "$out" --quiet "${loc[@]}" || true
exec "$bin/check_poses" --bag "$out" --name "$name" --xml "$xml" "$@"
