#!/usr/bin/env bash
# make bench: runs the benchmark programs and prints their figures (docs/benchmarks.md records
# them with these commands). Benchmarks are programs, not tests: nothing here passes or fails on a
# time. Usage: scripts/bench.sh [--json]
set -eo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-build}
[[ "$BUILD" = /* ]] || BUILD="$ROOT/$BUILD"
T="$BUILD/devel/lib/edgeloc"
DATA=${EDGELOC_DATA_DIR:-$ROOT/../shared/data}
JSON=${1:-}
cd "$ROOT"
echo "== vp_benchmark (York Urban, $DATA/yud_train)"
"$T/vp_benchmark" --yud "$DATA/yud_train" --floor $JSON
for half in even odd; do
  echo "== vp_benchmark, $half half (settings were chosen on the even half)"
  "$T/vp_benchmark" --yud "$DATA/yud_train" --half $half --floor $JSON
done
echo "== edge_stereo_pair (real room pairs, $DATA/real_stereo/rtabmap_room)"
for k in 50 60; do
  R="$DATA/real_stereo/rtabmap_room"
  "$T/edge_stereo_pair" --left "$R/left_$k.jpg" --right "$R/right_$k.jpg" --calib "$R" \
    --max-depth 12 --repeat 20 $JSON
done
echo "== bench_perception (edge stereo vs StereoSGBM)"
"$T/bench_perception" $JSON
echo "== bench_localization (registration, global localization in maps/mmw4f)"
"$T/bench_localization" --map maps/mmw4f/map.yaml $JSON
echo "== calib_benchmark (real calibration data)"
"$T/calib_benchmark" --data "$DATA" $JSON
echo "== simulate + localize_bag (23 m hallway run, offline runner)"
mkdir -p "$BUILD/bench"
"$T/simulate" --world maps/mmw4f/world.yaml --scenario maps/mmw4f/scenarios/hallway_people.yaml \
  --calib calib/b21 --out "$BUILD/bench/hallway.bag" --quiet
"$T/localize_bag" --bag "$BUILD/bench/hallway.bag" --out "$BUILD/bench/hallway_result.bag" \
  --initial 1.0,1.0,0.0 --quiet $JSON
"$T/evaluate" --bag "$BUILD/bench/hallway_result.bag" $JSON
