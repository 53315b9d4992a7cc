#!/usr/bin/env bash
# Installs every Debian 12 package densa needs to build, test, benchmark and fuzz (run as root),
# and ParaView into build/paraview (.ci/install-paraview.sh).
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
packages=(
  build-essential cmake pkg-config git
  libomp-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev libeigen3-dev
  zlib1g-dev libvtk9-dev libosmesa6-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  clang libclang-rt-14-dev python3
  python3-numpy python3-scipy python3-pandas python3-matplotlib python3-pytest flake8
  slurm-wlm munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# ParaView 5.11 for the ParaView tests (tests/paraview/), unpacked into build/paraview beside the
# system VTK (it cannot be installed together with libvtk9-dev).
bash "$(dirname "$0")/install-paraview.sh"
