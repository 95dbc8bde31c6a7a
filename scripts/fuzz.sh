#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz and runs them, one after the other.
# Usage: scripts/fuzz.sh [SECONDS=60] [TARGET|all] [extra libFuzzer flags...]
#   SECONDS is per target; TARGET is radiotap_fuzz, map_fuzz, survey_fuzz or locate_fuzz (default all).
# Seeds: radiotap_fuzz: tests/data/io/corpus/*.bin and, when present, ../shared
#   radiotap-library-check/*.bin; map_fuzz: tests/data/io/maps/corpus/*.{pgm,png} (make_corpus.py there);
#   survey_fuzz and locate_fuzz: tests/data/io/survey/corpus/*.csv.
# Each target's working corpus (seeds + what the fuzzer finds) is build-fuzz/corpus/TARGET; crashes
# land in build-fuzz/artifacts/TARGET/. Add a crashing input to the seeds (make_corpus.py) once fixed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
targets=(radiotap_fuzz map_fuzz survey_fuzz locate_fuzz)
if [[ $# -gt 0 && "$1" != -* ]]; then
  if [[ "$1" != all ]]; then targets=("$1"); fi
  shift
fi
build="$root/build-fuzz"
cxx=$(command -v clang++ || command -v clang++-14)

cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRFTAXIS_FUZZ=ON -DRFTAXIS_BUILD_TESTS=OFF -DRFTAXIS_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target "${targets[@]}" -j"$(nproc)"

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  flags=()
  case "$target" in
    radiotap_fuzz)
      cp "$root"/tests/data/io/corpus/*.bin "$corpus/"
      shared="$root/../shared/data/captures/radiotap-library-check"
      if [[ -d "$shared" ]]; then cp "$shared"/*.bin "$corpus/"; fi
      flags=(-max_len=4096)
      ;;
    map_fuzz)
      cp "$root"/tests/data/io/maps/corpus/*.pgm "$root"/tests/data/io/maps/corpus/*.png "$corpus/"
      flags=(-max_len=8192 -dict="$root/fuzz/map_fuzz.dict")
      ;;
    survey_fuzz)
      cp "$root"/tests/data/io/survey/corpus/*.csv "$corpus/"
      flags=(-max_len=4096 -dict="$root/fuzz/survey_fuzz.dict")
      ;;
    locate_fuzz)
      cp "$root"/tests/data/io/survey/corpus/*.csv "$corpus/"
      flags=(-max_len=4096 -dict="$root/fuzz/survey_fuzz.dict")
      ;;
    *)
      echo "fuzz.sh: unknown target $target (radiotap_fuzz, map_fuzz, survey_fuzz, locate_fuzz)" >&2
      exit 2
      ;;
  esac
  echo "fuzz.sh: $target for ${seconds} s"
  "$build/fuzz/$target" -max_total_time="$seconds" "${flags[@]}" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$@" "$corpus"
done
