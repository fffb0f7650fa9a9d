#!/usr/bin/env bash
# The soak of issue 13: replays a bag in a loop through the nodelet stack (test/rostest/soak.launch:
# b21.launch under sim time, rosbag play --loop) for SOAK_MINUTES and records the nodelet manager's
# resident memory, thread count and open file descriptors every SAMPLE_SECONDS into
# $OUT/soak.csv. Growth is the largest RSS of the last 5 minutes minus the largest of the 5
# minutes after WARMUP_MINUTES; it fails above MAX_GROWTH_KB (2 MB) or when the manager dies.
# Also counts /edgeloc/pose messages in the last minute (the stack still localizes).
# Usage: scripts/soak.sh [BAG]   (default $BUILD/test_bags/mmw4f_short.bag; `make soak`)
# Env: SOAK_MINUTES=30 SAMPLE_SECONDS=10 WARMUP_MINUTES=3 RATE=1.0 BUILD=build OUT=soak_output
# Not part of make test; run it at low priority on a shared machine: nice -n 19 scripts/soak.sh
set -eo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-build}
[[ "$BUILD" = /* ]] || BUILD="$ROOT/$BUILD"
BAG=${1:-$BUILD/test_bags/mmw4f_short.bag}
MIN=${SOAK_MINUTES:-30}
SAMPLE=${SAMPLE_SECONDS:-10}
WARMUP=${WARMUP_MINUTES:-3}
RATE=${RATE:-1.0}
MAX_GROWTH_KB=${MAX_GROWTH_KB:-2048}
OUT=${OUT:-$ROOT/soak_output}
[ -f "$BAG" ] || { echo "soak: $BAG not found (render the test bags: cmake --build $BUILD --target edgeloc_bag_mmw4f_short)" >&2; exit 2; }
[ -f "$BUILD/devel/setup.bash" ] || { echo "soak: $BUILD/devel/setup.bash not found (make build first)" >&2; exit 2; }
mkdir -p "$OUT"
# shellcheck disable=SC1091
set +u; source "$BUILD/devel/setup.bash"; set -u
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost
PORT=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("localhost",0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$PORT
export ROS_LOG_DIR="$OUT/ros_log"
roslaunch --port "$PORT" edgeloc soak.launch bag:="$BAG" rate:="$RATE" > "$OUT/roslaunch.log" 2>&1 &
LAUNCH=$!
stop() { kill -INT "$LAUNCH" 2>/dev/null || true; wait "$LAUNCH" 2>/dev/null || true; }
trap stop EXIT
MGR=""
for _ in $(seq 60); do
  MGR=$(pgrep -P "$LAUNCH" -f "__name:=edgeloc_manager" | head -1 || true)
  [ -n "$MGR" ] && break
  sleep 1
done
[ -n "$MGR" ] || { echo "soak: no nodelet manager started (see $OUT/roslaunch.log)" >&2; exit 1; }
echo "soak: $BAG looped at rate $RATE for $MIN min; nodelet manager pid $MGR; samples in $OUT/soak.csv"
echo "t_s,rss_kb,threads,fds" > "$OUT/soak.csv"
T0=$(date +%s)
END=$((T0 + MIN * 60))
while [ "$(date +%s)" -lt "$END" ]; do
  if [ ! -d "/proc/$MGR" ]; then echo "soak: the nodelet manager (pid $MGR) died after $(( $(date +%s) - T0 )) s (see $OUT/roslaunch.log)" >&2; exit 1; fi
  RSS=$(awk '/^VmRSS:/ {print $2}' "/proc/$MGR/status")
  THR=$(awk '/^Threads:/ {print $2}' "/proc/$MGR/status")
  FDS=$(ls "/proc/$MGR/fd" | wc -l)
  echo "$(( $(date +%s) - T0 )),$RSS,$THR,$FDS" >> "$OUT/soak.csv"
  sleep "$SAMPLE"
done
POSES=$( (timeout 60 rostopic echo -p /edgeloc/pose/header/seq 2>/dev/null || true) | tail -n +2 | wc -l)
/usr/bin/python3 - "$OUT/soak.csv" "$WARMUP" "$MAX_GROWTH_KB" "$POSES" <<'PY'
import csv, sys
rows = [tuple(int(v) for v in r) for r in list(csv.reader(open(sys.argv[1])))[1:]]
warm, limit, poses = float(sys.argv[2]) * 60, int(sys.argv[3]), int(sys.argv[4])
end = rows[-1][0]
base = [r for r in rows if warm <= r[0] < warm + 300]
last = [r for r in rows if r[0] >= end - 300]
if not base or not last:
    sys.exit("soak: too short to measure (needs WARMUP_MINUTES + 10 min)")
b, l = max(r[1] for r in base), max(r[1] for r in last)
after = [r for r in rows if r[0] >= warm]
print(f"soak: {end / 60:.1f} min, {len(rows)} samples; RSS {rows[0][1] / 1024:.1f} MiB at start, "
      f"{b / 1024:.1f} MiB after warm-up (max of {warm / 60:.0f}-{warm / 60 + 5:.0f} min), "
      f"{l / 1024:.1f} MiB at the end (max of the last 5 min): growth {(l - b) / 1024:+.2f} MiB "
      f"(limit {limit / 1024:.1f} MiB)")
print(f"soak: threads {min(r[2] for r in after)}..{max(r[2] for r in after)}, "
      f"fds {min(r[3] for r in after)}..{max(r[3] for r in after)} after warm-up; "
      f"{poses} poses on /edgeloc/pose in the last minute")
ok = l - b <= limit and poses > 0
print("soak: " + ("PASS" if ok else "FAIL"))
sys.exit(0 if ok else 1)
PY
