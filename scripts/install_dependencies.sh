#!/usr/bin/env bash
# Installs every Debian 12 package Lattice Cleaving 3 needs to build, test, benchmark and plot.
# A no-op (no apt-get call at all) when everything is already present.
# Optional extras: --with-gmsh (the Gmsh compatibility test; gmsh pulls in
# OpenCASCADE, ~40 MB download / ~150 MB installed, so it is not default),
# --with-clang (the reader fuzzers of scripts/fuzz.sh).
set -euo pipefail
extra=()
for arg in "$@"; do
  case "$arg" in
    --with-gmsh) extra+=(gmsh) ;;
    --with-clang) extra+=(clang-14 libclang-rt-14-dev) ;;
    *) echo "install_dependencies: unknown option $arg (--with-gmsh, --with-clang)" >&2; exit 2 ;;
  esac
done
packages=(
  build-essential cmake pkg-config
  libcgal-dev libboost-dev libgmp-dev libmpfr-dev libeigen3-dev libtbb-dev zlib1g-dev
  libtet1.5-dev
  googletest libgtest-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-meshio
  pybind11-dev python3-pybind11 python3-pytest python3-scipy python3-dolfinx
  clang-format
  doxygen
)
packages+=("${extra[@]}")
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
