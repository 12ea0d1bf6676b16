#!/usr/bin/env bash
# Installs the Debian packages that building, testing and the examples need.
# Idempotent: does nothing when every package is already installed.
# libclang-rt-14-dev holds clang's sanitizer and libFuzzer runtimes: clang only
# recommends it, and recommends are not installed here. doxygen builds (and CI
# checks) the API reference.
set -euo pipefail
packages=(cmake ninja-build g++ clang libclang-rt-14-dev libboost-math-dev libboost-dev
          libeigen3-dev libgsl-dev libgtest-dev libgmock-dev libbenchmark-dev nlohmann-json3-dev
          libcli11-dev gnuplot-nox libomp-dev lammps valgrind doxygen)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
