#!/usr/bin/env python3
"""Analytic label image for the peer benchmark (issue #6).

    make_spheres.py OUT.nrrd N

N^3 voxels of 1 mm (origin 0): 0 outside, 1 a ball of radius 0.42 N around
the centre, 2 and 3 two overlapping balls (radius 0.2 N) inside it, 3
overriding 2, so there are two-material interfaces and a triple-junction
curve. Written as NRRD (raw, uint8, x fastest).
"""
import sys

import numpy as np


def main():
    out, n = sys.argv[1], int(sys.argv[2])
    c = (np.arange(n) + 0.5) / n - 0.5  # voxel centres in [-0.5, 0.5]
    x, y, z = np.meshgrid(c, c, c, indexing="ij")
    lab = np.zeros((n, n, n), dtype=np.uint8)
    lab[x * x + y * y + z * z < 0.42 ** 2] = 1
    lab[(x + 0.1) ** 2 + y * y + z * z < 0.2 ** 2] = 2
    lab[(x - 0.12) ** 2 + (y - 0.05) ** 2 + z * z < 0.2 ** 2] = 3
    header = ("NRRD0004\ntype: uint8\ndimension: 3\nsizes: %d %d %d\nspace dimension: 3\n"
              "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\nencoding: raw\n\n" % (n, n, n))
    with open(out, "wb") as f:
        f.write(header.encode("ascii"))
        # x fastest: the array is [x, y, z]; Fortran order writes x first.
        f.write(lab.tobytes(order="F"))


if __name__ == "__main__":
    main()
