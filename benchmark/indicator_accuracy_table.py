#!/usr/bin/python3
# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Markdown tables and target checks from indicator_accuracy CSV files.

    benchmark/indicator_accuracy_table.py RESULTS.csv [--min-voxels 1000] [--compact] [--expect A,B,...]
                                          [--runs RESULTS.txt]

Per input and cell size, side by side for every indicator choice in the
file: the largest |volume error| and the smallest Dice among labels of at
least --min-voxels voxels (octant sampling), and the labels lost. Then the
issue 10 targets: at cell = voxel every such label within 2% of its voxel
volume and min Dice >= 0.96; at 2x cells no such label losing more than 25%.
Phantom inputs (phantom:NAME) are reported for label 1 and 2 regardless of size.
--expect: the inputs every choice should have at cell = voxel (the missing ones are listed).
--compact: one column per choice, "volume error / min Dice" (lost labels in brackets).
When the file holds runs of several lattice modes (the CSV's grading column: graded, uniform,
graded-fsF for indicator_accuracy --feature-scale F), a "lattice" column tells them apart; where an
input is meshed with several lattices at one cell, only the table is printed (no targets).
--runs: the run log of benchmark/indicator_accuracy_shared.sh (indicator_accuracy's summary lines,
each after a "# DATE UTC, ...: indicator_accuracy --indicators X --cells C ... V.nrrd" line and followed
by "# peak RSS" or "# exit"): a table of labelling time (Cleaving_statistics::seconds_labels, one run
per case, median where a case ran more than once) and peak memory per indicator choice for the runs in
the CSV, the cost target of issue 10 (labelling within 1.5x of bspline2's time), and the runs that failed
(not measured, with the reason).
"""
import csv
import re
import statistics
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
    runs_log = None
    if "--runs" in args:
        i = args.index("--runs")
        runs_log = args[i + 1]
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

    choices.sort(key=lambda c: c != "faithful")  # the default first, the others in the file's order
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
    measured = []  # (input, choice, cell, worst volume error, min Dice, largest loss) of the non-phantom runs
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
                measured.append((inp, c, cell, v, d, loss))
                if cell == 1:
                    ok = abs(v[0]) <= 0.02 and d[0] >= 0.96
                    verdicts.append((name, c, cell, ok, "|dV| %.2f%% (label %d), min Dice %.4f (label %d)" % (
                        100 * abs(v[0]), v[1], d[0], d[1])))
                elif cell == 2:
                    ok = loss[0] >= -0.25
                    verdicts.append((name, c, cell, ok, "largest loss %.2f%% (label %d)" % (-100 * min(loss[0], 0),
                                                                                          loss[1])))
        print("| %s | %s%g | %s |" % (inp, mode + " | " if modes else "", cell, " | ".join(cells)))
    print_sheets(runs, choices)
    if len({(k[0], k[1]) for k in runs}) < len(runs):
        return 0  # an input meshed with several lattices: a comparison of lattices, no targets per volume
    if measured:
        print_targets(measured, choices, expect, min_voxels)
    if verdicts:
        print_verdicts(verdicts, choices, runs, expect, min_voxels)
    if runs_log:
        print_runs(runs_log, runs, choices)
    return 0


SHEETS = ("phantom:axis_sheet", "phantom:oblique_sheet")


def print_sheets(runs, choices):
    """Issue 10's sheet target on the one-voxel sheet phantoms: at cell = voxel the sheet (label 1)
    keeps its voxel volume within 10%, per lattice mode and indicator choice (perforation is checked
    by test FaithfulIndicators.SheetsAreNotPerforated, not here)."""
    keys = [k for k in runs if k[0] in SHEETS and k[1] == 1]
    if not keys:
        return
    print()
    print("One-voxel sheets (%s, label 1) at cell = voxel, volume within 10%% (issue #10):" % ", ".join(
        "`%s`" % s for s in SHEETS))
    print()
    for mode in OrderedDict.fromkeys(k[2] for k in keys):
        parts = []
        for c in choices:
            errs = []
            for k in keys:
                if k[2] != mode or c not in runs[k]:
                    continue
                for r in runs[k][c]:
                    if int(r["label"]) == 1:
                        errs.append((float(r["volume_error"]), k[0]))
            if not errs:
                continue
            worst = max(errs, key=lambda e: abs(e[0]))
            parts.append("%s %s (worst %+.2f%%, %s)" % (c, "met" if abs(worst[0]) <= 0.10 else "**not met**",
                                                         100 * worst[0], worst[1][len("phantom:"):]))
        print("- %s: %s" % (mode, "; ".join(parts)))


def print_targets(measured, choices, expect, min_voxels):
    """Issue 10's accuracy targets, one line each per indicator choice, over every volume measured."""
    print()
    print("Issue #10 targets over the volumes measured (labels of >= %d voxels):" % min_voxels)
    print()
    for c in choices:
        mine = [m for m in measured if m[1] == c]
        one = [m for m in mine if m[2] == 1]
        two = [m for m in mine if m[2] == 2]
        if not mine:
            continue
        inputs = list(OrderedDict.fromkeys([m[0] for m in mine] + expect))
        parts = []
        if one:
            wv = max(one, key=lambda m: abs(m[3][0]))
            bad = [m for m in one if abs(m[3][0]) > 0.02]
            parts.append("volumes at cell = voxel within 2%%: %s, largest |dV| %.2f%% (%s, label %d) over %d volumes%s" % (
                "**not met**" if bad else "met", 100 * abs(wv[3][0]), wv[0], wv[3][1], len(one),
                " (over 2%%: %s)" % ", ".join("%s %.2f%%" % (m[0], 100 * abs(m[3][0])) for m in bad) if bad else ""))
            wd = min(one, key=lambda m: m[4][0])
            bad = [m for m in one if m[4][0] < 0.96]
            parts.append("min Dice at cell = voxel >= 0.96: %s, %.4f (%s, label %d)%s" % (
                "**not met**" if bad else "met", wd[4][0], wd[0], wd[4][1],
                " (below: %s)" % ", ".join("%s %.4f" % (m[0], m[4][0]) for m in bad) if bad else ""))
        if two:
            wl = min(two, key=lambda m: m[5][0])
            bad = [m for m in two if m[5][0] < -0.25]
            parts.append("2x cells, no loss over 25%%: %s, largest loss %.2f%% (%s, label %d) over %d volumes%s" % (
                "**not met**" if bad else "met", -100 * min(wl[5][0], 0), wl[0], wl[5][1], len(two),
                " (over 25%%: %s)" % ", ".join("%s %.2f%%" % (m[0], -100 * m[5][0]) for m in bad) if bad else ""))
        miss1 = [i for i in inputs if i not in {m[0] for m in one}]
        miss2 = [i for i in inputs if i not in {m[0] for m in two}]
        other = [m for m in mine if m[2] not in (1, 2)]
        if miss1:
            parts.append("**not measured** at cell = voxel: %s" % ", ".join(
                i + "".join(" (at %gx: %+.2f%%, min Dice %.4f)" % (m[2], 100 * m[3][0], m[4][0]) for m in other
                            if m[0] == i) for i in miss1))
        if miss2:
            parts.append("**not measured** at 2x: %s" % ", ".join(miss2))
        print("- %s: " % c + "; ".join(parts))


def print_verdicts(verdicts, choices, runs, expect, min_voxels):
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


HEADER = re.compile(r"^# .*indicator_accuracy\S* --indicators (\S+) --cells (\S+) (?:--feature-scale (\S+) |(--uniform) )?.*?"
                    r"(\S+?)(?:\.nii\.gz|\.nrrd|\.nii) \((ulimit -v \d+)")
PEAK = re.compile(r"^# peak RSS (\d+) KB, wall (\S+) s")
EXIT = re.compile(r"^# exit (\d+) \((.*)\)$")


def read_runs(path):
    """The runs of an indicator_accuracy_shared.sh log: dicts with input, indicators, cell, mode,
    label_s, total_s, peak_kb (None when not logged) and, for a failed run, exit and reason."""
    out, pending, last = [], None, None  # pending: a logged command without its result yet
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            m = HEADER.match(line)
            if m:
                fs = m.group(3)
                pending = {"input": m.group(5), "indicators": m.group(1), "cell": float(m.group(2)),
                           "mode": "graded-fs" + fs if fs else "uniform" if m.group(4) else "graded",
                           "cap": m.group(6), "peak_kb": None}
                last = None
                continue
            m = PEAK.match(line)
            if m:
                if pending is not None:
                    pending["peak_kb"] = int(m.group(1))
                elif last is not None:
                    last["peak_kb"] = int(m.group(1))
                continue
            m = EXIT.match(line)
            if m and pending is not None:
                pending.update({"exit": int(m.group(1)), "reason": m.group(2).strip()})
                out.append(pending)
                pending = None
                continue
            t = line.split()
            if len(t) < 12 or t[0] in ("input", "#"):
                continue
            try:
                run = {"input": t[0], "indicators": t[1], "cell": float(t[2]), "mode": t[3],
                       "label_s": float(t[-2]), "total_s": float(t[-1]), "peak_kb": None}
            except ValueError:
                continue
            if pending is not None and (pending["input"], pending["indicators"], pending["cell"]) == (
                    run["input"], run["indicators"], run["cell"]):
                pending.update(run)
                run = pending  # its peak follows
            pending, last = None, run
            out.append(run)
    return out


def print_runs(path, runs, choices):
    log = read_runs(path)
    done = [r for r in log if "exit" not in r and "label_s" in r and (r["input"], r["cell"], r["mode"]) in runs]
    old, new = "bspline2", "faithful"
    print()
    print("Labelling time (`Cleaving_statistics::seconds_labels`, s; median where a case ran more than once) "
          "and peak RSS (GB) per run, from `%s`:" % path)
    print()
    print("| input | cell (voxels) | " + " | ".join("%s: labelling s / total s / peak GB" % c for c in choices)
          + (" | labelling %s / %s |" % (new, old) if old in choices and new in choices else " |"))
    print("|" + "---|" * (2 + len(choices) + (old in choices and new in choices)))
    ratios = []
    for key in runs:
        inp, cell, mode = key
        med = {}
        cols = []
        for c in choices:
            mine = [r for r in done if (r["input"], r["cell"], r["mode"], r["indicators"]) == (inp, cell, mode, c)]
            if not mine:
                cols.append("-")
                continue
            lab = statistics.median(r["label_s"] for r in mine)
            tot = statistics.median(r["total_s"] for r in mine)
            peaks = [r["peak_kb"] for r in mine if r["peak_kb"]]
            med[c] = lab
            cols.append("%.3f / %.1f / %s%s" % (lab, tot, "%.2f" % (max(peaks) / 1e6) if peaks else "-",
                                                " (n=%d)" % len(mine) if len(mine) > 1 else ""))
        ratio = ""
        if old in med and new in med and med[old] > 0:
            ratios.append((med[new] / med[old], inp, cell, mode))
            ratio = " | %.2fx" % (med[new] / med[old])
        elif old in choices and new in choices:
            ratio = " | -"
        print("| %s | %g | %s%s |" % (inp + (" (%s)" % mode if len({k[2] for k in runs}) > 1 else ""), cell,
                                      " | ".join(cols), ratio))
    if ratios:
        over = [r for r in ratios if r[0] > 1.5]
        worst = max(ratios)
        print()
        print("Cost target (labelling with %s within 1.5x of %s, per case): %s; %d of %d within, largest ratio "
              "%.2fx (%s at %gx)%s." % (new, old, "met" if not over else "**not met**", len(ratios) - len(over),
                                        len(ratios), worst[0], worst[1], worst[2],
                                        "".join("; over: %s at %gx %.2fx" % (r[1], r[2], r[0]) for r in over)))
    failed = [r for r in log if "exit" in r]
    measured = {(r["input"], r["indicators"], r["cell"]) for r in done}
    if failed:
        print()
        print("Runs that failed (not measured at that cell; the table shows the next cell that fitted, if any):")
        print()
        for r in failed:
            later = " (measured later)" if (r["input"], r["indicators"], r["cell"]) in measured else ""
            peak = ", peak RSS %.2f GB" % (r["peak_kb"] / 1e6) if r["peak_kb"] else ""
            print("- %s %s at %gx: exit %d under %s KB%s (%s)%s" % (r["input"], r["indicators"], r["cell"],
                                                                   r["exit"], r["cap"], peak, r["reason"], later))


if __name__ == "__main__":
    sys.exit(main())
