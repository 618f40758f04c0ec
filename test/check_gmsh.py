#!/usr/bin/python3
# Gmsh itself opens the .msh (4.1, binary by default and ASCII with
# --ascii) and .mesh (medit) files that cleave3 writes: `gmsh -check FILE`
# passes without errors, and `gmsh FILE -0 -o OUT.msh` re-exports a mesh with
# the same numbers of nodes, tetrahedra and triangles (counted in the file).
# The binary medit .meshb cannot be checked here: Gmsh's medit reader
# (GModel::readMESH) is text-only in every version; meshio reads .meshb in
# check_formats_meshio.py, and it must hold the same mesh as the .mesh
# Gmsh reads.
#
# Optional: skipped (exit 77) when gmsh is not installed. The Debian package
# `gmsh` pulls in OpenCASCADE (~40 MB download, ~150 MB installed), so
# scripts/install_dependencies.sh installs it only with --with-gmsh.
#
# Usage: check_gmsh.py CLEAVE3 INPUT WORK_DIR
import os
import re
import shutil
import subprocess
import sys

gmsh = shutil.which("gmsh")
if gmsh is None:
    print("SKIP: gmsh is not installed (optional; Debian package gmsh, "
          "or scripts/install_dependencies.sh --with-gmsh)")
    sys.exit(77)

from check_support import Checks  # noqa: E402

cleave3, source, work = sys.argv[1:4]
checks = Checks(work)
failures = checks.failures


def counts_msh41(path):
    """(nodes, tetrahedra, triangles) of an ASCII MSH 4.1 file, by its own headers."""
    nodes = tets = tris = 0
    with open(path) as f:
        lines = iter(f)
        for line in lines:
            if line.startswith("$Nodes"):
                nodes = int(next(lines).split()[1])
            elif line.startswith("$Elements"):
                blocks = int(next(lines).split()[0])
                for _ in range(blocks):
                    dim, tag, etype, n = (int(v) for v in next(lines).split())
                    if etype == 4:
                        tets += n
                    elif etype == 2:
                        tris += n
                    for _ in range(n):
                        next(lines)
    return nodes, tets, tris


base = os.path.join(work, "g")
r = subprocess.run([cleave3, source, "-o", base + ".msh", "-o", base + ".mesh", "--cell-size", "2", "--quiet"],
                   capture_output=True, text=True)
r2 = subprocess.run([cleave3, source, "-o", base + "_ascii.msh", "--ascii", "--cell-size", "2", "--quiet"],
                    capture_output=True, text=True)
if r.returncode != 0 or r2.returncode != 0:
    print("FAIL: cleave3:", r.stderr, r2.stderr)
    sys.exit(1)
if b"4.1 1 8" not in open(base + ".msh", "rb").read(64):
    failures.append(f"{base}.msh is not a binary MSH 4.1 file")
want = counts_msh41(base + "_ascii.msh")
for src in (base + ".msh", base + "_ascii.msh", base + ".mesh"):
    ext = os.path.basename(src)[1:]
    c = subprocess.run([gmsh, "-check", src], capture_output=True, text=True, timeout=120)
    log = c.stdout + c.stderr
    if c.returncode != 0 or re.search(r"^Error", log, re.M):
        failures.append(f"gmsh -check {src}: exit {c.returncode}\n{log[-2000:]}")
    m = re.search(r"(\d+) nodes", log)
    if not m or int(m.group(1)) != want[0]:
        failures.append(f"gmsh -check {src}: node count {m.group(1) if m else '?'} != {want[0]}")
    out = os.path.join(work, "reexport_" + ext.replace(".", "_") + ".msh")
    e = subprocess.run([gmsh, src, "-0", "-o", out, "-format", "msh41"], capture_output=True, text=True, timeout=120)
    log = e.stdout + e.stderr
    if e.returncode != 0 or re.search(r"^Error", log, re.M) or not os.path.exists(out):
        failures.append(f"gmsh {src} -0: exit {e.returncode}\n{log[-2000:]}")
        continue
    got = counts_msh41(out)
    if got != want:
        failures.append(f"gmsh re-export of {src}: (nodes, tets, triangles) = {got}, expected {want}")

checks.exit_on_failures()
print(f"gmsh ({gmsh}) opened {base}.msh (binary), {base}_ascii.msh and {base}.mesh: {want[0]} nodes, "
      f"{want[1]} tetrahedra, {want[2]} triangles (.meshb: not readable by gmsh, see the header)")
