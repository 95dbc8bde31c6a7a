#!/usr/bin/env bash
# End-to-end test of `rftaxis bench` and `rftaxis paper` with small, fast option sets: exit 0,
# every output present, every paper claim passing (the numbers themselves are checked by the module
# tests and docs/bench.md), and both finding their scenario files from another working directory
# (no --suite, no --root).
# Usage: paper_bench_test.sh RFTAXIS_BINARY SOURCE_DIR WORK_DIR
set -u
bin=$(realpath "$1") src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0 passes=0
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
check() {  # check NAME CMD...
  local name=$1
  shift
  if "$@" >"$work/$name.out" 2>"$work/$name.err"; then passes=$((passes + 1)); else fail "$name: exit $?"; cat "$work/$name.err"; fi
}
expect_in() {  # expect_in NAME FILE PATTERN
  if grep -q -- "$3" "$2"; then passes=$((passes + 1)); else fail "$1: '$3' not in $2"; fi
}
nonempty() { if [[ -s "$2" ]]; then passes=$((passes + 1)); else fail "$1: $2 missing or empty"; fi; }

check bench "$bin" bench --runs 4 --quick --threads 2 --suite "$src/bench/scenarios"
expect_in bench_table "$work/bench.out" "| office_ground | fdsa/linear_fit | 4 |"
expect_in bench_continuous "$work/bench.out" "| continuous |"
expect_in bench_search "$work/bench.out" "| search |"
expect_in bench_quartic "$work/bench.out" "Skewed quartic"
check bench_json "$bin" bench --runs 2 --quick --json --suite "$src/bench/scenarios" --no-quality
expect_in bench_json_ratio "$work/bench_json.out" '"fdsa_over_spsa_loss"'
check bad_suite_exit "bash" -c "'$bin' bench --runs 1 --suite '$work/nowhere' --no-quartic; [[ \$? -eq 2 ]]"
# The rooms class (issue 25): its own table, here on two of its scenarios.
mkdir -p "$work/rooms2"
cp "$src/bench/scenarios/rooms/room_4x4_corner.yaml" "$src/bench/scenarios/rooms/two_rooms_door.yaml" "$work/rooms2/"
check bench_rooms "$bin" bench --runs 2 --threads 2 --no-quality --no-quartic --rooms --rooms-suite "$work/rooms2"
expect_in bench_rooms_table "$work/bench_rooms.out" "## Rooms"
expect_in bench_rooms_row "$work/bench_rooms.out" "| two_rooms_door | continuous | 2 |"
check bad_rooms_suite_exit "bash" -c "'$bin' bench --runs 1 --no-quality --no-quartic --rooms --rooms-suite '$work/nowhere'; [[ \$? -eq 2 ]]"
# From a directory with no scenarios in it (the suite is found beside the binary or in the source).
mkdir -p "$work/elsewhere"
check bench_elsewhere "bash" -c "cd '$work/elsewhere' && '$bin' bench --runs 1 --json --no-quartic"
expect_in bench_elsewhere_rows "$work/bench_elsewhere.out" '"scenario": "office_ground"'

check paper "bash" -c "cd '$work/elsewhere' && '$bin' paper --quick --threads 2 --out '$work/paper'"
for f in fig1_fading fig2_fdsa_steps fig3_trajectories fig4_bridge; do
  nonempty "paper_$f.png" "$work/paper/$f.png"
  nonempty "paper_$f.svg" "$work/paper/$f.svg"
done
for f in README.md index.html claims.md; do nonempty "paper_$f" "$work/paper/$f"; done
expect_in claims_table "$work/paper/claims.md" "^| 1 | "
# Every claim passes: "N of M claims pass." with N = M > 0, in claims.md and on stdout.
for f in "$work/paper/claims.md" "$work/paper.out"; do
  verdict=$(grep -oE '[0-9]+ of [0-9]+ claims pass' "$f" | tail -1)
  read -r n _ m _ <<<"$verdict"
  if [[ -n "$verdict" && "$n" -gt 0 && "$n" -eq "$m" ]]; then passes=$((passes + 1)); else fail "claims_verdict: '$verdict' in $f"; fi
done
if grep -q '\*\*FAIL\*\*' "$work/paper/claims.md"; then fail "claims_table: a FAIL row"; else passes=$((passes + 1)); fi
check bad_root_exit "bash" -c "'$bin' paper --quick --out '$work/bad_paper' --root '$work/nowhere'; [[ \$? -eq 2 ]]"
expect_in readme_figure "$work/paper/README.md" "(fig4_bridge.png)"

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
