#!/usr/bin/env bash
# Installs the Debian packages blockwork needs (nothing is vendored or
# downloaded). Idempotent: only missing packages are installed.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsundials-dev libboost-graph-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libyaml-cpp-dev
  clang-14 libclang-rt-14-dev
  libopenmpi-dev openmpi-bin
  graphviz gnuplot-nox doxygen
  dpkg-dev libsuitesparse-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
else
  echo "setup: all packages present" >&2
fi
# SUNDIALS at -O2 from Debian's source package, into the cache (once).
"$(dirname "$0")/sundials.sh" > /dev/null
