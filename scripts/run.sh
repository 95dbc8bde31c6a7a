#!/usr/bin/env bash
# One command for a fresh Debian machine: installs dependencies, builds, and runs the main job
# (`rftaxis demo`) on the built-in default scenario. Results land in ./out/: PNG pictures (each
# with its gnuplot data .dat and script .gp) and CSV (the fading line, the trajectory).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" "$root/build"
mkdir -p "$root/out"
"$root/build/apps/rftaxis/rftaxis" demo --out "$root/out"
