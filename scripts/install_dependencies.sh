#!/usr/bin/env bash
# Installs every Debian 12 package Lattice Cleaving 3 needs to build, test, benchmark and plot.
# A no-op (no apt-get call at all) when everything is already present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libcgal-dev libboost-dev libgmp-dev libmpfr-dev libeigen3-dev libtbb-dev zlib1g-dev
  libtet1.5-dev
  googletest libgtest-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-meshio
  clang-format
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_dependencies: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
