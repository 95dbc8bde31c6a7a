#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz and runs them, one after the other.
# Usage: scripts/fuzz.sh [SECONDS=60 | runs=N] [TARGET|all] [extra libFuzzer flags...]
#        scripts/fuzz.sh keep [TARGET|all]
#   SECONDS is per target (libFuzzer -max_total_time); runs=N instead runs N executions per target
#   (libFuzzer -runs=N; e.g. runs=10000000). TARGET is one of the targets below (default all).
#   On a shared machine: nice -n 19 scripts/fuzz.sh runs=N TARGET (one target at a time).
#   keep: minimises what a run found (libFuzzer -merge=1 of the working corpus over the seeds) and
#   adds the inputs that reach new coverage to tests/data/fuzz/TARGET/ (commit them).
# Seeds: each target's found corpus in tests/data/fuzz/TARGET/ (minimised, see docs/fuzzing.md), and:
#   radiotap_fuzz: tests/data/io/corpus/*.bin and, when present, ../shared radiotap-library-check/*.bin;
#   map_fuzz: tests/data/io/maps/corpus/*.{pgm,png} (make_corpus.py there); survey_fuzz and
#   locate_fuzz: tests/data/io/survey/corpus/*.csv; scenario_fuzz: the shipped scenarios (examples/,
#   bench/, tests/data/scenarios/); sweep_spec_fuzz and sweep_journal_fuzz: their found corpus only.
# Each target's working corpus (seeds + what the fuzzer finds) is build-fuzz/corpus/TARGET; crashes
# land in build-fuzz/artifacts/TARGET/. Once fixed, add a crashing input to tests/data/fuzz/TARGET/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
limit=(-max_total_time=60)
what="60 s"
keep=0
if [[ $# -gt 0 ]]; then
  case "$1" in
    keep)
      keep=1
      shift
      ;;
    runs=*)
      runs=${1#runs=}
      if ! [[ "$runs" =~ ^[0-9]+$ && "$runs" -gt 0 ]]; then
        echo "fuzz.sh: runs=N needs a positive integer, got '$runs'" >&2
        exit 2
      fi
      limit=(-runs="$runs")
      what="$runs executions"
      shift
      ;;
    -*) ;;
    *)
      if [[ "$1" =~ ^[0-9]+$ ]]; then
        limit=(-max_total_time="$1")
        what="$1 s"
        shift
      fi
      ;;
  esac
fi
all=(radiotap_fuzz map_fuzz survey_fuzz locate_fuzz scenario_fuzz sweep_spec_fuzz sweep_journal_fuzz)
targets=("${all[@]}")
if [[ $# -gt 0 && "$1" != -* ]]; then
  if [[ "$1" != all ]]; then
    if [[ " ${all[*]} " != *" $1 "* ]]; then
      echo "fuzz.sh: unknown target $1 (${all[*]})" >&2
      exit 2
    fi
    targets=("$1")
  fi
  shift
fi
build="$root/build-fuzz"
cxx=$(command -v clang++ || command -v clang++-14)

cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRFTAXIS_FUZZ=ON -DRFTAXIS_BUILD_TESTS=OFF -DRFTAXIS_BUILD_BENCH=OFF \
  -DRFTAXIS_ROS=OFF -DRFTAXIS_MPI=OFF -DRFTAXIS_PYTHON=OFF >/dev/null
cmake --build "$build" --target "${targets[@]}" -j"$(nproc)"

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# seed TARGET DIR: copies the target's seeds into DIR and sets its libFuzzer flags.
seed() {
  local target=$1 dir=$2 f
  local found="$root/tests/data/fuzz/$target"
  if [[ -d "$found" ]]; then cp "$found"/* "$dir/" 2>/dev/null || true; fi
  flags=()
  case "$target" in
    radiotap_fuzz)
      cp "$root"/tests/data/io/corpus/*.bin "$dir/"
      local shared="$root/../shared/data/captures/radiotap-library-check"
      if [[ -d "$shared" ]]; then cp "$shared"/*.bin "$dir/"; fi
      flags=(-max_len=4096)
      ;;
    map_fuzz)
      cp "$root"/tests/data/io/maps/corpus/*.pgm "$root"/tests/data/io/maps/corpus/*.png "$dir/"
      flags=(-max_len=8192 -dict="$root/fuzz/map_fuzz.dict")
      ;;
    survey_fuzz | locate_fuzz)
      cp "$root"/tests/data/io/survey/corpus/*.csv "$dir/"
      flags=(-max_len=4096 -dict="$root/fuzz/survey_fuzz.dict")
      ;;
    scenario_fuzz)
      for f in "$root"/examples/*.yaml "$root"/examples/ros/*.yaml "$root"/bench/scenarios/*.yaml \
        "$root"/bench/flat/*.yaml "$root"/tests/data/scenarios/*.yaml; do
        cp "$f" "$dir/seed_$(basename "$(dirname "$f")")_$(basename "$f")"
      done
      flags=(-max_len=8192 -dict="$root/fuzz/scenario_fuzz.dict")
      ;;
    sweep_spec_fuzz)
      flags=(-max_len=4096 -dict="$root/fuzz/scenario_fuzz.dict")
      ;;
    sweep_journal_fuzz)
      flags=(-max_len=8192)
      ;;
  esac
}

for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  if ((keep == 1)); then
    # The seeds first, then what the working corpus adds to their coverage, minimised.
    kept="$root/tests/data/fuzz/$target"
    merged=$(mktemp -d)
    seed "$target" "$merged"
    before=$(ls "$merged")
    "$build/fuzz/$target" -merge=1 "${flags[@]}" "$merged" "$corpus" 2>&1 | tail -1
    mkdir -p "$kept"
    added=0
    for f in "$merged"/*; do
      if ! grep -qxF "$(basename "$f")" <<<"$before"; then cp "$f" "$kept/"; added=$((added + 1)); fi
    done
    rm -rf "$merged"
    echo "fuzz.sh: $target: $added inputs added to tests/data/fuzz/$target ($(du -sb "$kept" | cut -f1) bytes)"
    continue
  fi
  seed "$target" "$corpus"
  echo "fuzz.sh: $target for $what"
  "$build/fuzz/$target" "${limit[@]}" "${flags[@]}" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$@" "$corpus"
done
