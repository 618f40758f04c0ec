#!/usr/bin/python3
# Plots the dihedral-angle histogram written by `cleave3 --histogram` (CSV:
# bin_start_degrees,bin_end_degrees,count; 180 bins of one degree) as a PNG.
# Called by `cleave3 --plot H.png`; usable on its own:
#   cleave3_plot_histogram.py HIST.csv OUT.png [TITLE]
# Exit codes: 0 done, 2 usage or unreadable CSV, 3 matplotlib missing.
import csv
import sys


def main():
    if len(sys.argv) not in (3, 4):
        print("usage: cleave3_plot_histogram.py HIST.csv OUT.png [TITLE]", file=sys.stderr)
        return 2
    src, dst = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) == 4 else "Dihedral angles"
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print(f"matplotlib is not installed for {sys.executable} (Debian: apt-get install python3-matplotlib)",
              file=sys.stderr)
        return 3
    starts, counts = [], []
    try:
        with open(src, newline="") as f:
            for row in csv.DictReader(f):
                starts.append(float(row["bin_start_degrees"]))
                counts.append(int(row["count"]))
    except (OSError, KeyError, ValueError) as e:
        print(f"cannot read the histogram {src}: {e}", file=sys.stderr)
        return 2
    if len(starts) != 180:
        print(f"{src}: expected 180 one-degree bins, found {len(starts)}", file=sys.stderr)
        return 2
    total = sum(counts)
    nonzero = [s for s, c in zip(starts, counts) if c > 0]
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    ax.bar(starts, counts, width=1.0, align="edge", color="#3a6ea5", edgecolor="none")
    ax.set_yscale("symlog", linthresh=1)
    ax.set_xlim(0, 180)
    ax.set_xticks(range(0, 181, 15))
    ax.set_xlabel("dihedral angle (degrees)")
    ax.set_ylabel("number of angles")
    extent = f"min {min(nonzero):.0f}-{min(nonzero) + 1:.0f}, max {max(nonzero):.0f}-{max(nonzero) + 1:.0f} deg" if nonzero else "empty"
    ax.set_title(f"{title}: {total // 6} tetrahedra, {extent}", fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    # The file name may be a temporary without a .png suffix: give the format.
    fig.savefig(dst, format="png")
    return 0


sys.exit(main())
