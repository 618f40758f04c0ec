#!/usr/bin/env bash
# Tet counts and dihedral-angle range of the default (adaptive) meshes, and
# of the uniform meshes for comparison, as the markdown table quoted in
# doc/grading.md. Usage: scripts/adaptive_quality.sh [VOLUME.nrrd ...]
# (default: the bundled test volumes, plus the shared volumes when present).
# Environment: LC3_BUILD_DIR (default build) holds bin/cleave3.
set -euo pipefail
cd "$(dirname "$0")/.."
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
