#!/usr/bin/env bash
# One command for a fresh Debian machine: installs dependencies, builds and runs the whole test suite.
# Usage: scripts/test.sh [--sanitize] [-DRFTAXIS_ROS=OFF] [-DRFTAXIS_MPI=OFF] [-DRFTAXIS_PYTHON=OFF] [CMAKE_ARGS...]
#   (default)   Release build in ./build
#   --sanitize  ASan + UBSan build in ./build-asan (the Python suite too, its python3 with the ASan
#               runtime preloaded: docs/python.md)
# Every optional suite (ROS, MPI, Python) is built, or the configure step fails naming what is
# missing: switch one off explicitly with -DRFTAXIS_<SUITE>=OFF (scripts/suites.sh). The last lines
# say which suites were built.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/scripts/suites.sh"
mapfile -t cmake_args < <(suite_cmake_args "$@")
"$root/scripts/install-deps.sh"
status=0
if [[ " $* " == *" --sanitize "* ]]; then
  build="$root/build-asan"
  export RFTAXIS_BUILD_TYPE=RelWithDebInfo
  "$root/scripts/build.sh" "$build" -DRFTAXIS_SANITIZE=ON "${cmake_args[@]}"
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
else
  build="$root/build"
  "$root/scripts/build.sh" "$build" "${cmake_args[@]}"
fi
# A failed test runs once more (--repeat until-pass:2) and fails only if it fails again. Every
# statistical test is seeded, so it fails again. The ROS graph tests run in real time through
# rosmaster, so a scheduling hiccup can change one of their episodes: an episode that orbits its
# node until the budget (docs/ros.md, "Known flake"; 1 run in 7 of ros_fault_test's
# OdometryJumpIsRemoved... on this machine). CTest prints every rerun.
ctest --test-dir "$build" -j"$(nproc)" --output-on-failure --repeat until-pass:2 || status=$?
suite_summary "$build"
exit "$status"
