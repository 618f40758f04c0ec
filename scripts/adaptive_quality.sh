#!/usr/bin/env bash
# Two modes.
#
#   scripts/adaptive_quality.sh defaults [report]
#     doc/grading.md's table of the default meshes (between its measured_defaults markers): every
#     shared label volume meshed by `cleave3 VOLUME.nrrd -o out.mesh --threads 1` (plus --report and
#     -q) at the default settings, measured by benchmark/mesh_accuracy (tets, Dice, volume error,
#     labels lost, dihedral range). The runs are the "defaults" curve of the accuracy benchmark
#     (scripts/benchmark_accuracy.sh run defaults: built from git archive HEAD, cached in
#     benchmark/results/accuracy/runs/defaults__*.json, only missing runs are meshed; its environment
#     variables apply). `report`: the table from the cache only.
#
#   scripts/adaptive_quality.sh [VOLUME.nrrd ...]
#     Tet counts and dihedral-angle range of the default (adaptive) meshes, and of the uniform meshes
#     for comparison (default: the bundled test volumes, plus the shared volumes when present).
#     Environment: LC3_BUILD_DIR (default build) holds bin/cleave3.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = defaults ]; then
  shared=$(/usr/bin/python3 -c 'import sys; sys.path.insert(0, "benchmark"); import accuracy_vs_size as a; print(",".join(a.SHARED))')
  if [ "${2:-}" != report ]; then
    LC3_ACCURACY_VOLUMES="$shared" scripts/benchmark_accuracy.sh run defaults
  fi
  exec /usr/bin/python3 benchmark/accuracy_vs_size.py grading
fi
cleave3="${LC3_BUILD_DIR:-build}/bin/cleave3"
shared=../shared/data
volumes=("$@")
if [ ${#volumes[@]} -eq 0 ]; then
  volumes=(test/data/cleaver_mickey.nrrd test/data/totalseg_abdomen_small.nrrd)
  for v in mcx_colin27 mcx_usc195_head iso2mesh_brain_aseg totalseg_torso vtk_frog_tissue; do
    [ -f "$shared/$v.nrrd" ] && volumes+=("$shared/$v.nrrd")
  done
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| volume | mode | tetrahedra | background tets per level | dihedral min | dihedral max | inverted/flat | seconds |"
echo "|---|---|---|---|---|---|---|---|"
for v in "${volumes[@]}"; do
  for mode in adaptive uniform; do
    flags=()
    [ "$mode" = uniform ] && flags=(--uniform)
    "$cleave3" "$v" -o "$work/out.mesh" --report "$work/r.json" --quiet "${flags[@]}" > /dev/null
    /usr/bin/python3 - "$v" "$mode" "$work/r.json" <<'PY'
import json, os, sys
r = json.load(open(sys.argv[3]))
levels = r.get("background_tetrahedra_per_level", [])
print("| %s | %s | %d | %s | %.2f | %.2f | %d/%d | %.1f |" % (
    os.path.basename(sys.argv[1]), sys.argv[2], r["tetrahedra"], " / ".join(str(x) for x in levels),
    r["dihedral_min"], r["dihedral_max"], r["inverted_tetrahedra"], r["flat_tetrahedra"], r["seconds"]))
PY
  done
done
