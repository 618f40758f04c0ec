#!/usr/bin/python3
# VTK itself (Debian's python3-vtk9) reads the .vtu and .vtm files that
# cleave3 writes, in every encoding: binary raw (the default), binary zlib
# (--vtu-compression zlib and zlib-fast) and ASCII (--ascii). vtkXMLUnstructuredGridReader
# and vtkXMLMultiBlockDataReader report no error or warning (VTK's output
# window, logged to a file); points, connectivity, cell types and the
# "material" array are identical across the encodings (the ASCII file has 17
# significant digits, so the doubles are the same); every tetrahedron has a
# positive volume for VTK (vtkMeshQuality), i.e. our orientation is VTK's;
# the multiblock has the blocks "tetrahedra" and "interfaces", the latter
# with as many triangles as the medit file and the cell arrays "materials"
# (2 components) and "interface".
#
# Usage: check_vtk.py CLEAVE3 INPUT WORK_DIR
# Exit 0: pass, 1: fail, 77: skipped (no vtk or numpy for this interpreter).
import os
import subprocess
import sys

try:
    import numpy as np
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError as e:
    print(f"SKIP: {e.name} is not installed for {sys.executable} (Debian: python3-vtk9)")
    sys.exit(77)

from check_support import Checks  # noqa: E402

cleave3, source, work = sys.argv[1:4]
checks = Checks(work)
expect, path = checks.expect, checks.path


runs = {"raw": [], "zlib": ["--vtu-compression", "zlib"], "zlib_fast": ["--vtu-compression", "zlib-fast"],
        "ascii": ["--ascii"]}
for name, flags in runs.items():
    r = subprocess.run([cleave3, source, "-o", path(name + ".vtu"), "-o", path(name + ".vtm"),
                        "-o", path(name + ".mesh"), "--cell-size", "2", "--quiet", *flags],
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(f"FAIL: cleave3 {' '.join(flags)}: {r.stderr}")
        sys.exit(1)

# VTK reports problems through its output window, not through the readers'
# error codes: log them to a file and require it to stay empty.
vtk_log = path("vtk_messages.log")
output_window = vtk.vtkFileOutputWindow()
output_window.SetFileName(vtk_log)
vtk.vtkOutputWindow.SetInstance(output_window)


def vtk_messages():
    if not os.path.exists(vtk_log):
        return ""
    text = open(vtk_log).read()
    open(vtk_log, "w").close()
    return text.strip()[:2000]


def read_vtu(p):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(p)
    r.Update()
    expect(f"{p}: VTK messages", vtk_messages(), "")
    return r.GetOutput()


def arrays(grid):
    cells = grid.GetCells()
    return {
        "points": vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64),
        "connectivity": vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64),
        "offsets": vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64),
        "types": vtk_to_numpy(grid.GetCellTypesArray()).astype(np.int64),
        "material": vtk_to_numpy(grid.GetCellData().GetArray("material")).astype(np.int64),
    }


def medit_triangle_count(p):
    with open(p) as f:
        lines = iter(f)
        for line in lines:
            if line.strip() == "Triangles":
                return int(next(lines))
    return -1


reference = arrays(read_vtu(path("ascii.vtu")))
expect("cell types", set(reference["types"].tolist()), {vtk.VTK_TETRA})
for name in runs:
    for file in (name + ".vtu", name + "_tetrahedra.vtu"):
        grid = read_vtu(path(file))
        got = arrays(grid)
        for key, want in reference.items():
            expect(f"{file}: {key} as in ascii.vtu", np.array_equal(got[key], want), True)
    q = vtk.vtkMeshQuality()
    q.SetInputData(read_vtu(path(name + ".vtu")))
    q.SetTetQualityMeasureToVolume()
    q.Update()
    volumes = vtk_to_numpy(q.GetOutput().GetCellData().GetArray("Quality"))
    expect(f"{name}.vtu: every tetrahedron has a positive VTK volume", bool((volumes > 0).all()), True)

    r = vtk.vtkXMLMultiBlockDataReader()
    r.SetFileName(path(name + ".vtm"))
    r.Update()
    expect(f"{name}.vtm: VTK messages", vtk_messages(), "")
    mb = r.GetOutput()
    expect(f"{name}.vtm blocks", mb.GetNumberOfBlocks(), 2)
    if mb.GetNumberOfBlocks() != 2:
        continue
    names = [mb.GetMetaData(i).Get(vtk.vtkCompositeDataSet.NAME()) for i in range(2)]
    expect(f"{name}.vtm block names", names, ["tetrahedra", "interfaces"])
    tets, tris = mb.GetBlock(0), mb.GetBlock(1)
    expect(f"{name}.vtm tetrahedra", tets.GetNumberOfCells(), len(reference["types"]))
    expect(f"{name}.vtm interface triangles", tris.GetNumberOfCells(), medit_triangle_count(path(name + ".mesh")))
    expect(f"{name}.vtm triangle types", set(vtk_to_numpy(tris.GetCellTypesArray()).tolist()), {vtk.VTK_TRIANGLE})
    pairs = tris.GetCellData().GetArray("materials")
    expect(f"{name}.vtm materials array", (pairs is not None) and pairs.GetNumberOfComponents(), 2)
    expect(f"{name}.vtm interface array", tris.GetCellData().GetArray("interface") is not None, True)
    vid = vtk_to_numpy(tris.GetPointData().GetArray("vertex"))
    expect(f"{name}.vtm interface points are mesh vertices",
           np.array_equal(vtk_to_numpy(tris.GetPoints().GetData()), reference["points"][vid]), True)

checks.exit_on_failures()
print(f"VTK {vtk.vtkVersion.GetVTKVersion()} read .vtu and .vtm (zlib, zlib-fast, raw, ascii): "
      f"{len(reference['types'])} tetrahedra, identical arrays, positive volumes")
