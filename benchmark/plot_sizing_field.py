#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Figure of doc/sizing_field.md: one slice of a label volume and of its local feature size.

    plot_sizing_field.py SIZING_FIELD_SLICE VOLUME AXIS INDEX OUT.png

SIZING_FIELD_SLICE is the benchmark program of the same name (build with
-DLC3_BUILD_BENCHMARKS=ON); it writes the slice, this script draws it.
"""
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    tool, volume, axis, index, out = sys.argv[1:]
    with tempfile.TemporaryDirectory() as tmp:
        prefix = os.path.join(tmp, "slice")
        w, h, su, sv = subprocess.check_output([tool, volume, axis, index, prefix], text=True).split()
        w, h, su, sv = int(w), int(h), float(su), float(sv)
        labels = np.fromfile(prefix + ".labels", dtype=np.uint16).reshape(h, w)
        lfs = np.fromfile(prefix + ".lfs", dtype=np.float32).reshape(h, w)
    interface = np.zeros_like(labels, dtype=bool)
    interface[:, 1:] |= labels[:, 1:] != labels[:, :-1]
    interface[1:, :] |= labels[1:, :] != labels[:-1, :]
    extent = [0, w * su, 0, h * sv]
    fig, ax = plt.subplots(1, 2, figsize=(11, 5.2))
    ax[0].imshow(labels, origin="lower", extent=extent, cmap="tab20", interpolation="nearest")
    ax[0].set_title("%s, slice %s = %s: labels" % (os.path.basename(volume).split(".")[0], "xyz"[int(axis)], index))
    shown = np.where(np.isfinite(lfs), lfs, np.nan)
    # Log scale up to 4x the largest value on an interface: the far field
    # (background away from everything) would hide the interfaces' range.
    cap = 4 * np.nanmax(np.where(interface, shown, np.nan))
    norm = matplotlib.colors.LogNorm(vmin=max(0.5 * min(su, sv), np.nanmin(shown)), vmax=cap)
    im = ax[1].imshow(np.minimum(shown, cap), origin="lower", extent=extent, cmap="viridis", norm=norm,
                      interpolation="nearest")
    ax[1].contour(interface, levels=[0.5], colors="white", linewidths=0.3, origin="lower", extent=extent)
    ax[1].set_title("local feature size (mm, log scale), interfaces in white")
    on = shown[interface & np.isfinite(shown)]
    print("lfs at interface voxels of the slice: median %.2f mm, 10%% %.2f, 90%% %.2f, min %.2f, max %.2f"
          % (np.median(on), np.percentile(on, 10), np.percentile(on, 90), on.min(), on.max()))
    fig.colorbar(im, ax=ax[1], fraction=0.046)
    for a in ax:
        a.set_xlabel("mm")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main()
