#!/usr/bin/env bash
# End-to-end CLI test: exit codes and outputs as a user sees them.
# Usage: cli_test.sh RFTAXIS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0 passes=0
check() {  # check NAME EXPECTED_RC CMD...
  local name=$1 want=$2
  shift 2
  "$@" >"$work/$name.out" 2>"$work/$name.err"
  local rc=$?
  if [[ $rc -ne $want ]]; then
    echo "FAIL $name: exit $rc, want $want"; cat "$work/$name.err"; failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
}
expect_in() {  # expect_in NAME FILE PATTERN
  if ! grep -q -- "$3" "$2"; then echo "FAIL $1: '$3' not in $2"; cat "$2"; failures=$((failures + 1)); else passes=$((passes + 1)); fi
}

# field: line through the office, CSV header and a picture.
check field_line 0 "$bin" field --scenario "$src/examples/office.yaml" --line 2,3:4,3 --out "$work/line"
expect_in field_line_header "$work/line/field_line.csv" "^x_m,y_m,node,mean_dbm,received_dbm,measured_dbm$"
[[ -s "$work/line/field_line.png" ]] && passes=$((passes + 1)) || { echo "FAIL field_line png missing"; failures=$((failures + 1)); }
# field: 3D grid and points.
check field_grid3d 0 "$bin" field --scenario "$src/examples/flying_3d.yaml" --grid --resolution 1 --out "$work/grid"
expect_in field_grid3d_header "$work/grid/field_grid.csv" "^x_m,y_m,z_m,node,mean_dbm,received_dbm$"
printf 'x,y\n1,1\n2.5,3\n' >"$work/points.csv"
check field_points 0 "$bin" field --points "$work/points.csv" --measured --out "$work/points"
expect_in field_points_rows "$work/points/field_points.csv" "^2.500000,3.000000,target,"
# Bad input: exit 2 with file, line, key and reason.
printf 'seed: 1\nworld: {dimensions: 2, bounds: {min: [0, 0], max: [10, 10]}}\nradio: {frequency_hz: 0}\nnodes: [{name: a, position: [1, 1]}]\n' >"$work/bad.yaml"
check bad_frequency 2 "$bin" field --scenario "$work/bad.yaml" --out "$work/bad"
expect_in bad_frequency_msg "$work/bad_frequency.err" "bad.yaml:3: radio.frequency_hz: must be > 0 Hz, got 0"
printf 'seed: 1\nwrold: {}\nnodes: [{name: a, position: [1, 1]}]\n' >"$work/typo.yaml"
check unknown_key 2 "$bin" field --scenario "$work/typo.yaml" --out "$work/bad"
expect_in unknown_key_msg "$work/unknown_key.err" "typo.yaml:2: wrold: unknown key"
check bad_set 2 "$bin" field --set radio.path_loss.exponent=-2 --out "$work/bad"
expect_in bad_set_msg "$work/bad_set.err" "radio.path_loss.exponent: must be > 0, got -2"
check missing_file 2 "$bin" field --scenario "$work/nope.yaml"
check bad_points 2 "$bin" field --points "$work/bad.yaml" --out "$work/bad"
# beacon: SIGINT ends an endless run cleanly, with its summary and exit 0.
"$bin" beacon --to 127.0.0.1:9 --rate 200 >"$work/beacon_sigint.out" 2>"$work/beacon_sigint.err" &
beacon_pid=$!
sleep 0.5
kill -INT "$beacon_pid"
wait "$beacon_pid"
beacon_rc=$?
if [[ $beacon_rc -eq 0 ]]; then passes=$((passes + 1)); else echo "FAIL beacon_sigint: exit $beacon_rc"; failures=$((failures + 1)); fi
expect_in beacon_sigint_summary "$work/beacon_sigint.out" "^sent [1-9][0-9]* packets to 127.0.0.1:9"
expect_in beacon_sigint_note "$work/beacon_sigint.err" "stopped by signal"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
