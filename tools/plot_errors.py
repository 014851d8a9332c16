#!/usr/bin/env python3
"""Plots trajectory error over time from the error CSVs of `bazel run //tools:evaluate`.

One row per axis: position error (left, m, in the ground-truth frame) and orientation error
(right, deg, in the body frame), one line per run, with the +-3 sigma bounds dashed when the
estimate carried covariances. With --anees, a last row shows the average NEES over the runs
against its chi-square bounds.

usage: plot_errors.py --out errors.png [--anees anees.csv] errors_0.csv [errors_1.csv ...]
"""

import argparse
import csv
import math
import os
import sys
import tempfile

# Headless: write files only, never open a window. Matplotlib wants a writable config folder.
os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="visim_mpl_"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_columns(path):
    """The CSV as a dict of column name -> list of floats (NaN for an empty cell)."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        columns = {name: [] for name in reader.fieldnames or []}
        for row in reader:
            for name in columns:
                cell = row[name]
                columns[name].append(float(cell) if cell not in ("", None) else math.nan)
    return columns


def has_values(values):
    return any(not math.isnan(v) for v in values)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--anees", help="anees.csv of the evaluation, if any")
    parser.add_argument("--title", default="Trajectory error")
    parser.add_argument("series", nargs="+", help="errors_<k>.csv files")
    args = parser.parse_args(argv)

    runs = [read_columns(path) for path in args.series]
    anees = read_columns(args.anees) if args.anees else None
    rows = 4 if anees else 3
    fig, axes = plt.subplots(rows, 2, figsize=(12, 2.6 * rows), sharex=True, squeeze=False)
    single = len(runs) == 1
    for k, run in enumerate(runs):
        t = run["t_rel"]
        color = "tab:blue" if single else plt.cm.viridis(k / max(1, len(runs) - 1))
        width = 1.2 if single else 0.7
        for axis, name in enumerate("xyz"):
            for side, (prefix, sigma) in enumerate(
                [("pos_err_", "pos_sigma_"), ("ori_err_", "ori_sigma_")]
            ):
                ax = axes[axis][side]
                ax.plot(t, run[prefix + name], color=color, linewidth=width,
                        label="error" if k == 0 else None)
                bound = [3.0 * s for s in run[sigma + name]]
                if has_values(bound):
                    ax.plot(t, bound, "--", color="tab:red", linewidth=0.8,
                            label="3-sigma bound" if k == 0 else None)
                    ax.plot(t, [-b for b in bound], "--", color="tab:red", linewidth=0.8)
    for axis, name in enumerate("xyz"):
        axes[axis][0].set_ylabel(f"{name} position [m]")
        axes[axis][1].set_ylabel(f"{name} orientation [deg]")
        for side in range(2):
            axes[axis][side].grid(True, alpha=0.3)
    axes[0][0].set_title("position error (ground-truth frame)")
    axes[0][1].set_title("orientation error (body frame)")
    axes[0][0].legend(loc="upper right", fontsize="small")

    if anees:
        t = anees["t_rel"]
        for side, column, label in [(0, "anees_pos", "position"), (1, "anees_ori", "orientation")]:
            ax = axes[3][side]
            ax.plot(t, anees[column], color="tab:blue", linewidth=0.8,
                    label="NEES" if single else f"average NEES of {len(runs)} runs")
            ax.plot(t, anees["lower"], "--", color="tab:red", linewidth=0.8, label="chi-square bounds")
            ax.plot(t, anees["upper"], "--", color="tab:red", linewidth=0.8)
            ax.axhline(3.0, color="gray", linewidth=0.6)
            ax.set_ylabel(f"{label} NEES")
            ax.set_yscale("log")
            ax.grid(True, alpha=0.3)
        axes[3][0].legend(loc="upper right", fontsize="small")
    for side in range(2):
        axes[rows - 1][side].set_xlabel("time since first pose [s]")
    fig.suptitle(f"{args.title} ({len(runs)} run{'s' if len(runs) != 1 else ''})")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
