#!/usr/bin/python3
# End-to-end check of cleave3's inputs and outputs against real clients.
#
# 1. Writes one small label volume in every input format we read (NRRD,
#    NIfTI-1 .nii.gz, MetaImage .mha / .mhd+.raw / .mhd+.zraw with MSB data,
#    VTK legacy ASCII and BINARY, with a non-trivial spacing and origin) and
#    checks that cleave3 gives byte-identical medit files for all of them.
# 2. Meshes it into every output format (.mesh .meshb .vtu .vtm .msh
#    .node/.ele and --surfaces; .vtu/.vtm/.msh binary by default, with
#    --ascii, and VTU zlib with --vtu-compression zlib and zlib-fast) and reads each back
#    with Debian's meshio: same points (bit-exact between the binary files
#    and the 17-digit text ones), tetrahedra, materials, and the Gmsh
#    physical groups / .meshb refs / interface .vtu / OFF surfaces match the
#    medit triangles and their patch table.
# 3. Indicator volumes (-I): three float fields written here; the mesh has
#    materials 1..3 in the order given.
#
# Usage: check_formats_meshio.py CLEAVE3 WORK_DIR
# Exit 0: pass, 1: fail, 77: skipped (no numpy/meshio for this interpreter).
import gzip
import os
import re
import struct
import subprocess
import sys
import zlib

try:
    import numpy as np
    import meshio
except ImportError as e:
    print(f"SKIP: {e.name} is not installed for {sys.executable}")
    sys.exit(77)

from check_support import Checks  # noqa: E402

cleave3, work = sys.argv[1], sys.argv[2]
checks = Checks(work)
failures, expect, path = checks.failures, checks.expect, checks.path


def run(*args):
    r = subprocess.run([cleave3, *args], capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"cleave3 {' '.join(args)} exited {r.returncode}: {r.stderr.strip()}")
    return r


# ---------------------------------------------------------------- the volume
# x fastest: array index [z, y, x]. Two balls and a slab in a background, 4 labels.
nx, ny, nz = 14, 12, 10
spacing = (1.5, 2.0, 2.5)
origin = (-7.25, 3.0, 10.5)
z, y, x = np.mgrid[0:nz, 0:ny, 0:nx]
labels = np.zeros((nz, ny, nx), dtype=np.int16)
labels[(x - 4) ** 2 + (y - 5) ** 2 + (z - 4) ** 2 < 10] = 3
labels[(x - 9) ** 2 + (y - 6) ** 2 + (z - 5) ** 2 < 8] = 7
labels[(z >= 7) & (labels == 0)] = 300  # needs 16 bits


def write_nrrd(p, a, tname):
    with open(p, "wb") as f:
        f.write(b"NRRD0004\n")
        f.write(f"type: {tname}\ndimension: 3\nsizes: {nx} {ny} {nz}\nendian: little\nencoding: raw\n".encode())
        f.write(f"space dimension: 3\nspace directions: ({spacing[0]},0,0) (0,{spacing[1]},0) (0,0,{spacing[2]})\n".encode())
        f.write(f"space origin: ({origin[0]},{origin[1]},{origin[2]})\n\n".encode())
        f.write(a.astype("<" + a.dtype.str[1:]).tobytes())


def write_nifti_gz(p, a):
    hdr = bytearray(352)
    struct.pack_into("<i", hdr, 0, 348)
    struct.pack_into("<8h", hdr, 40, 3, nx, ny, nz, 1, 1, 1, 1)
    struct.pack_into("<hh", hdr, 70, 4, 16)  # int16
    struct.pack_into("<8f", hdr, 76, 1, *spacing, 0, 0, 0, 0)
    struct.pack_into("<f", hdr, 108, 352)
    struct.pack_into("<ff", hdr, 112, 1, 0)
    struct.pack_into("<hh", hdr, 252, 0, 1)  # qform 0, sform 1
    struct.pack_into("<4f", hdr, 280, spacing[0], 0, 0, origin[0])
    struct.pack_into("<4f", hdr, 296, 0, spacing[1], 0, origin[1])
    struct.pack_into("<4f", hdr, 312, 0, 0, spacing[2], origin[2])
    hdr[344:348] = b"n+1\0"
    with gzip.open(p, "wb") as f:
        f.write(bytes(hdr) + a.astype("<i2").tobytes())


def mha_header(etype, msb, compressed, datafile, size=None):
    h = (f"ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = {msb}\n"
         f"CompressedData = {compressed}\n")
    if size is not None:
        h += f"CompressedDataSize = {size}\n"
    h += (f"TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = {origin[0]} {origin[1]} {origin[2]}\n"
          f"ElementSpacing = {spacing[0]} {spacing[1]} {spacing[2]}\nDimSize = {nx} {ny} {nz}\n"
          f"ElementType = {etype}\nElementDataFile = {datafile}\n")
    return h.encode()


def write_vtk(p, a, binary):
    with open(p, "wb") as f:
        f.write(b"# vtk DataFile Version 3.0\nlabels written by check_formats_meshio.py\n")
        f.write(b"BINARY\n" if binary else b"ASCII\n")
        f.write(f"DATASET STRUCTURED_POINTS\nDIMENSIONS {nx} {ny} {nz}\n".encode())
        f.write(f"SPACING {spacing[0]} {spacing[1]} {spacing[2]}\nORIGIN {origin[0]} {origin[1]} {origin[2]}\n".encode())
        f.write(f"POINT_DATA {nx * ny * nz}\nSCALARS labels short 1\nLOOKUP_TABLE default\n".encode())
        if binary:
            f.write(a.astype(">i2").tobytes())
        else:
            flat = a.ravel()
            for i in range(0, flat.size, 12):
                f.write((" ".join(str(v) for v in flat[i:i + 12]) + "\n").encode())


inputs = {}
write_nrrd(path("labels.nrrd"), labels, "short")
inputs["nrrd"] = path("labels.nrrd")
write_nifti_gz(path("labels.nii.gz"), labels)
inputs["nifti"] = path("labels.nii.gz")
with open(path("labels.mha"), "wb") as f:  # single file, little-endian, uncompressed
    f.write(mha_header("MET_SHORT", "False", "False", "LOCAL") + labels.astype("<i2").tobytes())
inputs["mha"] = path("labels.mha")
with open(path("labels_msb.mha"), "wb") as f:  # single file, big-endian, zlib
    data = zlib.compress(labels.astype(">i2").tobytes())
    f.write(mha_header("MET_SHORT", "True", "True", "LOCAL", len(data)) + data)
inputs["mha_msb_zlib"] = path("labels_msb.mha")
with open(path("labels_raw.mhd"), "wb") as f:  # header + .raw, uint16
    f.write(mha_header("MET_USHORT", "False", "False", "labels_raw.raw"))
with open(path("labels_raw.raw"), "wb") as f:
    f.write(labels.astype("<u2").tobytes())
inputs["mhd_raw"] = path("labels_raw.mhd")
with open(path("labels_z.mhd"), "wb") as f:  # header + .zraw, int32
    f.write(mha_header("MET_INT", "False", "True", "labels_z.zraw"))
with open(path("labels_z.zraw"), "wb") as f:
    f.write(zlib.compress(labels.astype("<i4").tobytes()))
inputs["mhd_zraw"] = path("labels_z.mhd")
write_vtk(path("labels_ascii.vtk"), labels, False)
inputs["vtk_ascii"] = path("labels_ascii.vtk")
write_vtk(path("labels_binary.vtk"), labels, True)
inputs["vtk_binary"] = path("labels_binary.vtk")

reference = None
for name, src in inputs.items():
    out = path(f"from_{name}.mesh")
    run(src, "-o", out, "--quiet", "--threads", "1")
    if not os.path.exists(out):
        failures.append(f"{name}: no mesh written")
        continue
    data = open(out, "rb").read()
    if reference is None:
        reference = data
    elif data != reference:
        failures.append(f"{name}: the mesh differs from the one of the NRRD input")

# ---------------------------------------------------------------- outputs
base = path("all")
run(inputs["nrrd"], "-o", base + ".mesh", "-o", base + ".meshb", "-o", base + ".vtu", "-o", base + ".vtm",
    "-o", base + ".msh", "-o", base + ".node", "--surfaces", path("surfaces"), "--quiet")
run(inputs["nrrd"], "-o", path("text.vtu"), "-o", path("text.vtm"), "-o", path("text.msh"), "--ascii", "--quiet")
run(inputs["nrrd"], "-o", path("zlib.vtu"), "-o", path("zlib.vtm"), "--vtu-compression", "zlib", "--quiet")
run(inputs["nrrd"], "-o", path("fast.vtu"), "-o", path("fast.vtm"), "--vtu-compression", "zlib-fast", "--quiet")
for name, head in [("zlib.vtu", b'compressor="vtkZLibDataCompressor"'),
                   ("fast.vtu", b'compressor="vtkZLibDataCompressor"'), ("all.vtu", b'<AppendedData encoding="raw">'),
                   ("text.vtu", b'format="ascii"'), ("all.msh", b"4.1 1 8"), ("text.msh", b"4.1 0 8")]:
    expect(f"{name} is written as expected", head in open(path(name), "rb").read(4096), True)
expect("all.vtu (default: raw) has no compressor", b"compressor" in open(path("all.vtu"), "rb").read(4096), False)
medit = meshio.read(base + ".mesh", file_format="medit")
med = {c.type: c.data for c in medit.cells}
refs = {c.type: r for c, r in zip(medit.cells, medit.cell_data["medit:ref"])}
tets, tet_mat = med["tetra"], np.asarray(refs["tetra"], dtype=int)
tris, tri_ref = med["triangle"], np.asarray(refs["triangle"], dtype=int)
expect("materials in the medit file", sorted(set(tet_mat.tolist())), [0, 3, 7, 300])
patches = {}
for line in open(base + ".mesh"):
    m = re.match(r"# patch (\d+) = materials (-?\d+) (-?\d+)", line)
    if m:
        patches[int(m.group(1))] = (int(m.group(2)), int(m.group(3)))
expect("patch table is complete", sorted(patches), sorted(set(tri_ref.tolist())))
lo = np.array(origin) - 0.5 * np.array(spacing)
hi = np.array(origin) + (np.array([nx, ny, nz]) - 0.5) * np.array(spacing)
expect("mesh bounding box min (spacing and origin honoured)", np.allclose(medit.points.min(0), lo, atol=1e-4), True)
expect("mesh bounding box max", np.allclose(medit.points.max(0), hi, atol=1e-4), True)

exact_points = meshio.read(path("text.vtu")).points  # 17 significant digits: the doubles themselves
for name in ["all.vtu", "text.vtu", "zlib.vtu", "fast.vtu", "all_tetrahedra.vtu", "text_tetrahedra.vtu",
             "zlib_tetrahedra.vtu", "fast_tetrahedra.vtu"]:
    vtu = meshio.read(path(name))
    expect(f"{name} cell types", [c.type for c in vtu.cells], ["tetra"])
    expect(f"{name} points", len(vtu.points), len(medit.points))
    expect(f"{name} coordinates (bit-exact)", np.array_equal(vtu.points, exact_points), True)
    expect(f"{name} coordinates", np.allclose(vtu.points, medit.points, atol=1e-5), True)
    expect(f"{name} tetrahedra", vtu.cells[0].data.tolist(), tets.tolist())
    expect(f"{name} material", np.asarray(vtu.cell_data["material"][0]).tolist(), tet_mat.tolist())
    expect(f"{name} material dtype", str(np.asarray(vtu.cell_data["material"][0]).dtype), "int32")

# .meshb: the ASCII medit content, bit-exact coordinates.
mb = meshio.read(base + ".meshb")
mbc = {c.type: c.data for c in mb.cells}
mbr = {c.type: r for c, r in zip(mb.cells, mb.cell_data["medit:ref"])}
expect("meshb version word", struct.unpack("<ii", open(base + ".meshb", "rb").read(8)), (1, 3))
expect("meshb coordinates (bit-exact)", np.array_equal(mb.points, exact_points), True)
expect("meshb tetrahedra", mbc["tetra"].tolist(), tets.tolist())
expect("meshb tetrahedron refs = materials", np.asarray(mbr["tetra"]).tolist(), tet_mat.tolist())
expect("meshb triangles", mbc["triangle"].tolist(), tris.tolist())
expect("meshb triangle refs = patch ids", np.asarray(mbr["triangle"]).tolist(), tri_ref.tolist())

# .vtm: the interface triangles, with their material pairs.
for name in ["all_interfaces.vtu", "text_interfaces.vtu", "zlib_interfaces.vtu", "fast_interfaces.vtu"]:
    iv = meshio.read(path(name))
    expect(f"{name} cell types", [c.type for c in iv.cells], ["triangle"])
    vid = np.asarray(iv.point_data["vertex"])
    expect(f"{name} points are mesh vertices", np.array_equal(iv.points, exact_points[vid]), True)
    expect(f"{name} triangles = medit triangles", vid[iv.cells[0].data].tolist(), tris.tolist())
    expect(f"{name} interface = medit ref", np.asarray(iv.cell_data["interface"][0]).tolist(), tri_ref.tolist())
    pairs = np.asarray(iv.cell_data["materials"][0])
    expect(f"{name} materials = the patch table's pair",
           [tuple(sorted(p)) for p in pairs.tolist()], [patches[int(r)] for r in tri_ref])
for name in ["all.vtm", "text.vtm", "zlib.vtm", "fast.vtm"]:
    stem = name[:-4]
    expect(f"{name} names its blocks", re.findall(r'file="([^"]+)"', open(path(name)).read()),
           [stem + "_tetrahedra.vtu", stem + "_interfaces.vtu"])

tg = meshio.read(base + ".node")
expect("tetgen points", len(tg.points), len(medit.points))
expect("tetgen coordinates", np.allclose(tg.points, medit.points, atol=1e-5), True)
expect("tetgen tetrahedra", tg.cells[0].data.tolist(), tets.tolist())
expect("tetgen region attribute", np.asarray(tg.cell_data["tetgen:ref"][0]).tolist(), tet_mat.tolist())
tg2 = meshio.read(base + ".ele")
expect("tetgen via .ele", len(tg2.cells[0].data), len(tets))

for msh_name in ["all.msh", "text.msh"]:
    msh = meshio.read(path(msh_name))
    expect(f"{msh_name} points", len(msh.points), len(medit.points))
    expect(f"{msh_name} coordinates", np.array_equal(msh.points, exact_points), True)
    names = {(int(v[0]), int(v[1])): k for k, v in msh.field_data.items()}
    per_material, per_patch = {}, {}
    tet_rows = []
    for block, phys in zip(msh.cells, msh.cell_data["gmsh:physical"]):
        tags = set(np.asarray(phys).tolist())
        expect(f"{msh_name}: one physical tag per {block.type} block", len(tags), 1)
        dim = 3 if block.type == "tetra" else 2
        name = names.get((tags.pop(), dim), "?")
        if block.type == "tetra":
            m = re.fullmatch(r"material_(-?\d+)", name)
            expect(f"{msh_name}: name of a 3D physical group", bool(m), True)
            if m:
                per_material[int(m.group(1))] = per_material.get(int(m.group(1)), 0) + len(block.data)
                tet_rows += [tuple(sorted(t)) + (int(m.group(1)),) for t in block.data.tolist()]
        else:
            expect(f"{msh_name} surface element type", block.type, "triangle")
            m = re.fullmatch(r"(?:interface_(-?\d+)_(-?\d+)|boundary_(-?\d+))", name)
            expect(f"{msh_name}: name of a 2D physical group ({name})", bool(m), True)
            if m:
                key = (int(m.group(1)), int(m.group(2))) if m.group(1) else (-1, int(m.group(3)))
                per_patch[key] = per_patch.get(key, 0) + len(block.data)
    want_material = {int(k): int(v) for k, v in zip(*np.unique(tet_mat, return_counts=True))}
    expect(f"{msh_name} tetrahedra per material", per_material, want_material)
    expect(f"{msh_name} tetrahedra (as sets, with material)", sorted(tet_rows),
           sorted(tuple(sorted(t)) + (int(m),) for t, m in zip(tets.tolist(), tet_mat.tolist())))
    want_patch = {patches[int(k)]: int(v) for k, v in zip(*np.unique(tri_ref, return_counts=True))}
    expect(f"{msh_name} triangles per interface", per_patch, want_patch)

surface_total = 0
for (a, b), count in want_patch.items():
    name = f"surface_{b}_outside.off" if a == -1 else f"surface_{a}_{b}.off"
    p = os.path.join(path("surfaces"), name)
    if not os.path.exists(p):
        failures.append(f"missing surface file {name}")
        continue
    s = meshio.read(p)
    expect(f"{name} triangles", sum(len(c.data) for c in s.cells), count)
    expect(f"{name} has only used vertices", len(np.unique(s.cells[0].data)), len(s.points))
    surface_total += count
expect("surface files", sorted(os.listdir(path("surfaces"))),
       sorted(f"surface_{b}_outside.off" if a == -1 else f"surface_{a}_{b}.off" for a, b in want_patch))
expect("triangles over all surfaces", surface_total, len(tris))

# ---------------------------------------------------------------- -I
fields = []
cx = np.array([3.0, 9.0, 6.0])
for m, c in enumerate([(4, 5, 4), (9, 6, 5)]):
    d = np.sqrt((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2)
    fields.append(np.clip(1.0 - d / 4.0, 0, 1).astype(np.float32))
fields.insert(0, np.full((nz, ny, nx), 0.3, dtype=np.float32))  # background
ind = []
for m, f in enumerate(fields):
    p = path(f"ind{m + 1}.nrrd")
    write_nrrd(p, f, "float")
    ind.append(p)
run("-I", *ind, "-o", path("ind.vtu"), "-o", path("ind.mesh"), "--quiet")
if os.path.exists(path("ind.vtu")):
    iv = meshio.read(path("ind.vtu"))
    expect("-I materials are 1..n in the order given", sorted(set(np.asarray(iv.cell_data["material"][0]).tolist())),
           [1, 2, 3])
    r = subprocess.run([cleave3, "--check", path("ind.mesh")], capture_output=True, text=True)
    expect("-I mesh passes --check", r.returncode, 0)

r = subprocess.run([cleave3, "--info", "-I", *ind], capture_output=True, text=True)
expect("--info -I exit code", r.returncode, 0)
expect("--info -I value range of the background field", "values: min 0.3, max 0.3" in r.stdout, True)
expect("--info -I argmax counts", bool(re.search(r"materials \(argmax.*\n  1: \d+ \(.*ind1.nrrd\)", r.stdout)), True)

checks.exit_on_failures()
print(f"meshio {meshio.__version__}: {len(inputs)} input formats give identical meshes; "
      f".mesh .meshb .vtu .vtm .msh (binary, raw/zlib/zlib-fast and ASCII) .node/.ele and {len(want_patch)} OFF surfaces "
      "read back consistently; -I OK")
