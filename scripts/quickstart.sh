#!/usr/bin/env bash
# Quick start: installs dependencies, builds cleave3 in build/, meshes the
# bundled abdomen segmentation and prints the mesh quality report.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${LC3_BUILD_DIR:-build}"

scripts/install_dependencies.sh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j "${LC3_JOBS:-2}" --target cleave3

input=test/data/totalseg_abdomen_small.nrrd   # TotalSegmentator CT labels, 122x101x30, 3 mm, Apache-2.0
output="$build_dir/abdomen.mesh"

# Meshing prints a summary (lattice, counts, validity, angles, per-material
# volumes); the checker then prints the full exact-predicate report of the
# file as written.
"$build_dir/bin/cleave3" "$input" -o "$output" --report "$build_dir/abdomen.json"
echo "Wrote $output and $build_dir/abdomen.json"
"$build_dir/bin/cleave3" --check "$output"
