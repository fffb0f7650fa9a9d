#!/usr/bin/env bash
# The gtests and the offline-runner tests (localize_bag + check_poses on simulated bags) built with
# AddressSanitizer + UndefinedBehaviorSanitizer (-DEDGELOC_SANITIZE=ON) in their own build
# directory (build-asan), then `N passed, N failed` from the result files. Any sanitizer report
# fails its test (UBSan aborts, ASan aborts by default). The rostests are left out: an
# uninstrumented nodelet manager cannot load ASan libraries. Called by `make test-sanitize`
# [BAGS_FROM=build/test_bags]; figures in docs/hardening.md.
set -eo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build-asan}
JOBS=${JOBS:-$(nproc)}
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost
PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("localhost",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:${PORT}
export EDGELOC_DATA_DIR=${EDGELOC_DATA_DIR:-$(pwd)/../shared/data}
supp=$(pwd)/scripts/sanitize.supp
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=${supp}:print_suppressions=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
start=$(date +%s)
# Configured every time: the test list is globbed, and an old build-asan/ would not know a test
# added since (make: "No rule to make target ...").
cmake -S . -B "${BUILD}" -DCATKIN_ENABLE_TESTING=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DEDGELOC_SANITIZE=ON -DPYTHON_EXECUTABLE=/usr/bin/python3 -DPython3_EXECUTABLE=/usr/bin/python3 \
  > /dev/null
# The gtest programs (edgeloc_gtests), the offline tools, the four bags the offline tests replay
# and their surveyed maps.
bags=(edgeloc_bag_mmw4f_short edgeloc_bag_mmw4f_hallway_people edgeloc_bag_office_l_short
  edgeloc_bag_mmw4f_kidnap)
# The surveyed test maps of the offline tests on perturbed maps (make_map).
maps=(edgeloc_map_mmw4f_surveyed_s1 edgeloc_map_mmw4f_surveyed_s2)
make -C "${BUILD}" -j"${JOBS}" edgeloc_gtests localize_bag check_poses simulate make_map
# BAGS_FROM=DIR: take the bags from another build's test_bags (rendered by an uninstrumented
# simulate from the same sources) instead of rendering them under the sanitizers; they are
# touched so that make sees them up to date.
if [ -n "${BAGS_FROM:-}" ]; then
  mkdir -p "${BUILD}/test_bags"
  for b in "${bags[@]}"; do
    f=${b#edgeloc_bag_}.bag
    cp "${BAGS_FROM}/${f}" "${BUILD}/test_bags/${f}"
    touch "${BUILD}/test_bags/${f}"
  done
  echo "test-sanitize: bags copied from ${BAGS_FROM}"
fi
make -C "${BUILD}" -j"${JOBS}" "${bags[@]}" "${maps[@]}"
rm -rf "${BUILD}/test_results"
# Failures are counted from the XML files below.
make -C "${BUILD}" -j1 run_tests_edgeloc_gtest run_tests_edgeloc_offline || true
echo "test-sanitize: $(($(date +%s) - start)) s wall-clock (build and run)"
/usr/bin/python3 scripts/test_summary.py "${BUILD}/test_results"
