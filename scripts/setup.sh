#!/usr/bin/env bash
# Installs drillbond's build dependencies from Debian 12 packages (needs root or sudo).
set -euo pipefail
PKGS="build-essential cmake pkg-config clang libclang-rt-14-dev libeigen3-dev liblapack-dev ninja-build libsimbody-dev libboost-graph-dev
  libboost-dev libtinyxml2-dev libgtest-dev libgmock-dev libbenchmark-dev libmuparser-dev libcli11-dev libplplot-dev
  plplot-driver-cairo libsundials-dev graphviz ccache nlohmann-json3-dev libhdf5-dev pybind11-dev python3-dev
  python3-numpy python3-pandas python3-pytest python3-distributed python3-matplotlib python3-h5py"
missing=""
for p in $PKGS; do dpkg -s "$p" > /dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  # shellcheck disable=SC2086
  $SUDO apt-get install -y -qq --no-install-recommends $missing > /dev/null
fi
echo "dependencies installed"
