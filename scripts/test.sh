#!/usr/bin/env bash
# Builds Lattice Cleaving 3 in build/ (Release, tests on) and runs the whole
# test suite. Installs missing Debian packages first (no-op when present).
# Environment: LC3_BUILD_DIR (default build), LC3_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${LC3_BUILD_DIR:-build}"
jobs="${LC3_JOBS:-2}"

# gmsh: the test suite opens our .msh and .mesh files with the real Gmsh.
scripts/install_dependencies.sh --with-gmsh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DLC3_BUILD_TESTS=ON -DLC3_BUILD_PYTHON=ON
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
