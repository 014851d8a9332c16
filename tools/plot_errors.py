#!/usr/bin/env python3
"""Plots trajectory error over time from the error CSVs of `bazel run //tools:evaluate`.

One row per axis: position error (left, m, in the ground-truth frame) and orientation error
(middle, deg, in the body frame), one line per run, with the +-3 sigma bounds dashed when the
estimate carried covariances; with covariances the errors drawn are those after the NEES
alignment (the nees_*_err columns), so that they are what the bounds and the NEES judge. On the right, a top-down view (x-y) of the ground truth and the
aligned estimates. With --anees, a last row shows the average NEES over the runs against its
chi-square bounds.

usage: plot_errors.py --out errors.png [--anees anees.csv] [--align se3 --nees_align posyaw]
       errors_0.csv [errors_1.csv ...]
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
    parser.add_argument("--align", default="", help="alignment of the errors and the top view")
    parser.add_argument("--nees_align", default="", help="alignment before the NEES")
    parser.add_argument("series", nargs="+", help="errors_<k>.csv files")
    args = parser.parse_args(argv)

    runs = [read_columns(path) for path in args.series]
    anees = read_columns(args.anees) if args.anees else None
    rows = 4 if anees else 3
    fig = plt.figure(figsize=(18, 2.6 * rows))
    grid = fig.add_gridspec(rows, 3, width_ratios=[1, 1, 1.1])
    first = fig.add_subplot(grid[0, 0])
    axes = [[first if (r, c) == (0, 0) else fig.add_subplot(grid[r, c], sharex=first)
             for c in range(2)] for r in range(rows)]
    top_down = fig.add_subplot(grid[0:3, 2])
    single = len(runs) == 1
    # With covariances, the errors after the NEES alignment go against the sigma bounds.
    consistency = all(has_values(run.get("nees_pos_err_x", [math.nan])) for run in runs)
    error_prefixes = ("nees_pos_err_", "nees_ori_err_") if consistency else ("pos_err_",
                                                                             "ori_err_")
    for k, run in enumerate(runs):
        t = run["t_rel"]
        color = "tab:blue" if single else plt.cm.viridis(k / max(1, len(runs) - 1))
        width = 1.2 if single else 0.7
        for axis, name in enumerate("xyz"):
            for side, (prefix, sigma) in enumerate(
                [(error_prefixes[0], "pos_sigma_"), (error_prefixes[1], "ori_sigma_")]
            ):
                ax = axes[axis][side]
                ax.plot(t, run[prefix + name], color=color, linewidth=width,
                        label="error" if k == 0 else None)
                bound = [3.0 * s for s in run[sigma + name]]
                if has_values(bound):
                    ax.plot(t, bound, "--", color="tab:red", linewidth=0.8,
                            label="3-sigma bound" if k == 0 else None)
                    ax.plot(t, [-b for b in bound], "--", color="tab:red", linewidth=0.8)
    # Top-down view: the ground truth once (every run shares it), then each aligned estimate.
    if "gt_x" in runs[0]:
        top_down.plot(runs[0]["gt_x"], runs[0]["gt_y"], color="black", linewidth=1.4,
                      label="ground truth")
        for k, run in enumerate(runs):
            color = "tab:orange" if single else plt.cm.viridis(k / max(1, len(runs) - 1))
            top_down.plot(run["est_x"], run["est_y"], color=color, linewidth=0.9,
                          label="estimate" if single else
                          (f"estimates of {len(runs)} runs" if k == 0 else None))
        top_down.plot(runs[0]["gt_x"][:1], runs[0]["gt_y"][:1], "o", color="black",
                      label="start")
        top_down.set_aspect("equal", adjustable="datalim")
        top_down.legend(loc="best", fontsize="small")
    top_down.set_xlabel("x [m] (ground-truth frame)")
    top_down.set_ylabel("y [m]")
    top_down.set_title("top-down view" + (f" (estimates after {args.align} alignment)"
                                          if args.align else ""))
    top_down.grid(True, alpha=0.3)
    for axis, name in enumerate("xyz"):
        axes[axis][0].set_ylabel(f"{name} position error [m]")
        axes[axis][1].set_ylabel(f"{name} orientation error [deg]")
        for side in range(2):
            axes[axis][side].grid(True, alpha=0.3)
    shown = args.nees_align if consistency else args.align
    after = f", after {shown} alignment" if shown else ""
    axes[0][0].set_title(f"position error (ground-truth frame{after})")
    axes[0][1].set_title(f"orientation error (body frame{after})")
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
    for row in range(rows - 1):
        for side in range(2):
            axes[row][side].tick_params(labelbottom=False)
    for side in range(2):
        axes[rows - 1][side].set_xlabel("time since first pose [s]")
    fig.suptitle(f"{args.title} ({len(runs)} run{'s' if len(runs) != 1 else ''})")
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
