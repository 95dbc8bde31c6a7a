#!/usr/bin/env bash
# Installs the Debian packages rftaxis needs, and only those that are missing (idempotent).
# Usage: scripts/install-deps.sh [--with-fuzz]   (--with-fuzz adds clang + its sanitizer/fuzzer runtime)
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
          libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox libpcap-dev libpng-dev
          libnanoflann-dev libssl-dev)
# ROS 1 (Debian's ros_comm 1.15) for apps/ros and its tests (docs/ros.md): roscpp and the messages the
# nodes use, actionlib + move_base_msgs (~drive: move_base), librosbag-dev (the bag replay),
# python3-gencpp (wifi_sensor messages), rosmaster, roslaunch and rosbag (the graph tests), rostopic.
packages+=(libroscpp-dev libstd-msgs-dev ros-std-msgs libgeometry-msgs-dev libnav-msgs-dev libactionlib-dev
           libmove-base-msgs-dev librosbag-dev python3-gencpp python3-rosmaster python3-roslaunch python3-rosbag
           python3-rostopic)
# Python bindings (python/, docs/python.md): pybind11 and the interpreter's headers, numpy, pytest;
# pandas (simulate's episodes as a DataFrame) and matplotlib (examples/python/window_sweep.py), which
# the Python tests exercise.
packages+=(python3-dev pybind11-dev python3-numpy python3-pytest python3-pandas python3-matplotlib)
# MPI sweeps (rftaxis_sweep_mpi under mpirun, docs/sweep.md): Debian's OpenMPI.
packages+=(libopenmpi-dev openmpi-bin)
if [[ "${1:-}" == "--with-fuzz" ]]; then packages+=(clang libclang-rt-14-dev); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
