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

# ONE-LINE SWITCH: 1 = mesh the input with `cleave3 INPUT -o OUT.mesh` (wired in
# tools/cleave3_meshing.h); 0 = only check the bundled reference mesh (for use
# while the meshing driver is broken or absent).
meshing_available=1

if [ "$meshing_available" = 1 ]; then
  "$build_dir/bin/cleave3" "$input" -o "$output" --report "$build_dir/abdomen.json"
  echo "Wrote $output and $build_dir/abdomen.json"
  "$build_dir/bin/cleave3" --check "$output"
else
  echo "Meshing is not wired into cleave3 yet: checking the bundled reference mesh."
  "$build_dir/bin/cleave3" --check test/data/kuhn_box_two_materials.mesh
fi
