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
# With --tum-out PREFIX, both TUM files must hold poses (evo reads them; docs/trajectories.md).
for ((k = 0; k < ${#loc[@]}; ++k)); do
  if [ "${loc[k]}" = "--tum-out" ]; then
    for f in "${loc[k+1]}_estimate.tum" "${loc[k+1]}_truth.tum"; do
      n=$(grep -vc '^#' "$f" 2>/dev/null || true)
      if [ "${n:-0}" -lt 10 ]; then
        echo "offline_check: $f: ${n:-no} poses (localize_bag --tum-out)" >&2
        exit 1
      fi
    done
  fi
done
exec "$bin/check_poses" --bag "$out" --name "$name" --xml "$xml" "$@"
