#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Thin-layer label volume for the accuracy-against-size benchmark (issue #9).

    make_thin_layers.py OUT.nrrd [N]      (default N = 160: N^3 voxels of 1 mm, origin 0)

A head-like phantom whose hard part is thin layers, generated analytically:
  0 background; 1 "scalp", a lumpy shell 6 voxels thick; 2 "skull", 2.5 voxels;
  3 "CSF", 1.2 voxels (a one-voxel layer in most places); 4 "brain" inside;
  5 an oblique plate 1.5 voxels thick through the brain (normal (1,2,3)/|.|);
  6 a tube of radius 2 voxels along an oblique axis inside the brain.
The shells share one lumpy radius function r(direction) = R (1 + 0.06 sin 3 theta cos 2 phi), so the layers
keep their thickness while curving. Labels 2, 3, 5 and 6 all have more than 1000 voxels at N >= 128.
Written as NRRD (raw, uint8, x fastest).
"""
import os
import sys

import numpy as np


def main():
    out = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 160
    c = np.arange(n, dtype=np.float64) - (n - 1) / 2.0  # voxel centres, mm, relative to the centre
    x, y, z = np.meshgrid(c, c, c, indexing="ij")
    r = np.sqrt(x * x + y * y + z * z) + 1e-12
    theta = np.arccos(np.clip(z / r, -1, 1))
    phi = np.arctan2(y, x)
    lump = 1.0 + 0.06 * np.sin(3 * theta) * np.cos(2 * phi)
    rho = r / lump  # distance in the undeformed frame: the layers are shells of rho
    outer = 0.45 * n
    lab = np.zeros((n, n, n), dtype=np.uint8)
    lab[rho < outer] = 1
    lab[rho < outer - 6.0] = 2
    lab[rho < outer - 8.5] = 3
    lab[rho < outer - 9.7] = 4
    brain = lab == 4
    normal = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
    d_plane = np.abs(x * normal[0] + y * normal[1] + z * normal[2] - 0.1 * n)
    lab[brain & (d_plane < 0.75)] = 5
    axis = np.array([3.0, -1.0, 1.0]) / np.sqrt(11.0)
    p = np.stack([x + 0.15 * n, y - 0.05 * n, z + 0.1 * n], axis=-1)
    along = p @ axis
    radial = np.sqrt(np.maximum((p * p).sum(-1) - along * along, 0))
    lab[brain & (radial < 2.0)] = 6
    header = ("NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\nspace dimension: 3\n"
              "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\nencoding: raw\n\n" % (n, n, n))
    with open(out + ".tmp", "wb") as f:
        f.write(header.encode("ascii"))
        f.write(lab.tobytes(order="F"))  # the array is [x, y, z]: Fortran order writes x fastest
    os.replace(out + ".tmp", out)
    counts = np.bincount(lab.ravel(), minlength=7)
    print("thin_layers %d^3: " % n + ", ".join("%d:%d" % (i, k) for i, k in enumerate(counts)), file=sys.stderr)


if __name__ == "__main__":
    main()
