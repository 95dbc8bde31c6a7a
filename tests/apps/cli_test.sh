#!/usr/bin/env bash
# End-to-end CLI test: exit codes and outputs as a user sees them.
# Usage: cli_test.sh RFTAXIS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "$0")/check_lib.sh"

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
# Bad input, walls that block the robot (issue 12): exit 2 with file, line, key and reason.
# The robot's start within radius_m of a blocking wall.
printf 'seed: 1\nworld:\n  dimensions: 2\n  bounds: {min: [0, 0], max: [10, 10]}\n  walls:\n    - {from: [5, 0], to: [5, 8], loss_db: 3}\nnodes: [{name: a, position: [8, 5]}]\nrobot: {start: [5.1, 5], radius_m: 0.2}\n' >"$work/start_in_wall.yaml"
check start_in_wall 2 "$bin" simulate --runs 1 --quiet --scenario "$work/start_in_wall.yaml"
expect_in start_in_wall_msg "$work/start_in_wall.err" "start_in_wall.yaml:8: robot.start: the robot (radius_m 0.2) at its start overlaps an obstacle"
# A seek node sealed in by blocking walls: no free path, said so, at the node's line and with where.
printf 'seed: 1\nworld:\n  dimensions: 2\n  bounds: {min: [0, 0], max: [10, 10]}\n  walls:\n    - {from: [6, 6], to: [9, 6], loss_db: 3}\n    - {from: [9, 6], to: [9, 9], loss_db: 3}\n    - {from: [9, 9], to: [6, 9], loss_db: 3}\n    - {from: [6, 9], to: [6, 6], loss_db: 3}\nnodes:\n  - {name: a, position: [7.5, 7.5]}\nrobot: {start: [2, 2]}\n' >"$work/sealed.yaml"
check sealed_node 2 "$bin" simulate --runs 1 --quiet --scenario "$work/sealed.yaml"
expect_in sealed_node_msg "$work/sealed_node.err" "sealed.yaml:11: nodes\[0\].position: no free path for the robot (radius_m 0.2) from robot.start (2, 2) to within success_radius_m of node 'a' at (7.5, 7.5)"
# world.map naming a file that does not exist.
printf 'seed: 1\nworld:\n  dimensions: 2\n  bounds: {min: [0, 0], max: [2, 2]}\n  map: no_such_map.yaml\nnodes: [{name: a, position: [1.5, 1.5]}]\nrobot: {start: [0.5, 0.5]}\n' >"$work/map_missing.yaml"
check map_missing 2 "$bin" simulate --runs 1 --quiet --scenario "$work/map_missing.yaml"
expect_in map_missing_msg "$work/map_missing.err" "map_missing.yaml:5: world.map: cannot open map file '.*no_such_map.yaml'"
# Map YAMLs with resolution <= 0 and with free_thresh >= occupied_thresh: the map's own file and line.
{ printf 'P5\n4 4\n255\n'; head -c 16 /dev/zero | tr '\0' '\376'; } >"$work/free4.pgm"
printf 'image: free4.pgm\nresolution: 0\norigin: [0, 0, 0]\n' >"$work/map_res0.yaml"
printf 'image: free4.pgm\nresolution: 0.5\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.7\n' >"$work/map_thresh.yaml"
sed 's/no_such_map.yaml/map_res0.yaml/' "$work/map_missing.yaml" >"$work/uses_res0.yaml"
sed 's/no_such_map.yaml/map_thresh.yaml/' "$work/map_missing.yaml" >"$work/uses_thresh.yaml"
check map_res0 2 "$bin" simulate --runs 1 --quiet --scenario "$work/uses_res0.yaml"
expect_in map_res0_msg "$work/map_res0.err" "map_res0.yaml:2: resolution: must be > 0, got 0 (the map of world.map in .*uses_res0.yaml)"
check map_thresh 2 "$bin" simulate --runs 1 --quiet --scenario "$work/uses_thresh.yaml"
expect_in map_thresh_msg "$work/map_thresh.err" "map_thresh.yaml:5: free_thresh: free_thresh (0.7) must be < occupied_thresh (0.65)"
# The same map with a valid YAML runs (the cases above fail for their reason only).
printf 'image: free4.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n' >"$work/map_ok.yaml"
sed 's/no_such_map.yaml/map_ok.yaml/' "$work/map_missing.yaml" >"$work/uses_ok.yaml"
check map_ok 0 "$bin" simulate --runs 1 --quiet --scenario "$work/uses_ok.yaml" --set taxis.iterations=2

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
# search: the trajectory figure draws its final belief under the path
check simulate_search_plot 0 "$bin" simulate --scenario "$src/examples/open_space.yaml" --set taxis.algorithm=search \
  --set taxis.search.max_path_m=20 --runs 1 --quiet --plot "$work/trajectory_search.png"
nonempty simulate_search_png "$work/trajectory_search.png"
check simulate_belief_frames 0 "$bin" simulate --scenario "$src/examples/open_space.yaml" --set taxis.algorithm=search \
  --set taxis.search.max_path_m=3 --runs 1 --quiet --belief-frames "$work/frames"
nonempty simulate_belief_frame0 "$work/frames/belief_0000.png"
check simulate_belief_frames_not_search 2 "$bin" simulate --runs 1 --quiet --belief-frames "$work/frames_fdsa"
expect_in simulate_belief_frames_not_search_msg "$work/simulate_belief_frames_not_search.err" "needs taxis.algorithm: search"
check simulate_bad_runs 2 "$bin" simulate --runs 0
check simulate_bad_set 2 "$bin" simulate --runs 1 --set taxis.iterations=-1
expect_in simulate_bad_set_msg "$work/simulate_bad_set.err" "taxis.iterations: must be in"
check simulate_missing_scenario 2 "$bin" simulate --runs 1 --scenario "$work/nope.yaml"
# demo: the main job; every picture and the trajectory.
check demo 0 "$bin" demo --out "$work/demo"
for f in field_mean.png fading_line.png fading_line.csv trajectory.png trajectory.csv trajectory_continuous.png \
         trajectory_flat.png trajectory_flat_search.png; do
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
