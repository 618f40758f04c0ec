#!/usr/bin/env python3
"""Dihedral-angle histogram figures from benchmark_cleaving's output.

    plot_histograms.py --csv benchmark/results/cleaving.csv \
        --histograms benchmark/results/histograms --out doc/fig

Writes <out>/dihedral_<input>.png per input (counts per one-degree bin, log
scale, one curve per mode/cell size: uniform and graded; the paper's
worst-case bounds 2.76 / 175.43 degrees as reference lines) and
<out>/dihedral_all.png (all graded cases, each normalised to the fraction of
its angles, log scale).
Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PAPER_MIN, PAPER_MAX = 2.76, 175.43  # Bronson et al. 2014, worst case, section 5.1


def read_histogram(path):
    counts = np.zeros(180, dtype=np.int64)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            counts[int(row["bin_lo_degrees"])] = int(row["count"])
    return counts


def reference_lines(ax):
    for x in (PAPER_MIN, PAPER_MAX):
        ax.axvline(x, color="tab:red", linestyle="--", linewidth=1)
    ax.text(PAPER_MIN + 1, 0.97, "paper bound %.2f" % PAPER_MIN, color="tab:red", rotation=90,
            va="top", ha="left", transform=ax.get_xaxis_transform(), fontsize=8)
    ax.text(PAPER_MAX - 1, 0.97, "paper bound %.2f" % PAPER_MAX, color="tab:red", rotation=90,
            va="top", ha="right", transform=ax.get_xaxis_transform(), fontsize=8)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--csv", required=True)
    p.add_argument("--histograms", required=True)
    p.add_argument("--out", required=True)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)

    with open(a.csv, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "ok"]
    if not rows:
        sys.exit("plot_histograms.py: no successful case in " + a.csv)

    edges = np.arange(181)
    centres = edges[:-1] + 0.5
    combined = []
    by_input = {}
    for r in rows:
        rid = r.get("id") or r["input"]
        path = os.path.join(a.histograms, rid + ".csv")
        if not os.path.exists(path):
            print("plot_histograms.py: no histogram for", rid, file=sys.stderr)
            continue
        counts = read_histogram(path)
        lo, hi = float(r["dihedral_min"]), float(r["dihedral_max"])
        label = "%s x%s" % (r.get("mode", "uniform"), r["cell_size_over_voxel"])
        by_input.setdefault(r["input"], []).append((label, counts, lo, hi, int(r["output_tets"])))
        combined.append(("%s %s" % (r["input"], label), counts, lo, hi))

    styles = {"uniform": "tab:blue", "graded": "tab:orange"}
    for name, curves in sorted(by_input.items()):
        fig, ax = plt.subplots(figsize=(7, 3.8))
        for i, (label, counts, lo, hi, ntets) in enumerate(curves):
            colour = styles.get(label.split()[0], "tab:green")
            if label.startswith("uniform") and i > 0 and curves[i - 1][0].startswith("uniform"):
                colour = "tab:cyan"
            ax.step(centres, np.where(counts > 0, counts, np.nan), where="mid", color=colour, linewidth=1.1,
                    label="%s: %.2fM tets [%.2f, %.2f]" % (label, ntets / 1e6, lo, hi))
        ax.set_yscale("log")
        ax.set_xlim(0, 180)
        ax.set_xticks(range(0, 181, 15))
        reference_lines(ax)
        ax.set_xlabel("dihedral angle (degrees, 1-degree bins)")
        ax.set_ylabel("number of angles (6 per tet)")
        ax.set_title("%s: uniform and graded (legend: measured [min, max])" % name, fontsize=10)
        ax.legend(fontsize=7, loc="lower center")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "dihedral_%s.png" % name), dpi=110)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 5))
    cmap = plt.get_cmap("tab10")
    for i, (name, counts, lo, hi) in enumerate(c for c in combined if " graded " in c[0]):
        frac = counts / max(1, counts.sum())
        ax.step(centres, np.where(frac > 0, frac, np.nan), where="mid", color=cmap(i % 10), linewidth=1.1,
                label="%s [%.2f, %.2f]" % (name, lo, hi))
    ax.set_yscale("log")
    ax.set_xlim(0, 180)
    ax.set_xticks(range(0, 181, 15))
    reference_lines(ax)
    ax.set_xlabel("dihedral angle (degrees, 1-degree bins)")
    ax.set_ylabel("fraction of all dihedral angles")
    ax.set_title("Dihedral angles of the graded meshes, finest cell = voxel (legend: measured [min, max])",
                 fontsize=10)
    ax.legend(fontsize=7, loc="lower center", ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "dihedral_all.png"), dpi=110)
    plt.close(fig)
    print("plot_histograms.py: wrote %d figures to %s" % (len(by_input) + 1, a.out))


if __name__ == "__main__":
    main()
