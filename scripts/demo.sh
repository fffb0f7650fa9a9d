#!/usr/bin/env bash
# make demo: simulate a B21 run in a bundled corridor, replay it through the full nodelet stack
# (roslaunch replay.launch: nodelet manager, image_proc, EdgeStereo, MapFusion, Localization,
# robot_state_publisher, rosbag play under sim time), and write to demo_output/: the Table-4
# style report, the error-vs-distance plot, the top-view paths and a headless rviz screenshot.
# Usage: scripts/demo.sh [--site mmw4f] [--scenario hallway_people] [--no-rviz] [--rate 2]
#        [--keep-bag]   (keep demo_output/run.bag, the rendered run: about 1 GB for the hallway)
#        [--realistic]  (simulate --realistic: real camera, calibration error, odometry faults)
set -eo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-build}
[[ "$BUILD" = /* ]] || BUILD="$ROOT/$BUILD"
SITE=mmw4f
SCENARIO=hallway_people
RVIZ=1
RATE=2.0
KEEP_BAG=0
SIM_ARGS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --site) SITE=$2; shift 2 ;;
    --scenario) SCENARIO=$2; shift 2 ;;
    --no-rviz) RVIZ=0; shift ;;
    --rate) RATE=$2; shift 2 ;;
    --keep-bag) KEEP_BAG=1; shift ;;
    --realistic) SIM_ARGS+=(--realistic); shift ;;
    -h|--help) sed -n 2,8p "$0" | sed "s/^# \{0,1\}//"; exit 0 ;;
    *) echo "demo: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
WORLD="$ROOT/maps/$SITE/world.yaml"
MAP="$ROOT/maps/$SITE/map.yaml"
SCEN="$ROOT/maps/$SITE/scenarios/$SCENARIO.yaml"
for f in "$WORLD" "$MAP" "$SCEN"; do
  [ -f "$f" ] || { echo "demo: $f not found (sites: $(ls "$ROOT/maps" | tr '\n' ' '))" >&2; exit 2; }
done
OUT="$ROOT/demo_output"
mkdir -p "$OUT"
TOOLS="$BUILD/devel/lib/edgeloc"
# shellcheck disable=SC1091
set +u; source "$BUILD/devel/setup.bash"; set -u 2>/dev/null || true
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost
PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("localhost",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$PORT
export ROS_LOG_DIR="$OUT/ros_log"

echo "== [1/4] simulating $SCENARIO in maps/$SITE (stereo rendering, odometry drift, people)"
"$TOOLS/simulate" --world "$WORLD" --scenario "$SCEN" --calib "$ROOT/calib/b21" --out "$OUT/run.bag" \
  "${SIM_ARGS[@]}"

pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

if [ "$RVIZ" = 1 ]; then
  DISP=:$((90 + RANDOM % 9))
  Xvfb "$DISP" -screen 0 1280x800x24 -nolisten tcp >/dev/null 2>&1 &
  pids+=($!)
  export DISPLAY=$DISP
fi

echo "== [2/4] replaying through the nodelet stack (roslaunch edgeloc replay.launch, rate $RATE)"
# The operator's "2D Pose Estimate": the scenario's start pose, unless the scenario says it is unknown.
read -r KNOWN SX SY SYAW < <(/usr/bin/python3 -c "
import math, sys, yaml
s = yaml.safe_load(open(sys.argv[1]))
st = s.get('start', {})
print('true' if s.get('start_known', True) else 'false', st.get('x', 0), st.get('y', 0),
      math.radians(st.get('theta_deg', 0)))" "$SCEN")
echo "   initial pose known: $KNOWN ($SX, $SY, $SYAW rad)"
DURATION=$(/usr/bin/python3 -c "import rosbag,sys; b=rosbag.Bag(sys.argv[1]); print(int(b.get_end_time()-b.get_start_time()))" "$OUT/run.bag")
roslaunch edgeloc replay.launch bag:="$OUT/run.bag" map:="$MAP" rate:="$RATE" \
  rviz:=$([ "$RVIZ" = 1 ] && echo true || echo false) record:="$OUT/result.bag" \
  initial_pose_known:="$KNOWN" initial_x:="$SX" initial_y:="$SY" initial_yaw:="$SYAW" \
  >"$OUT/replay.log" 2>&1 &
LAUNCH=$!
pids+=($LAUNCH)
start=$(date +%s)
shot_at=$(/usr/bin/python3 -c "print(int($DURATION / $RATE * 0.9) + 6)")
shot=0
while kill -0 $LAUNCH 2>/dev/null; do
  sleep 5
  el=$(( $(date +%s) - start ))
  last=$(grep -o 'edgeloc: [a-z_]* .*' "$OUT/replay.log" 2>/dev/null | tail -1 || true)
  echo "   ${el}s of ~$(/usr/bin/python3 -c "print(int($DURATION / $RATE) + 5)")s  ${last}"
  if [ "$RVIZ" = 1 ] && [ $shot = 0 ] && [ $el -ge "$shot_at" ]; then
    xwd -root -silent -display "$DISPLAY" | /usr/bin/convert xwd:- "$OUT/rviz.png" && shot=1 \
      && echo "   rviz screenshot: demo_output/rviz.png"
  fi
done
wait $LAUNCH || true
sleep 1

echo "== [3/4] evaluating against ground truth"
"$TOOLS/evaluate" --bag "$OUT/result.bag" --csv-out "$OUT/cycles.csv" | tee "$OUT/report.txt"
"$TOOLS/evaluate" --bag "$OUT/result.bag" --json --tum-out "$OUT/trajectory" > "$OUT/report.json"

echo "== [4/4] plots"
/usr/bin/python3 "$ROOT/scripts/plot_evaluation.py" "$OUT/cycles.csv" --map "$MAP" \
  --title "edgeloc: $SCENARIO in maps/$SITE (nodelet stack, rosbag replay)" --out "$OUT/evaluation.png"
echo "demo_output/: report.txt report.json trajectory_*.tum $(cd "$OUT" && ls *.png | tr '\n' ' ')"
# The rendered run is raw mono8 stereo pairs (about 1 GB for the 163 s hallway run).
BAG_SIZE=$(du -h "$OUT/run.bag" | cut -f1)
if [ "$KEEP_BAG" = 1 ]; then
  echo "demo_output/run.bag ($BAG_SIZE) kept (--keep-bag): replay it with roslaunch edgeloc replay.launch bag:=\$PWD/demo_output/run.bag"
else
  rm -f "$OUT/run.bag"
  echo "demo_output/run.bag ($BAG_SIZE) removed (make demo ARGS=--keep-bag keeps it); result.bag holds the poses"
fi
