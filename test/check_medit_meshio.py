#!/usr/bin/python3
# Checks that Debian's meshio reads the medit files we write (comments
# included) with the right element counts and references.
# Usage: check_medit_meshio.py WRITE_REFERENCE_MESH_EXE OUTPUT.mesh
# Exit 0: pass, 1: fail, 77: skipped (no meshio for this interpreter).
import subprocess
import sys

try:
    import meshio
except ImportError:
    print("SKIP: meshio is not installed for", sys.executable)
    sys.exit(77)

exe, path = sys.argv[1], sys.argv[2]
n = 4
subprocess.run([exe, path, str(n)], check=True, stdout=subprocess.DEVNULL)
mesh = meshio.read(path, file_format="medit")

from check_support import Checks  # noqa: E402

checks = Checks()
expect = checks.expect


expect("points", len(mesh.points), (n + 1) ** 3)
cells = {c.type: c.data for c in mesh.cells}
expect("cell types", sorted(cells), ["tetra", "triangle"])
expect("tetrahedra", len(cells.get("tetra", [])), 6 * n**3)
expect("triangles", len(cells.get("triangle", [])), 12 * n**2 + 2 * n**2)
refs = {c.type: r for c, r in zip(mesh.cells, mesh.cell_data["medit:ref"])}
expect("tetrahedron refs", sorted(set(int(x) for x in refs["tetra"])), [1, 2])
# Patches: {-1,1} = 1, {-1,2} = 2, {1,2} = 3.
tri_refs = [int(x) for x in refs["triangle"]]
expect("boundary triangles of material 1", tri_refs.count(1), 6 * n**2)
expect("boundary triangles of material 2", tri_refs.count(2), 6 * n**2)
expect("interface triangles", tri_refs.count(3), 2 * n**2)
expect("max vertex index", int(cells["tetra"].max()), (n + 1) ** 3 - 1)
expect("min vertex index", int(cells["tetra"].min()), 0)

checks.exit_on_failures()
print(f"meshio {meshio.__version__} read {path}: OK")
