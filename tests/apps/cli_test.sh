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
expect_in field_points_rows "$work/points/field_points.csv" "^2.5,3,target,"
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
nonempty() { if [[ -s "$2" ]]; then passes=$((passes + 1)); else echo "FAIL $1: $2 missing or empty"; failures=$((failures + 1)); fi; }

# simulate: a few episodes of the built-in scenario; JSON keys, the per-episode CSV, a trajectory.
check simulate_json 0 "$bin" simulate --runs 3 --json --quiet
for key in '"algorithm"' '"success_rate"' '"final_error_m"' '"seed"' '"runs"'; do
  expect_in "simulate_json_$key" "$work/simulate_json.out" "$key"
done
check simulate_files 0 "$bin" simulate --scenario "$src/examples/open_space.yaml" --runs 2 --threads 2 --quiet \
  --episodes "$work/episodes.csv" --trajectory "$work/trajectory.csv" --plot "$work/trajectory.png"
expect_in simulate_table "$work/simulate_files.out" "success rate"
expect_in simulate_episodes_header "$work/episodes.csv" "^episode,seed,success,final_error_m,"
[[ $(wc -l <"$work/episodes.csv") -eq 3 ]] && passes=$((passes + 1)) || { echo "FAIL simulate_episodes_rows"; failures=$((failures + 1)); }
expect_in simulate_trajectory_header "$work/trajectory.csv" "^kind,time_s,k,node,rssi_dbm,"
nonempty simulate_plot "$work/trajectory.png"
check simulate_bad_runs 2 "$bin" simulate --runs 0
check simulate_bad_set 2 "$bin" simulate --runs 1 --set taxis.iterations=-1
expect_in simulate_bad_set_msg "$work/simulate_bad_set.err" "taxis.iterations: must be in"
check simulate_missing_scenario 2 "$bin" simulate --runs 1 --scenario "$work/nope.yaml"
# demo: the main job; every picture and the trajectory.
check demo 0 "$bin" demo --out "$work/demo"
for f in field_mean.png fading_line.png fading_line.csv trajectory.png trajectory.csv trajectory_continuous.png; do
  nonempty "demo_$f" "$work/demo/$f"
done
check demo_bad_set 2 "$bin" demo --out "$work/demo_bad" --set radio.frequency_hz=0
# gains: the report for the scenario's and for given exponents.
check gains 0 "$bin" gains
expect_in gains_rate "$work/gains.out" "Rate: |x_k - x\*| ~ k^-0.2 (MSE ~ k^-0.4)"
check gains_given 0 "$bin" gains --alpha 1 --gamma 0.1666666667
expect_in gains_spall "$work/gains_given.out" "Spall (1992) conditions: hold"
check gains_bad 2 "$bin" gains --alpha abc
# rssi: the shared real capture (its README: 28:10:7b:94:bb:29 sends 84 frames with dBm).
capture="$src/../shared/data/captures/aircrack_test1.pcap"
if [[ -f "$capture" ]]; then
  check rssi_table 0 "$bin" rssi --pcap "$capture" --count 3
  expect_in rssi_table_row "$work/rssi_table.out" "28:10:7b:94:bb:29   -76"
  check rssi_csv 0 "$bin" rssi --pcap "$capture" --csv --count 2
  expect_in rssi_csv_header "$work/rssi_csv.out" "^frame,time_s,ta,sa,signal_dbm,noise_dbm,antenna_signals_dbm,frequency_mhz,bad_fcs$"
  check rssi_json 0 "$bin" rssi --pcap "$capture" --json --count 1
  expect_in rssi_json_keys "$work/rssi_json.out" '"signal_dbm":-86'
  check rssi_summary 0 "$bin" rssi --pcap "$capture" --summary --ta 28:10:7b:94:bb:29
  expect_in rssi_summary_row "$work/rssi_summary.out" "^28:10:7b:94:bb:29 *84 "
else
  echo "FAIL rssi: shared capture missing: $capture"; failures=$((failures + 1))
fi
check rssi_bad_ta 2 "$bin" rssi --pcap "$work/points.csv" --ta zz
check rssi_missing_file 1 "$bin" rssi --pcap "$work/nope.pcap"
printf 'not a capture\n' >"$work/garbage.pcap"
check rssi_garbage 1 "$bin" rssi --pcap "$work/garbage.pcap"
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
