#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Markdown tables and target checks from indicator_accuracy CSV files.

    benchmark/indicator_accuracy_table.py RESULTS.csv [--min-voxels 1000] [--compact] [--expect A,B,...]

Per input and cell size, side by side for every indicator choice in the
file: the largest |volume error| and the smallest Dice among labels of at
least --min-voxels voxels (octant sampling), and the labels lost. Then the
issue 10 targets: at cell = voxel every such label within 2% of its voxel
volume and min Dice >= 0.96; at 2x cells no such label losing more than 25%.
Phantom inputs (phantom:NAME) are reported for label 1 and 2 regardless of size.
--expect: the inputs every choice should have at cell = voxel (the missing ones are listed).
--compact: one column per choice, "volume error / min Dice" (lost labels in brackets).
When the file holds runs of several lattice modes (the CSV's grading column: graded, uniform,
graded-fsF for indicator_accuracy --feature-scale F), a "lattice" column tells them apart.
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
    expect = []
    if "--expect" in args:
        i = args.index("--expect")
        expect = [x for x in args[i + 1].split(",") if x]
        del args[i : i + 2]
    if len(args) != 1:
        print(__doc__)
        return 2
    runs = OrderedDict()  # (input, cell, mode) -> indicators -> rows
    choices = []
    with open(args[0]) as f:
        for row in csv.DictReader(f):
            key = (row["input"], float(row["cell_voxels"]), row["grading"])
            runs.setdefault(key, defaultdict(list))[row["indicators"]].append(row)
            if row["indicators"] not in choices:
                choices.append(row["indicators"])

    def summary(rows, phantom):
        worst_v, worst_d, worst_loss, lost = None, None, None, 0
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
            if worst_loss is None or err < worst_loss[0]:
                worst_loss = (err, label)
        return worst_v, worst_d, worst_loss, lost

    modes = len({k[2] for k in runs}) > 1
    lattice = "lattice | " if modes else ""
    if compact:
        print("| input | %scell (voxels) | " % lattice + " | ".join(choices) + " |")
        print("|" + "---|" * (2 + modes + len(choices)))
    else:
        print("| input | %scell (voxels) | " % lattice + " | ".join(
            "%s: worst volume error (label) | %s: min Dice (label) | %s: lost" % (c, c, c) for c in choices
        ) + " |")
        print("|" + "---|" * (2 + modes + 3 * len(choices)))
    verdicts = []
    for (inp, cell, mode), by_choice in runs.items():
        phantom = inp.startswith("phantom:")
        cells = []
        for c in choices:
            if c not in by_choice:
                cells += ["-"] if compact else ["-", "-", "-"]
                continue
            v, d, loss, lost = summary(by_choice[c], phantom)
            name = inp + (" (%s)" % mode if modes else "")
            if compact:
                cells.append(("%+.1f%% / %.3f" % (100 * v[0], d[0]) if v else "-") + (" [%d lost]" % lost if lost else ""))
            else:
                cells.append("%+.2f%% (%d)" % (100 * v[0], v[1]) if v else "-")
                cells.append("%.4f (%d)" % d if d else "-")
                cells.append(str(lost))
            if not phantom and v:
                if cell == 1:
                    ok = abs(v[0]) <= 0.02 and d[0] >= 0.96
                    verdicts.append((name, c, cell, ok, "|dV| %.2f%% (label %d), min Dice %.4f (label %d)" % (
                        100 * abs(v[0]), v[1], d[0], d[1])))
                elif cell == 2:
                    ok = loss[0] >= -0.25
                    verdicts.append((name, c, cell, ok, "largest loss %.2f%% (label %d)" % (-100 * min(loss[0], 0),
                                                                                          loss[1])))
        print("| %s | %s%g | %s |" % (inp, mode + " | " if modes else "", cell, " | ".join(cells)))
    if not verdicts:
        return 0
    print()
    print("Targets (labels of >= %d voxels; cell = voxel: |dV| <= 2%% and min Dice >= 0.96; "
          "2x: loss <= 25%%):" % min_voxels)
    print()
    for c in choices:
        mine = [v for v in verdicts if v[1] == c]
        if not mine:
            continue
        met = sum(1 for v in mine if v[3])
        measured = {k[0] for k, by in runs.items() if c in by and k[1] == 1}
        missing = [e for e in expect if e not in measured]
        print("- %s: %d of %d met" % (c, met, len(mine))
              + "".join("; not met: %s at %gx (%s)" % (v[0], v[2], v[4]) for v in mine if not v[3])
              + ("; **not measured** at cell = voxel: %s (so not established on every volume)" % ", ".join(missing)
                 if missing else ""))
    print()
    print("Largest volume loss at 2x cells (labels of >= %d voxels):" % min_voxels)
    print()
    for c in choices:
        mine = [v for v in verdicts if v[1] == c and v[2] == 2]
        if mine:
            print("- %s: " % c + "; ".join("%s %s" % (v[0], v[4].replace("largest loss ", "")) for v in mine))
    return 0


if __name__ == "__main__":
    sys.exit(main())
