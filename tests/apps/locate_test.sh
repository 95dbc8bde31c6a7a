#!/usr/bin/env bash
# rftaxis locate end to end (issue 23): the Kolakowski test run with the flat's map, its outputs, the
# honesty check, and every bad input with its exit code and message.
# Usage: locate_test.sh RFTAXIS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/check_lib.sh"
surveys="$src/examples/surveys"
flat="$src/bench/flat/anchor1.yaml"

# A real robot's drive, two anchors, with the floor plan and the truth for scoring.
check real_drive 0 "$bin" locate "$surveys/kolakowski_flat_test.csv" --scenario "$flat" --nodes "$surveys/kolakowski_flat_anchors.csv" \
  --node anchor3 --node anchor6 --grid 0.2 --out "$work/real"
expect_in real_drive_table "$work/real_drive.out" "^anchor6 "
expect_in real_drive_json "$work/real/locate.json" '"inside_90"'
expect_in real_drive_baseline "$work/real/locate.json" '"free log-distance fit'
for f in posterior_anchor3.png posterior_anchor6.png curve_anchor6.png; do
  if [[ -s "$work/real/$f" ]]; then passes=$((passes + 1)); else echo "FAIL real_drive: $f missing"; failures=$((failures + 1)); fi
done
# No floor plan: the drive's extent plus the margin.
check no_floor 0 "$bin" locate "$surveys/kolakowski_flat_test.csv" --node anchor2 --grid 0.25 --json --curve-step 0
expect_in no_floor_json "$work/no_floor.out" '"floor": "the readings'"'"' extent"'
# The honesty check in a synthetic world.
check simulate 0 "$bin" locate --simulate 3 --scenario "$src/examples/flat.yaml" --random-node --path 15 --grid 0.25
expect_in simulate_summary "$work/simulate.out" "inside 90 % region"

# Bad input: exit 2, FILE:LINE: KEY: REASON.
check unknown_node 2 "$bin" locate "$surveys/kolakowski_flat_test.csv" --node nope
expect_in unknown_node_msg "$work/unknown_node.err" "kolakowski_flat_test.csv: --node: node 'nope' has no readings in the survey"
printf 'x_m,y_m,node,rssi_dbm\n' >"$work/few.csv"
for i in $(seq 1 9); do printf '%s,0,a,-50\n' "$i" >>"$work/few.csv"; done
check few_readings 2 "$bin" locate "$work/few.csv"
expect_in few_readings_msg "$work/few_readings.err" "few.csv:2: node: node 'a' has 9 readings, fewer than the 10 a belief needs"
check huge_grid 2 "$bin" locate "$surveys/kolakowski_flat_test.csv" --bounds 0,0,300,300 --grid 0.05
expect_in huge_grid_msg "$work/huge_grid.err" "<command line>: --grid: .* needs [0-9.e+]* MB"
check bad_heights 2 "$bin" locate "$surveys/kolakowski_flat_test.csv" --heights 0:100:10
expect_in bad_heights_msg "$work/bad_heights.err" "<command line>: --heights: every height must be in \[-20, 50\] m"
check bad_heights_text 2 "$bin" locate "$surveys/kolakowski_flat_test.csv" --heights 0:x:1
check bad_bounds 2 "$bin" locate "$surveys/kolakowski_flat_test.csv" --bounds 3,3,1,1
check map_short 2 "$bin" locate "$surveys/kolakowski_flat_test.csv" --scenario "$flat" --bounds -5,-5,12,10
expect_in map_short_msg "$work/map_short.err" "world.map: the map covers"
check simulate_needs_scenario 2 "$bin" locate --simulate 3
check no_survey 2 "$bin" locate
check missing_file 2 "$bin" locate "$work/nope.csv"
printf 'x_m,y_m,node,rssi_dbm\n1,2,a,abc\n' >"$work/nan.csv"
check not_a_number 2 "$bin" locate "$work/nan.csv"
expect_in not_a_number_msg "$work/not_a_number.err" "nan.csv:2: rssi_dbm"

echo "locate_test: $passes passed, $failures failed"
[[ $failures -eq 0 ]]
