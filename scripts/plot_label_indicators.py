#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Figure of doc/label_images.md and doc/user_manual.md: what each
--label-indicators choice does to thin structures.

Writes a small phantom (an axis-aligned and an oblique one-voxel sheet, a
2x2-voxel tube, a one-voxel speck and a 3x3x3 cube, labels 1..5 in label 0),
meshes it with cleave3 for every choice at cell = voxel and at 2x, slices the
tetrahedra with the plane z = 4.1 (through the speck and the cube) and draws
the slice, coloured by material, over the voxel boundaries of the same slice.
Per-material volume errors against the voxel counts are printed and written
into the panel titles.

    scripts/plot_label_indicators.py BUILD/bin/cleave3 OUT.png

Needs numpy, matplotlib and meshio (Debian: python3-numpy python3-matplotlib
python3-meshio).
"""
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import meshio  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

DIMS = (40, 26, 9)
SLICE_Z = 4.1
CHOICES = ["faithful", "bspline1", "bspline2"]
CELLS = [1, 2]
COLOURS = ["#f2f2f2", "#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e"]
NAMES = {1: "axis sheet", 2: "oblique sheet", 3: "tube", 4: "speck", 5: "cube"}


def phantom():
    nx, ny, nz = DIMS
    lab = np.zeros((nx, ny, nz), dtype=np.uint8)  # [x, y, z]
    lab[5, :, :] = 1  # one-voxel sheet perpendicular to x
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    s = 5 * i - 2 * j - 60  # standard digital line: 4-connected, one voxel thick (two where it steps)
    lab[(s >= 0) & (s < 7)] = 2  # oblique sheet, extruded along z
    lab[27:29, 6:8, :] = 3  # 2x2 tube along z
    lab[27, 18, 4] = 4  # speck
    lab[32:35, 17:20, 3:6] = 5  # 3x3x3 cube
    return lab


def write_nrrd(path, lab):
    nx, ny, nz = lab.shape
    header = (
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\nspacings: 1 1 1\n"
        "encoding: raw\nspace origin: (0,0,0)\n\n" % (nx, ny, nz)
    )
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(np.ascontiguousarray(lab.transpose(2, 1, 0)).tobytes())  # x fastest


def tet_volumes(points, tets):
    a, b, c, d = (points[tets[:, k]] for k in range(4))
    return np.abs(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)) / 6.0


def slice_polygons(points, tets, refs, z0):
    z = points[:, 2][tets]
    crossing = (z.min(axis=1) < z0) & (z.max(axis=1) > z0)
    polys, mats = [], []
    edges = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    for t, m in zip(tets[crossing], refs[crossing]):
        p = points[t]
        pts = []
        for a, b in edges:
            za, zb = p[a, 2] - z0, p[b, 2] - z0
            if za * zb < 0:
                s = za / (za - zb)
                pts.append(p[a, :2] + s * (p[b, :2] - p[a, :2]))
        if len(pts) < 3:
            continue
        pts = np.array(pts)
        c = pts.mean(axis=0)
        pts = pts[np.argsort(np.arctan2(pts[:, 1] - c[1], pts[:, 0] - c[0]))]
        polys.append(pts)
        mats.append(m)
    return polys, mats


def voxel_boundaries(lab2d):
    """Segments between voxels of different labels in a z-slice (voxel i spans [i-1/2, i+1/2])."""
    segs = []
    nx, ny = lab2d.shape
    for i in range(nx - 1):
        for j in range(ny):
            if lab2d[i, j] != lab2d[i + 1, j]:
                segs.append([(i + 0.5, j - 0.5), (i + 0.5, j + 0.5)])
    for i in range(nx):
        for j in range(ny - 1):
            if lab2d[i, j] != lab2d[i, j + 1]:
                segs.append([(i - 0.5, j + 0.5), (i + 0.5, j + 0.5)])
    return segs


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    cleave3, out = sys.argv[1], sys.argv[2]
    lab = phantom()
    counts = {m: int((lab == m).sum()) for m in NAMES}
    kz = int(round(SLICE_Z))
    segs = voxel_boundaries(lab[:, :, kz])
    fig, axes = plt.subplots(len(CELLS), len(CHOICES), figsize=(5.2 * len(CHOICES), 3.9 * len(CELLS)))
    with tempfile.TemporaryDirectory() as tmp:
        nrrd = os.path.join(tmp, "thin.nrrd")
        write_nrrd(nrrd, lab)
        for r, cell in enumerate(CELLS):
            for c, choice in enumerate(CHOICES):
                mesh_path = os.path.join(tmp, "%s_%d.mesh" % (choice, cell))
                subprocess.run(
                    [cleave3, nrrd, "-o", mesh_path, "--cell-size", str(cell), "--label-indicators", choice, "-q"],
                    check=True,
                )
                m = meshio.read(mesh_path)
                tets = m.cells_dict["tetra"]
                refs = np.asarray(m.cell_data_dict["medit:ref"]["tetra"])
                vols = tet_volumes(m.points, tets)
                errors = {k: 100.0 * (vols[refs == k].sum() - counts[k]) / counts[k] for k in NAMES}
                print("cell %d %-9s " % (cell, choice)
                      + "  ".join("%s %+.1f%%" % (NAMES[k], errors[k]) for k in NAMES))
                polys, mats = slice_polygons(m.points, tets, refs, SLICE_Z)
                ax = axes[r][c]
                ax.add_collection(PolyCollection(polys, facecolors=[COLOURS[k] for k in mats], edgecolors="none"))
                for s in segs:
                    ax.plot([s[0][0], s[1][0]], [s[0][1], s[1][1]], color="black", lw=0.6)
                ax.set_xlim(-0.5, DIMS[0] - 0.5)
                ax.set_ylim(-0.5, DIMS[1] - 0.5)
                ax.set_aspect("equal")
                ax.set_xticks([])
                ax.set_yticks([])
                ax.set_title(
                    "%s, cell = %s\nvolume: sheets %+.0f%% / %+.0f%%, tube %+.0f%%, speck %+.0f%%, cube %+.0f%%"
                    % (choice, "voxel" if cell == 1 else "%d voxels" % cell, errors[1], errors[2], errors[3],
                       errors[4], errors[5]),
                    fontsize=9,
                )
    fig.suptitle("Slice z = %.1f of the mesh (colours) over the voxel boundaries (black)" % SLICE_Z, fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
