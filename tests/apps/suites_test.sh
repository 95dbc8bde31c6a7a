#!/usr/bin/env bash
# Issue 26, item 4: the README's test command (scripts/test.sh) builds every optional suite (ROS, MPI,
# Python) or fails, unless one is switched off explicitly; it says at the end which were built.
#  - scripts/suites.sh turns each suite ON unless the user set it, and keeps the user's OFF;
#  - the configure step test.sh runs, with roscpp hidden from pkg-config, fails and names the switch
#    (-DRFTAXIS_ROS=OFF); given that switch, it configures and says ROS is off (and warns that
#    roscpp is missing, where build.sh shows it);
#  - the summary names each suite of this build.
# Usage: suites_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -u
src=$1 build=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0 passes=0
pass() { echo "ok   $1"; passes=$((passes + 1)); }
fail() { echo "FAIL $1"; failures=$((failures + 1)); }
source "$src/scripts/suites.sh"

text=$(suite_cmake_args | tr '\n' ' ')
[[ "$text" == *"-DRFTAXIS_ROS=ON"* && "$text" == *"-DRFTAXIS_MPI=ON"* && "$text" == *"-DRFTAXIS_PYTHON=ON"* ]] \
  && pass "every suite ON by default: $text" || fail "not every suite ON by default: $text"
text=$(suite_cmake_args -DRFTAXIS_ROS=OFF -DFOO=1 | tr '\n' ' ')
[[ "$text" == *"-DRFTAXIS_ROS=OFF"* && "$text" != *"-DRFTAXIS_ROS=ON"* && "$text" == *"-DFOO=1"* ]] \
  && pass "the user's -DRFTAXIS_ROS=OFF kept: $text" || fail "the user's OFF not kept: $text"
text=$(suite_cmake_args --sanitize | tr '\n' ' ')
[[ "$text" == *"-DRFTAXIS_PYTHON=ON"* && "$text" != *"--sanitize"* ]] \
  && pass "--sanitize: Python ON too (ASan runtime preloaded): $text" || fail "--sanitize: $text"

# pkg-config without roscpp: every .pc file of its search path but roscpp's.
mkdir -p "$work/pc"
IFS=: read -r -a pc_dirs <<<"$(pkg-config --variable pc_path pkg-config)"
for d in "${pc_dirs[@]}"; do
  [[ -d "$d" ]] || continue
  for f in "$d"/*.pc; do
    [[ -e "$f" && "$(basename "$f")" != roscpp.pc && ! -e "$work/pc/$(basename "$f")" ]] && ln -s "$f" "$work/pc/"
  done
done
configure() {  # configure DIR ARGS...: the project without tests and benchmarks, roscpp hidden
  local dir=$1; shift
  PKG_CONFIG_LIBDIR="$work/pc" PKG_CONFIG_PATH="" cmake -S "$src" -B "$dir" -DCMAKE_BUILD_TYPE=Release \
    -DRFTAXIS_BUILD_TESTS=OFF -DRFTAXIS_BUILD_BENCH=OFF "$@"
}
mapfile -t args < <(suite_cmake_args)
if configure "$work/required" "${args[@]}" >"$work/required.log" 2>&1; then
  fail "configure with roscpp missing succeeded (the ROS suite would vanish)"
elif grep -q -- "-DRFTAXIS_ROS=OFF" "$work/required.log"; then
  pass "configure with roscpp missing fails and names -DRFTAXIS_ROS=OFF"
else
  fail "configure with roscpp missing failed without naming -DRFTAXIS_ROS=OFF"; cat "$work/required.log"
fi
mapfile -t args < <(suite_cmake_args -DRFTAXIS_ROS=OFF)
# (in the same build directory: the compilers are not detected again)
if configure "$work/required" "${args[@]}" >"$work/off.log" 2>&1; then
  grep -q "rftaxis suites built: .*off: ROS" "$work/off.log" && grep -q "roscpp not found: the ROS suite is not built" "$work/off.log" && pass "-DRFTAXIS_ROS=OFF: configures, says ROS is off" \
    || { fail "-DRFTAXIS_ROS=OFF: no suite line"; cat "$work/off.log"; }
else
  fail "-DRFTAXIS_ROS=OFF with roscpp missing: configure failed"; cat "$work/off.log"
fi

summary=$(suite_summary "$build")
echo "$summary"
for s in ROS MPI PYTHON; do
  value=$(sed -n "s/^RFTAXIS_${s}:BOOL=//p" "$build/CMakeCache.txt")
  want="OFF"; [[ "$value" == ON ]] && want="built"
  grep -q "^  $s: $want" <<<"$summary" && pass "summary: $s $want" || fail "summary: $s not '$want'"
done

echo "$passes passed, $failures failed"
((failures == 0))
