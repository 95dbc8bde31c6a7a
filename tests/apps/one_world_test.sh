#!/usr/bin/env bash
# One world (issue 11): what `field --points` reports at a set of points is exactly what the robot of
# the same episode heard there. With noise, rounding and loss off, every packet an episode recorded
# (simulate --trajectory, true antenna position and reading in round-trip precision) must agree with
# `field --points --episode K` at that position to 1e-9 dB, for several episodes and algorithms.
# Usage: one_world_test.sh RFTAXIS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0 passes=0
quiet=(--set radio.noise_sigma_db=0 --set radio.quantization_db=0 --set radio.packet_loss=0)
for case in "office.yaml 0 fdsa" "office.yaml 2 continuous" "bridge.yaml 3 chemotaxis" "flying_3d.yaml 1 spsa"; do
  read -r scenario episode algorithm <<<"$case"
  name="${scenario%.yaml}_${episode}_$algorithm"
  common=(--scenario "$src/examples/$scenario" "${quiet[@]}" --set taxis.algorithm="$algorithm" --set taxis.iterations=3)
  if ! "$bin" simulate "${common[@]}" --runs $((episode + 1)) --episode "$episode" --quiet \
      --trajectory "$work/$name.trace.csv" >/dev/null 2>"$work/$name.err"; then
    echo "FAIL $name: simulate"; cat "$work/$name.err"; failures=$((failures + 1)); continue
  fi
  dims=$(head -1 "$work/$name.trace.csv" | grep -q true_z_m && echo 3 || echo 2)
  # sample rows: kind,time_s,k,node,rssi_dbm,true_x,true_y[,true_z],odom...
  node=$(awk -F, '$1 == "sample" { print $4; exit }' "$work/$name.trace.csv")
  # sample rows: kind,time_s,k,node,rssi_dbm,true_x,true_y[,true_z],odom...; every 7th of one node
  awk -F, -v d="$dims" -v node="$node" 'NR == 1 { print (d == 3 ? "x_m,y_m,z_m" : "x_m,y_m") }
      $1 == "sample" && $4 == node && ++i % 7 == 0 { print (d == 3 ? $6 "," $7 "," $8 : $6 "," $7) }' \
      "$work/$name.trace.csv" >"$work/$name.points.csv"
  awk -F, -v node="$node" '$1 == "sample" && $4 == node && ++i % 7 == 0 { print $5 }' "$work/$name.trace.csv" \
      >"$work/$name.heard.csv"
  n=$(($(wc -l <"$work/$name.points.csv") - 1))
  if ((n < 10)); then echo "FAIL $name: only $n samples"; failures=$((failures + 1)); continue; fi
  if ! "$bin" field "${common[@]}" --episode "$episode" --node "$node" --points "$work/$name.points.csv" \
      --out "$work/$name" >/dev/null 2>"$work/$name.field.err"; then
    echo "FAIL $name: field"; cat "$work/$name.field.err"; failures=$((failures + 1)); continue
  fi
  # field rows: one per point (one node), in point order: received_dbm is the last column.
  worst=$(awk -F, 'NR == FNR { heard[FNR] = $1; next } FNR > 1 { e = $NF - heard[FNR - 1]; if (e < 0) e = -e;
      if (e > worst) worst = e; ++matched } END { printf "%d %.3g\n", matched, worst }' \
      "$work/$name.heard.csv" "$work/$name/field_points.csv")
  read -r matched err <<<"$worst"
  if [[ "$matched" -eq "$n" ]] && awk -v e="$err" 'BEGIN { exit !(e <= 1e-9) }'; then
    passes=$((passes + 1))
  else
    echo "FAIL $name: $matched of $n samples matched, worst |field - heard| = $err dB (> 1e-9)"; failures=$((failures + 1))
  fi
  # A different episode is a different world: the same points must not all agree.
  "$bin" field "${common[@]}" --episode $((episode + 1)) --node "$node" --points "$work/$name.points.csv" --out "$work/$name.other" >/dev/null 2>&1
  if cmp -s "$work/$name/field_points.csv" "$work/$name.other/field_points.csv"; then
    echo "FAIL $name: episode $((episode + 1)) gives the same field"; failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
done
echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
