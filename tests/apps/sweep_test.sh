#!/usr/bin/env bash
# rftaxis sweep (issue 16, docs/sweep.md): resume after SIGKILL at random moments gives byte-identical
# final files; a torn or corrupt journal tail is detected and redone; a changed spec is refused; a
# point's episodes are simulate's episodes for the same scenario and seed; bad specs exit 2 naming
# the key. Usage: sweep_test.sh RFTAXIS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
spec=$src/tests/data/sweeps/small.yaml
failures=0 passes=0
pass() { echo "ok   $1"; passes=$((passes + 1)); }
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
finals=(episodes.csv summary.csv summary.json provenance.json)
same_finals() {  # same_finals DIR_A DIR_B: every final file (figures' data and scripts too) equal
  local a=$1 b=$2 f
  for f in "${finals[@]}"; do cmp -s "$a/$f" "$b/$f" || { echo "  $f differs"; return 1; }; done
  for f in "$a"/*.dat "$a"/*.gp; do [[ -e $f ]] || continue; cmp -s "$f" "$b/$(basename "$f")" || { echo "  $(basename "$f") differs"; return 1; }; done
  return 0
}
lines() { [[ -f $1/journal.txt ]] && wc -l <"$1/journal.txt" || echo 0; }
# sweep_in CASE ARGS...: runs the sweep from $work/CASE with --out out, so that the command that
# provenance.json records is the same in every case; the output is $work/CASE/out.
sweep_in() { mkdir -p "$work/$1" && (cd "$work/$1" && exec "$bin" sweep "$spec" --out out "${@:2}"); }

# The reference: uninterrupted, one thread.
if sweep_in ref --quiet >"$work/ref.log" 2>&1; then pass "uninterrupted sweep"; else
  fail "uninterrupted sweep"; cat "$work/ref.log"; fi
n=$(($(wc -l <"$work/ref/out/episodes.csv") - 1))
[[ $n -eq 24 ]] && pass "24 episode rows" || fail "episode rows: $n, expected 24"
ls "$work/ref/out"/success_vs_radio_noise_sigma_db.png "$work/ref/out"/reach_vs_radio_noise_sigma_db.png >/dev/null 2>&1 \
  && pass "figures against the numeric axis" || fail "figures missing: $(ls "$work/ref/out")"
# Any thread count: the same files (provenance names the command, so it differs there alone).
sweep_in t2 --threads 2 --quiet >/dev/null 2>&1
finals=(episodes.csv summary.csv summary.json)
same_finals "$work/ref/out" "$work/t2/out" && pass "--threads 2 = --threads 1" || fail "--threads 2 differs from 1"
finals=(episodes.csv summary.csv summary.json provenance.json)

# SIGKILL at random moments (after a random number of new journal lines, or a random delay), four
# different kill sequences, then a rerun to the end: the same final files as the reference.
for trial in 1 2 3 4; do
  RANDOM=$((trial * 7919))
  out=$work/kill$trial/out
  kills=0 partial=0
  for attempt in $(seq 1 8); do
    before=$(lines "$out")
    mkdir -p "$work/kill$trial"
    (cd "$work/kill$trial" && exec "$bin" sweep "$spec" --out out --quiet) >>"$work/kill$trial.log" 2>&1 &  # $! is rftaxis
    pid=$!
    if ((attempt > 1 && RANDOM % 3 == 0)); then  # the first kill always waits for new lines: mid-run
      sleep "0.$((RANDOM % 4))$((RANDOM % 10))"
    else
      want=$((before + 1 + RANDOM % 4))
      for _ in $(seq 1 3000); do
        (($(lines "$out") >= want)) && break
        kill -0 "$pid" 2>/dev/null || break
        sleep 0.01
      done
    fi
    if kill -9 "$pid" 2>/dev/null; then kills=$((kills + 1)); fi
    wait "$pid" 2>/dev/null
    (($(lines "$out") < 25)) && partial=$((partial + 1))
  done
  if ! sweep_in kill$trial --quiet >>"$work/kill$trial.log" 2>&1; then fail "kill $trial: final rerun"; continue; fi
  if ((partial == 0)); then fail "kill sequence $trial: no kill landed before the end (nothing tested)"; fi
  if same_finals "$work/ref/out" "$out"; then pass "kill sequence $trial ($kills SIGKILLs, $partial mid-run): byte-identical"; else
    fail "kill sequence $trial ($kills SIGKILLs): final files differ"; fi
  # Every unit exactly once in the journal (nothing lost, nothing duplicated).
  dup=$(tail -n +2 "$out/journal.txt" | awk '{ print $2 }' | sort | uniq -d | wc -l)
  got=$(tail -n +2 "$out/journal.txt" | wc -l)
  [[ $dup -eq 0 && $got -eq 24 ]] && pass "kill $trial: 24 journal lines, none twice" || fail "kill $trial: $got lines, $dup twice"
done

# A torn last line (no newline), and a complete line whose check does not match: both cut and redone.
mkdir -p "$work/torn"
cp -r "$work/ref/out" "$work/torn/out"
rm -f "$work/torn/out"/{episodes.csv,summary.csv,summary.json,provenance.json}
head -n 20 "$work/ref/out/journal.txt" >"$work/torn/out/journal.txt"
sed -n 21p "$work/ref/out/journal.txt" | head -c 37 >>"$work/torn/out/journal.txt"
if sweep_in torn >"$work/torn.log" 2>&1 && grep -q "torn" "$work/torn.log" &&
   same_finals "$work/ref/out" "$work/torn/out"; then pass "torn last line redone"; else fail "torn last line"; cat "$work/torn.log"; fi
head -n 20 "$work/ref/out/journal.txt" >"$work/torn/out/journal.txt"
sed -n 21p "$work/ref/out/journal.txt" | sed 's/^\(.\{20\}\)./\1#/' >>"$work/torn/out/journal.txt"
if sweep_in torn --quiet >"$work/torn2.log" 2>&1 && same_finals "$work/ref/out" "$work/torn/out" &&
   [[ $(tail -n +2 "$work/torn/out/journal.txt" | wc -l) -eq 24 ]]; then pass "corrupt last line redone"; else fail "corrupt last line"; fi

# A changed spec against an existing output: refused, exit 2.
sed 's/^runs: 6/runs: 7/' "$spec" >"$work/changed.yaml"
sed -i "s#\.\./\.\./\.\./examples#$src/examples#" "$work/changed.yaml"
"$bin" sweep "$work/changed.yaml" --out "$work/ref/out" --quiet >"$work/changed.log" 2>&1
rc=$?
[[ $rc -eq 2 ]] && grep -q "different sweep" "$work/changed.log" && pass "changed spec refused (exit 2)" \
  || { fail "changed spec: rc $rc"; cat "$work/changed.log"; }

# Issue 26: a file the scenario reads (here its map's image) changed since the sweep began: refused,
# exit 2, naming the file; the build is recorded beside the journal; put back, the sweep resumes.
mkdir -p "$work/mapped"
map_pgm() {  # map_pgm OCCUPIED_X: a 10 m x 8 m map at 0.5 m, free but for one cell of row 14
  { printf 'P5\n20 16\n255\n'
    for row in $(seq 15 -1 0); do for x in $(seq 0 19); do
      if [[ $row -eq 14 && $x -eq $1 ]]; then printf '\000'; else printf '\376'; fi; done; done; } >"$work/mapped/m.pgm"
}
map_pgm 18
printf 'image: m.pgm\nresolution: 0.5\norigin: [0.0, 0.0, 0.0]\n' >"$work/mapped/m.yaml"
printf 'world: {bounds: {min: [0, 0], max: [10, 8]}, map: m.yaml}\nradio: {fading: {model: none}}\nnodes: [{name: a, position: [8, 6]}]\nrobot: {start: [2, 2]}\ntaxis: {iterations: 10}\n' >"$work/mapped/base.yaml"
printf 'scenario: base.yaml\nruns: 2\naxes: [{key: radio.noise_sigma_db, values: [1, 2]}]\n' >"$work/mapped/spec.yaml"
mapped() { "$bin" sweep "$work/mapped/spec.yaml" --out "$work/mapped/out" --quiet --no-figures >"$work/mapped.log" 2>&1; }
if mapped && grep -q "^the build	rftaxis " "$work/mapped/out/identity.txt" && grep -qF "$work/mapped/m.pgm	" "$work/mapped/out/identity.txt"
then pass "identity.txt records the build and the map's image"; else fail "map sweep or identity.txt"; cat "$work/mapped.log" "$work/mapped/out/identity.txt"; fi
map_pgm 17
mapped
rc=$?
[[ $rc -eq 2 ]] && grep -qF "changed since it began: $work/mapped/m.pgm (" "$work/mapped.log" && pass "changed map image refused (exit 2, naming it)" \
  || { fail "changed map image: rc $rc"; cat "$work/mapped.log"; }
map_pgm 18
mapped && pass "map put back: the sweep resumes" || { fail "map put back: rc $?"; cat "$work/mapped.log"; }

# Common random numbers: point 3 (chemotaxis, noise 3 dB) is simulate's run of that scenario.
"$bin" simulate --scenario "$src/examples/open_space.yaml" --set taxis.iterations=80 --set taxis.algorithm=chemotaxis \
  --set radio.noise_sigma_db=3 --runs 6 --seed 7 --quiet --episodes "$work/simulate.csv" >/dev/null 2>&1
awk -F, 'NR == 1 || $1 == 3' "$work/ref/out/episodes.csv" | cut -d, -f4- >"$work/point3.csv"
cmp -s "$work/simulate.csv" "$work/point3.csv" && pass "point 3 = simulate --episodes (same seed)" \
  || { fail "point 3 differs from simulate"; diff "$work/simulate.csv" "$work/point3.csv" | head -5; }
# ... and a point's summary is simulate --json's.
"$bin" simulate --scenario "$src/examples/open_space.yaml" --set taxis.iterations=80 --set taxis.algorithm=chemotaxis \
  --set radio.noise_sigma_db=3 --runs 6 --seed 7 --quiet --json >"$work/simulate.json" 2>/dev/null
if python3 - "$work/simulate.json" "$work/ref/out/summary.json" <<'PY'
import json, sys
sim = json.load(open(sys.argv[1])); sweep = json.load(open(sys.argv[2]))
point = sweep["points"][3]["summary"]
sys.exit(0 if all(point[k] == sim[k] for k in sim if k != "scenario") else 1)
PY
then pass "point 3 summary = simulate --json"; else fail "point 3 summary differs from simulate --json"; fi
# Zipped axes: 3 points, the pairs as given.
"$bin" sweep "$src/tests/data/sweeps/zipped.yaml" --out "$work/zip" --quiet --no-figures >"$work/zip.log" 2>&1
cut -d, -f1-3 "$work/zip/summary.csv" | tr '\n' ' ' | grep -q "point,taxis.gains.a,taxis.gains.h 0,2,0.5 1,4,0.75 2,6,1.0 " \
  && pass "zipped axes" || { fail "zipped axes"; cat "$work/zip.log"; cut -d, -f1-3 "$work/zip/summary.csv"; }

# Bad specs: exit 2, naming the key.
bad() {  # bad NAME EXPECTED_KEY YAML
  local name=$1 key=$2
  printf '%s\n' "$3" >"$work/bad_$name.yaml"
  "$bin" sweep "$work/bad_$name.yaml" --out "$work/bad_$name" --quiet >"$work/bad_$name.log" 2>&1
  local rc=$?
  if [[ $rc -eq 2 ]] && grep -qF -- "$key" "$work/bad_$name.log"; then pass "bad spec $name: exit 2 naming $key"; else
    fail "bad spec $name: rc $rc"; cat "$work/bad_$name.log"; fi
}
base="scenario: $src/examples/open_space.yaml"
bad unknown_key runz "$base
runz: 3
axes: [{key: taxis.algorithm, values: [fdsa]}]"
bad unknown_scenario_key taxis.continuous.windw_m "$base
runs: 3
axes: [{key: taxis.continuous.windw_m, values: [3, 6]}]"
bad unknown_axis_field axes[0].valuez "$base
runs: 3
axes: [{key: taxis.algorithm, valuez: [fdsa]}]"
bad empty_axis axes[0].values "$base
runs: 3
axes: [{key: taxis.algorithm, values: []}]"
bad empty_range axes[0].range.to "$base
runs: 3
axes: [{key: radio.noise_sigma_db, range: {from: 3, to: 1, step: 1}}]"
bad wrong_type_runs runs "$base
runs: ten
axes: [{key: taxis.algorithm, values: [fdsa]}]"
bad wrong_type_values axes[0].values "$base
runs: 3
axes: [{key: taxis.algorithm, values: fdsa}]"
bad wrong_type_value radio.noise_sigma_db "$base
runs: 3
axes: [{key: radio.noise_sigma_db, values: [1, loud]}]"
bad duplicate_axis taxis.algorithm "$base
runs: 3
axes: [{key: taxis.algorithm, values: [fdsa]}, {key: taxis.algorithm, values: [spsa]}]"
bad zero_runs runs "$base
runs: 0
axes: [{key: taxis.algorithm, values: [fdsa]}]"
bad zip_lengths axes[0].zip[1].values "$base
runs: 3
axes: [{zip: [{key: taxis.gains.a, values: [1, 2]}, {key: taxis.gains.h, values: [1]}]}]"
# Issue 26: an axis every point ignores (continuous's window under fdsa) is refused, exit 2 with
# FILE:LINE: KEY: REASON; a key some points ignore is noted as simulate notes it.
bad ignored_axis axes[0].key "$base
runs: 3
axes: [{key: taxis.continuous.window_m, values: [3, 6]}]"
grep -qF "error: $work/bad_ignored_axis.yaml:3: axes[0].key: taxis.continuous.window_m is ignored by every point (taxis.algorithm=fdsa)" \
  "$work/bad_ignored_axis.log" && pass "ignored axis: FILE:LINE: KEY: REASON" || { fail "ignored axis message"; cat "$work/bad_ignored_axis.log"; }
printf '%s\n' "$base" "runs: 1" "set: {taxis.iterations: 20, taxis.continuous.window_m: 3}" \
  "axes: [{key: taxis.algorithm, values: [fdsa, continuous]}]" >"$work/mixed.yaml"
"$bin" sweep "$work/mixed.yaml" --out "$work/mixed" --quiet --no-figures >"$work/mixed.log" 2>&1
rc=$?
[[ $rc -eq 0 ]] && grep -qF "note: taxis.continuous is ignored by taxis.algorithm=fdsa (at 1 of 2 points)" "$work/mixed.log" \
  && pass "a key some points ignore is noted" || { fail "no note for a key some points ignore: rc $rc"; cat "$work/mixed.log"; }
"$bin" sweep "$work/nonexistent.yaml" --out "$work/none" --quiet >"$work/none.log" 2>&1
[[ $? -eq 2 ]] && grep -q nonexistent.yaml "$work/none.log" && pass "missing spec: exit 2" || fail "missing spec"

echo "sweep: $passes passed, $failures failed"
((failures == 0))
