#!/usr/bin/env bash
# Configures and builds rftaxis. Usage: scripts/build.sh [BUILD_DIR] [extra cmake args...]
# CMake's messages are shown: among them, which optional suites (ROS, MPI, Python) are built.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
shift || true
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE="${RFTAXIS_BUILD_TYPE:-Release}" "$@"
cmake --build "$build" -j"$(nproc)"
