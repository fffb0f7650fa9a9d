#!/usr/bin/env bash
# Walls in the match (issue 17), side by side: the same bags localized with the wall segments
# (use_walls: true, the shipped launch/params) and without (use_walls: false), on the exact map and
# on a surveyed one (make_map: 1 cm survey noise, 5 % missing and 5 % extra edges, seed 1). Prints
# per run the mean / max position error, the mean heading error, the max lateral error (across the
# true heading), the max lateral error in the plain stretch of twin_wings' corridor C (nothing
# within the 4 m stereo range ahead from y = 10.5 to 6.1, maps/twin_wings/world.yaml) and the lost
# cycles; with --json one JSON object per run, one per line. A benchmark, not a test.
#   scripts/bench_walls.sh [--json]      (BUILD=build, BAGS=$BUILD/bench_walls)
set -eo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${BUILD:-build}
[[ "$BUILD" = /* ]] || BUILD="$ROOT/$BUILD"
T="$BUILD/devel/lib/edgeloc"
BAGS=${BAGS:-$BUILD/bench_walls}
JSON=0
[[ "${1:-}" == "--json" ]] && JSON=1
cd "$ROOT"
mkdir -p "$BAGS/params_nowalls" "$BAGS/runs"
cp launch/params/*.yaml "$BAGS/params_nowalls/"
sed -i 's/^use_walls: true/use_walls: false/' "$BAGS/params_nowalls/localization.yaml"
grep -q '^use_walls: false' "$BAGS/params_nowalls/localization.yaml" ||
  { echo "bench_walls: launch/params/localization.yaml has no 'use_walls: true' line" >&2; exit 2; }

# site scenario initial-pose region (x0,y0,x1,y1 or -)
RUNS=(
  "twin_wings loop_people 1.0,1.0,0.0 0,6.1,2,10.5"
  "mmw4f hallway_people 1.0,1.0,0.0 -"
  "office_l l_corridor_people 1.0,0.9,0.0 -"
)
[[ $JSON == 1 ]] || printf '%-28s %-9s %-6s %8s %8s %8s %9s %11s %6s\n' run map walls mean_cm \
  max_cm head_dg lat_max_cm plain_lat_cm lost
for r in "${RUNS[@]}"; do
  read -r site scen init region <<<"$r"
  bag="$BAGS/$site/$scen.bag"
  if [[ ! -f "$bag" ]]; then
    mkdir -p "$BAGS/$site"
    echo "bench_walls: rendering $site/$scen" >&2
    "$T/simulate" --world "maps/$site/world.yaml" --scenario "maps/$site/scenarios/$scen.yaml" \
      --calib calib/b21 --out "$bag.part" --quiet
    mv "$bag.part" "$bag"
  fi
  surveyed="$BAGS/$site/map_combined_s1.yaml"
  [[ -f "$surveyed" ]] || "$T/make_map" --world "maps/$site/world.yaml" --out "$surveyed" \
    --survey-noise 0.01 --missing 0.05 --extra 0.05 --seed 1 >/dev/null
  for map in exact combined; do
    m="maps/$site/map.yaml"
    [[ $map == combined ]] && m="$surveyed"
    for walls in on off; do
      params=launch/params
      [[ $walls == off ]] && params="$BAGS/params_nowalls"
      out="$BAGS/runs/${site}_${scen}_${map}_$walls.bag"
      "$T/localize_bag" --bag "$bag" --out "$out" --map "$m" --calib calib/b21 \
        --params "$params" --initial "$init" --quiet >/dev/null 2>"${out%.bag}.log"
      reg=()
      [[ $region != - ]] && reg=(--region "$region")
      js=$("$T/evaluate" --bag "$out" --json "${reg[@]}")
      rm -f "$out"
      /usr/bin/python3 - "$site/$scen" "$map" "$walls" "$JSON" "$js" <<'EOF'
import json, sys
run, m, walls, as_json, js = sys.argv[1:]
s = json.loads(js)
row = {"run": run, "map": m, "walls": walls == "on",
       "mean_position_error_m": s["mean_position_error_m"],
       "max_position_error_m": s["max_position_error_m"],
       "mean_heading_error_deg": s["mean_heading_error_deg"],
       "max_lateral_error_m": s["max_lateral_error_m"],
       "region_cycles": s["region_cycles"],
       "region_max_lateral_error_m": s["region_max_lateral_error_m"],
       "lost_cycles": s["lost_cycles"], "cycles": s["cycles"]}
if as_json == "1":
    print(json.dumps(row))
else:
    plain = "%.1f" % (100 * row["region_max_lateral_error_m"]) if row["region_cycles"] else "-"
    print("%-28s %-9s %-6s %8.1f %8.1f %8.2f %9.1f %11s %6d" % (
        run, m, walls, 100 * row["mean_position_error_m"], 100 * row["max_position_error_m"],
        row["mean_heading_error_deg"], 100 * row["max_lateral_error_m"], plain,
        row["lost_cycles"]))
EOF
    done
  done
done
