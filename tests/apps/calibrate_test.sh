#!/usr/bin/env bash
# End-to-end test of `rftaxis calibrate` and of radio.survey through the CLI: outputs, the radio
# block loading as a scenario, and bad input exiting 2 with FILE:LINE: COLUMN: REASON.
# Usage: calibrate_test.sh RFTAXIS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/check_lib.sh"
surveys="$src/examples/surveys"

# The flat's short held-out run as a survey (719 positions): tables, JSON, radio block, figures.
check calibrate 0 "$bin" calibrate "$surveys/kolakowski_flat_test.csv" --nodes "$surveys/kolakowski_flat_anchors.csv" \
  --bootstrap 50 --threads 2 --out "$work/cal"
expect_in calibrate_table "$work/calibrate.out" "| anchor3 | 719 |"
expect_in calibrate_pooled "$work/calibrate.out" "## Pooled (one exponent)"
expect_in calibrate_maximum "$work/calibrate.out" "## Where is the maximum?"
expect_in calibrate_json "$work/cal/calibration.json" '"effective_readings"'
expect_in calibrate_json_bootstrap "$work/cal/calibration.json" '"method": "\(cholesky\|spectral\|mixed\|none\)"'
for f in law_anchor1.png semivariogram_anchor1.png residuals_anchor1.png semivariogram_pooled.png elevation.png; do
  [[ -s "$work/cal/$f" ]] && passes=$((passes + 1)) || { echo "FAIL calibrate figure $f missing"; failures=$((failures + 1)); }
done
# The radio block is a scenario once a world is added.
{ printf 'world: {bounds: {min: [0, 0], max: [10, 8]}}\n'; cat "$work/cal/radio.yaml"; } >"$work/calibrated.yaml"
check radio_block_loads 0 "$bin" simulate --scenario "$work/calibrated.yaml" --runs 1 --quiet
# Bad input: exit 2, the file, the line, the column.
printf 'x_m,y_m,node\n1,2,a\n' >"$work/missing.csv"
check missing_column 2 "$bin" calibrate "$work/missing.csv" --node a=0,0 --no-figures --out "$work/bad"
expect_in missing_column_msg "$work/missing_column.err" "missing.csv:1: rssi_dbm: required column is missing"
printf 'x_m,y_m,node,rssi_dbm\n1,2,a,-50\n1,x,a,-51\n' >"$work/nan.csv"
check not_a_number 2 "$bin" calibrate "$work/nan.csv" --node a=0,0 --no-figures --out "$work/bad"
expect_in not_a_number_msg "$work/not_a_number.err" "nan.csv:3: y_m: not a number: 'x'"
check no_position 2 "$bin" calibrate "$surveys/kolakowski_flat_test.csv" --node anchor1=5.48,2.41,2.08 --no-figures --out "$work/bad"
expect_in no_position_msg "$work/no_position.err" "node 'anchor2' has no position"
printf 'x_m,y_m,node,rssi_dbm\n' >"$work/few.csv"
for i in $(seq 1 10); do printf '%s,0,a,-50\n' "$i" >>"$work/few.csv"; done
check few_readings 2 "$bin" calibrate "$work/few.csv" --node a=0,0 --no-figures --out "$work/bad"
expect_in few_readings_msg "$work/few_readings.err" "node 'a' has 10 readings, fewer than the minimum 30"
check bad_node_arg 2 "$bin" calibrate "$work/few.csv" --node a=0 --no-figures --out "$work/bad"
# radio.survey through simulate: the measured flat runs.
check flat_simulate 0 "$bin" simulate --scenario "$src/bench/flat/anchor3.yaml" --runs 2 --quiet
expect_in flat_simulate_table "$work/flat_simulate.out" "success rate"

echo "calibrate_test: $passes passed, $failures failed"
[[ $failures -eq 0 ]]
