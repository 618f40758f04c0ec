#!/usr/bin/env bash
# Done-when check of issue #5: cleave3 meshes every label volume of the
# shared data folder from its .nrrd and from its .nii.gz copy with identical
# results (byte-identical medit files: no timestamps or paths inside).
#
# The two totalseg_* volumes are the documented exception: their .nii.gz
# carries an sform origin while the .nrrd copy has origin 0. For them the
# check is (1) with the NIfTI origin zeroed (a patched copy), the mesh is
# byte-identical to the NRRD one, and (2) with the real origin, the mesh is
# valid, its box is the NRRD box moved by the origin, and the materials are
# the same (the lattice is anchored at the box corner, so the mesh is the
# translated one up to floating-point decisions taken in absolute
# coordinates; the counts are printed).
#
# Big volumes use a coarse cell size (3 voxels) so that the whole check takes
# minutes. Not part of CTest (too slow for CI).
#
# Usage: scripts/check_nrrd_nifti_identical.sh [CLEAVE3] [DATA_DIR] [WORK_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
cleave3="${1:-${LC3_BUILD_DIR:-build}/bin/cleave3}"
data="${2:-../shared/data}"
work="${3:-$(mktemp -d "${TMPDIR:-/tmp}/lc3-nrrd-nifti.XXXXXX")}"
mkdir -p "$work"
python=/usr/bin/python3

# name cell-size (empty: the default, the voxel spacing)
cases=(
  "cleaver_mickey "
  "itksnap_mricrop_seg "
  "totalseg_abdomen_small "
  "totalseg_torso "
  "vtk_frog_tissue 3"
  "iso2mesh_brain_aseg 3"
  "iso2mesh_head3 3"
  "mcx_colin27 3"
  "mcx_usc195_head 3"
  "mcx_digimouse 0.6"
)

zero_origin() {  # zero_origin IN.nii.gz OUT.nii.gz: sform/qform translation := 0
  "$python" - "$1" "$2" <<'PY'
import gzip, struct, sys
h = bytearray(gzip.open(sys.argv[1]).read())
for row in range(3):
    struct.pack_into("<f", h, 280 + 16 * row + 12, 0.0)  # srow_x/y/z[3]
struct.pack_into("<3f", h, 268, 0.0, 0.0, 0.0)           # qoffset_x/y/z
gzip.open(sys.argv[2], "wb").write(bytes(h))
PY
}

compare_translated() {  # compare_translated NII NRRD_MESH NII_MESH
  "$python" - "$cleave3" "$1" "$2" "$3" <<'PY'
import re, subprocess, sys
exe, nii, a, b = sys.argv[1:5]
info = subprocess.run([exe, "--info", nii], capture_output=True, text=True, check=True).stdout
origin = [float(x) for x in re.search(r"origin \(centre of voxel 0,0,0\): (\S+) (\S+) (\S+)", info).groups()]
def stats(path):
    r = subprocess.run([exe, "--check", path, "--json"], capture_output=True, text=True).stdout
    box = [float(x) for x in re.search(r'"box": \[([^\]]*)\]', r).group(1).split(",")]
    mats = {int(m): float(v) for m, v in re.findall(r'"(-?\d+)": \{"tetrahedra": \d+, "volume": ([-0-9.e+]+)', r)}
    n = lambda k: int(re.search(rf'"{k}": (\d+)', r).group(1))
    return box, mats, n("vertices"), n("tetrahedra"), '"valid": true' in r
ba, ma, va, ta, oka = stats(a)
bb, mb, vb, tb, okb = stats(b)
shift = max(abs(bb[c] - ba[c] - origin[c % 3]) for c in range(6))
vol = max(abs(mb.get(m, 0.0) - ma[m]) / ma[m] for m in ma)
print(f"translated {nii.rsplit('/', 1)[-1]}: sform origin {origin}; box moved by it (deviation {shift:.2g}); "
      f"vertices {va} vs {vb}, tetrahedra {ta} vs {tb}; material volumes within {vol:.2g} relative; "
      f"both valid: {oka and okb}")
sys.exit(0 if oka and okb and shift < 1e-9 and set(ma) == set(mb) else 1)
PY
}

failures=0
for c in "${cases[@]}"; do
  read -r name h <<<"$c"
  args=(--quiet --threads "${LC3_THREADS:-2}")
  [ -n "${h:-}" ] && args+=(--cell-size "$h")
  start=$(date +%s)
  "$cleave3" "$data/$name.nrrd" -o "$work/$name.nrrd.mesh" "${args[@]}"
  "$cleave3" "$data/$name.nii.gz" -o "$work/$name.nii.mesh" "${args[@]}"
  seconds=$(($(date +%s) - start))
  tets=$(awk '/^Tetrahedra/{getline; print; exit}' "$work/$name.nrrd.mesh")
  if cmp -s "$work/$name.nrrd.mesh" "$work/$name.nii.mesh"; then
    echo "identical  $name (cell size ${h:-default}, $tets tetrahedra, ${seconds} s)"
  elif [[ $name == totalseg_* ]]; then
    zero_origin "$data/$name.nii.gz" "$work/$name.origin0.nii.gz"
    "$cleave3" "$work/$name.origin0.nii.gz" -o "$work/$name.origin0.mesh" "${args[@]}"
    if cmp -s "$work/$name.nrrd.mesh" "$work/$name.origin0.mesh"; then
      echo "identical  $name with the NIfTI origin set to 0 (cell size ${h:-default}, $tets tetrahedra, ${seconds} s)"
    else
      echo "DIFFERENT  $name even with the NIfTI origin set to 0"
      failures=$((failures + 1))
    fi
    if ! compare_translated "$data/$name.nii.gz" "$work/$name.nrrd.mesh" "$work/$name.nii.mesh"; then
      failures=$((failures + 1))
    fi
  else
    echo "DIFFERENT  $name (cell size ${h:-default})"
    failures=$((failures + 1))
  fi
done
if [ "$failures" -eq 0 ]; then
  echo "check_nrrd_nifti_identical: all passed ($work)"
else
  echo "check_nrrd_nifti_identical: $failures failed ($work)"
  exit 1
fi
