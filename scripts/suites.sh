# shellcheck shell=bash
# The optional test suites (ROS, MPI, Python) of scripts/test.sh; sourced, not run.
#
# scripts/install-deps.sh installs what each suite needs, so the README's test command builds every
# one of them or fails: suite_cmake_args turns each suite ON (CMake then stops, naming the missing
# part) unless the user switched it off explicitly with -DRFTAXIS_<SUITE>=OFF. suite_summary says,
# after the run, which suites were built and how many tests each had.

rftaxis_suites=(ROS MPI PYTHON)

# suite_cmake_args [--sanitize] [CMAKE_ARGS...]: the user's CMake arguments, then -DRFTAXIS_<S>=ON for
# each suite the user did not set (--sanitize included: the Python tests preload the ASan runtime into
# python3, tests/python/CMakeLists.txt; docs/python.md).
suite_cmake_args() {
  local args=() a s
  for a in "$@"; do
    if [[ "$a" != "--sanitize" ]]; then args+=("$a"); fi
  done
  for s in "${rftaxis_suites[@]}"; do
    local set_by_user=0
    for a in "${args[@]}"; do
      [[ "$a" == -DRFTAXIS_${s}=* || "$a" == -DRFTAXIS_${s}:BOOL=* ]] && set_by_user=1
    done
    if ((set_by_user == 0)); then
      args+=("-DRFTAXIS_${s}=ON")
    fi
  done
  printf '%s\n' "${args[@]}"
}

# suite_summary BUILD_DIR: one line per suite, built or off, with its number of tests.
suite_summary() {
  local build=$1 s value count
  echo "suites in $build:"
  count=$(ctest --test-dir "$build" -N | sed -n 's/^Total Tests: //p')
  echo "  library + CLI: built (${count:-0} tests in all)"
  for s in "${rftaxis_suites[@]}"; do
    value=$(sed -n "s/^RFTAXIS_${s}:BOOL=//p" "$build/CMakeCache.txt")
    case $s in
      ROS) count=$(ctest --test-dir "$build" -N -L '^ros$' | sed -n 's/^Total Tests: //p') ;;
      MPI) count=$(ctest --test-dir "$build" -N -R '_mpi' | sed -n 's/^Total Tests: //p') ;;
      PYTHON) count=$(ctest --test-dir "$build" -N -R '^python\.' | sed -n 's/^Total Tests: //p') ;;
    esac
    if [[ "$value" == ON ]]; then
      echo "  $s: built (${count:-0} tests)"
    else
      echo "  $s: OFF (switched off: -DRFTAXIS_${s}=${value:-unset})"
    fi
  done
}
