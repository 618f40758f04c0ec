#!/usr/bin/python3
"""Regenerates doc/doxygen/fig/overview.png, the figure of the reference manual's overview page.

    /usr/bin/python3 doc/doxygen/make_overview_figure.py build/bin/cleave3

Meshes test/data/cleaver_mickey.nrrd with cleave3's defaults (graded, cell = voxel), writes the
interface surfaces (cleave3 --surfaces) and draws those between two materials (not the box
faces, not the background label 0), one colour per material pair, cut open at the mid-plane
y < centre so the inner interfaces show.
"""
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def read_off(path):
    with open(path) as f:
        words = f.read().split()
    assert words[0] == "OFF", path
    nv, nf = int(words[1]), int(words[2])
    at = 4
    points = []
    for _ in range(nv):
        points.append(tuple(float(w) for w in words[at:at + 3]))
        at += 3
    faces = []
    for _ in range(nf):
        n = int(words[at])
        faces.append([points[int(w)] for w in words[at + 1:at + 1 + n]])
        at += 1 + n
    return faces


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: make_overview_figure.py CLEAVE3")
    cleave3 = sys.argv[1]
    volume = os.path.join(ROOT, "test", "data", "cleaver_mickey.nrrd")
    with tempfile.TemporaryDirectory() as work:
        subprocess.run([cleave3, volume, "-o", os.path.join(work, "m.mesh"), "--surfaces",
                        os.path.join(work, "s"), "--quiet"], check=True)
        surfaces = []
        for name in sorted(os.listdir(os.path.join(work, "s"))):
            parts = name[len("surface_"):-len(".off")].split("_")
            if "outside" in parts or "0" in parts:
                continue
            surfaces.append((name, read_off(os.path.join(work, "s", name))))
    ys = [p[1] for _, faces in surfaces for f in faces for p in f]
    cut = (min(ys) + max(ys)) / 2
    fig = plt.figure(figsize=(6, 6), dpi=100)
    ax = fig.add_subplot(projection="3d")
    colours = plt.get_cmap("tab10")
    for k, (name, faces) in enumerate(surfaces):
        kept = [f for f in faces if max(p[1] for p in f) >= cut]
        ax.add_collection3d(Poly3DCollection(kept, facecolor=colours(k % 10), edgecolor=(0, 0, 0, 0.25),
                                             linewidth=0.1, alpha=1.0))
    xs = [p[0] for _, faces in surfaces for f in faces for p in f]
    zs = [p[2] for _, faces in surfaces for f in faces for p in f]
    ax.set_xlim(min(xs), max(xs))
    ax.set_ylim(min(ys), max(ys))
    ax.set_zlim(min(zs), max(zs))
    ax.set_box_aspect((max(xs) - min(xs), max(ys) - min(ys), max(zs) - min(zs)))
    ax.view_init(elev=20, azim=-60)
    ax.set_axis_off()
    out = os.path.join(HERE, "fig", "overview.png")
    fig.savefig(out, bbox_inches="tight")
    print("wrote", out, "from", len(surfaces), "interface surfaces")


if __name__ == "__main__":
    main()
