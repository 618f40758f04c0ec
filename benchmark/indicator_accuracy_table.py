#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Markdown tables and target checks from indicator_accuracy CSV files.

    benchmark/indicator_accuracy_table.py RESULTS.csv [--min-voxels 1000] [--compact]

Per input and cell size, side by side for every indicator choice in the
file: the largest |volume error| and the smallest Dice among labels of at
least --min-voxels voxels (octant sampling), and the labels lost. Then the
issue 10 targets: at cell = voxel every such label within 2% of its voxel
volume and min Dice >= 0.96; at 2x cells no such label losing more than 25%.
Phantom inputs (phantom:NAME) are reported for label 1 and 2 regardless of size.
--compact: one column per choice, "volume error / min Dice" (lost labels in brackets).
"""
import csv
import sys
from collections import OrderedDict, defaultdict


def main():
    args = sys.argv[1:]
    min_voxels = 1000
    compact = "--compact" in args
    if compact:
        args.remove("--compact")
    if "--min-voxels" in args:
        i = args.index("--min-voxels")
        min_voxels = int(args[i + 1])
        del args[i : i + 2]
    if len(args) != 1:
        print(__doc__)
        return 2
    runs = OrderedDict()  # (input, cell) -> indicators -> rows
    choices = []
    with open(args[0]) as f:
        for row in csv.DictReader(f):
            key = (row["input"], float(row["cell_voxels"]))
            runs.setdefault(key, defaultdict(list))[row["indicators"]].append(row)
            if row["indicators"] not in choices:
                choices.append(row["indicators"])

    def summary(rows, phantom):
        worst_v, worst_d, lost = None, None, 0
        for r in rows:
            label, voxels = int(r["label"]), int(r["voxels"])
            err, dice, tets = float(r["volume_error"]), float(r["dice"]), int(r["tetrahedra"])
            if voxels > 0 and tets == 0 and float(r["mesh_volume"]) == 0:
                lost += 1
            big = label in (1, 2) if phantom else voxels >= min_voxels
            if not big or voxels == 0:
                continue
            if worst_v is None or abs(err) > abs(worst_v[0]):
                worst_v = (err, label)
            if worst_d is None or dice < worst_d[0]:
                worst_d = (dice, label)
        return worst_v, worst_d, lost

    if compact:
        print("| input | cell (voxels) | " + " | ".join(choices) + " |")
        print("|" + "---|" * (2 + len(choices)))
    else:
        print("| input | cell (voxels) | " + " | ".join(
            "%s: worst volume error (label) | %s: min Dice (label) | %s: lost" % (c, c, c) for c in choices
        ) + " |")
        print("|" + "---|" * (2 + 3 * len(choices)))
    verdicts = []
    for (inp, cell), by_choice in runs.items():
        phantom = inp.startswith("phantom:")
        cells = []
        for c in choices:
            if c not in by_choice:
                cells += ["-", "-", "-"]
                continue
            v, d, lost = summary(by_choice[c], phantom)
            if compact:
                cells.append(("%+.1f%% / %.3f" % (100 * v[0], d[0]) if v else "-") + (" [%d lost]" % lost if lost else ""))
            else:
                cells.append("%+.2f%% (%d)" % (100 * v[0], v[1]) if v else "-")
                cells.append("%.4f (%d)" % d if d else "-")
                cells.append(str(lost))
            if not phantom and v:
                if cell == 1:
                    ok = abs(v[0]) <= 0.02 and d[0] >= 0.96
                    verdicts.append((inp, c, cell, ok, "|dV| %.2f%%, min Dice %.4f" % (100 * abs(v[0]), d[0])))
                elif cell == 2:
                    ok = v[0] >= -0.25
                    verdicts.append((inp, c, cell, ok, "worst loss %.2f%%" % (-100 * min(v[0], 0))))
        print("| %s | %g | %s |" % (inp, cell, " | ".join(cells)))
    print()
    print("Targets (labels of >= %d voxels; cell = voxel: |dV| <= 2%% and min Dice >= 0.96; "
          "2x: loss <= 25%%):" % min_voxels)
    print()
    for c in choices:
        mine = [v for v in verdicts if v[1] == c]
        if not mine:
            continue
        met = sum(1 for v in mine if v[3])
        print("- %s: %d of %d met" % (c, met, len(mine))
              + "".join("; not met: %s at %gx (%s)" % (v[0], v[2], v[4]) for v in mine if not v[3]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
