#!/usr/bin/env bash
# The mapping run's test (issue 16), as a user runs it (docs/mapping.md): the walls of a floor
# plan (the bundled map exported with map_to_plan, read back with plan_to_map), one drive
# (build_map), the learned map scored against the world (map_quality), then a second, different
# run localized on it (localize_bag + check_poses). Registered in test/rostest/rostests.cmake;
# writes a JUnit result (one testcase a step) beside check_poses' own.
# usage: mapping_check.sh BIN_DIR SRC_DIR WORK_DIR MAP_BAG TEST_BAG RESULT.xml
set -uo pipefail
bin=$1 src=$2 work=$3 map_bag=$4 test_bag=$5 xml=$6
mkdir -p "$work" "$(dirname "$xml")"
cases=()
fail=0
# case NAME OK MESSAGE
record() {
  local msg
  msg=$(printf '%s' "$3" | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g')
  if [ "$2" = 1 ]; then
    cases+=("<testcase classname=\"mapping\" name=\"$1\"><system-out>$msg</system-out></testcase>")
  else
    cases+=("<testcase classname=\"mapping\" name=\"$1\"><failure message=\"$msg\"/></testcase>")
    fail=1
  fi
  echo "mapping_check: $1: $([ "$2" = 1 ] && echo ok || echo FAILED): $3"
}
write_xml() {
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<testsuite name=\"mapping\" tests=\"${#cases[@]}\" failures=\"$fail\" errors=\"0\">"
    printf '%s\n' "${cases[@]}"
    echo '</testsuite>'
  } > "$xml"
}
trap write_xml EXIT
common=(--calib "$src/calib/b21" --params "$src/launch/params")

# 1. The floor plan: walls only, through map_server's format and back.
if "$bin/map_to_plan" --map "$src/maps/mmw4f/map.yaml" --out "$work/plan/plan.yaml" > "$work/map_to_plan.log" 2>&1 &&
   "$bin/plan_to_map" --plan "$work/plan/plan.yaml" --out "$work/walls.yaml" > "$work/plan_to_map.log" 2>&1; then
  walls=$(grep -c '^  - {a:' "$work/walls.yaml" || true)
  edges=$(/usr/bin/python3 -c "import yaml,sys; print(len(yaml.safe_load(open(sys.argv[1]))['edges'] or []))" "$work/walls.yaml")
  ok=0; [ "$walls" -ge 10 ] && [ "$edges" = 0 ] && ok=1
  record plan_walls $ok "$walls walls, $edges edges from the plan image"
else
  record plan_walls 0 "map_to_plan / plan_to_map failed: $(tail -2 "$work"/plan_to_map.log "$work"/map_to_plan.log)"
  exit 1
fi

# 2. The mapping run from the known start.
if ! "$bin/build_map" --bag "$map_bag" --walls "$work/walls.yaml" --initial 1.0,1.0,0 \
    --out "$work/learned.yaml" --keep-perception "$work/perception.bag" --png "$work/learned.png" \
    "${common[@]}" --quiet --json > "$work/build_map.json" 2> "$work/build_map.log"; then
  record build_map 0 "build_map failed: $(tail -3 "$work/build_map.log")"
  exit 1
fi
read -r n_edges perr_max rtf < <(/usr/bin/python3 -c "
import json,sys; j=json.load(open(sys.argv[1])); print(j['edges'], j['path_error_max_m'], j['realtime_factor'])" "$work/build_map.json")
ok=$(/usr/bin/python3 -c "print(int($n_edges >= 40 and $perr_max <= 0.06))")
record build_map "$ok" "$n_edges edges learned, keyframe path max error $perr_max m (at most 0.06), ${rtf}x real time"

# 3. The learned map against the world's true edges, seen from 1-4 m on the drive.
if "$bin/map_quality" --map "$work/learned.yaml" --truth "$src/maps/mmw4f/world.yaml" \
    --bag "$work/perception.bag" --json > "$work/map_quality.json" 2> "$work/map_quality.log"; then
  read -r prec rec med < <(/usr/bin/python3 -c "
import json,sys; j=json.load(open(sys.argv[1])); print(j['precision'], j['recall'], j['error_median_m'])" "$work/map_quality.json")
  ok=$(/usr/bin/python3 -c "print(int($prec >= 0.93 and $rec >= 0.75 and $med <= 0.025))")
  record map_quality "$ok" "precision $prec (at least 0.93), recall $rec (at least 0.75), median error $med m (at most 0.025)"
else
  record map_quality 0 "map_quality failed: $(tail -3 "$work/map_quality.log")"
fi

# 4. Another run (other seed, person and head motion) localized on the learned map.
"$bin/localize_bag" --bag "$test_bag" --out "$work/on_learned.bag" --map "$work/learned.yaml" \
  "${common[@]}" --initial 1.0,1.0,0 --quiet > "$work/localize_bag.log" 2>&1 || true
write_xml
trap - EXIT
exec "$bin/check_poses" --bag "$work/on_learned.bag" --name mapping_localize_on_learned \
  --xml "${xml%.xml}-localize.xml" --max-position-error 0.06 --min-poses 20
