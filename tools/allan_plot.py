#!/usr/bin/env python3
"""Log-log plot of the Allan deviation curves written by `bazel run //tools:allan`.

Two panels (gyro, accelerometer), one line per axis, with the fitted white-noise line
N / sqrt(tau) and random-walk line K sqrt(tau / 3) of each axis dashed and dotted.

usage: allan_plot.py allan.csv allan_fit.csv allan.png
"""

import csv
import math
import os
import sys
import tempfile

# Headless: write files only. Matplotlib wants a writable config folder.
os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="visim_mpl_"))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(curve_csv, fit_csv, png):
    with open(curve_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    with open(fit_csv, newline="") as f:
        fits = {r["channel"]: r for r in csv.DictReader(f)}
    tau = [float(r["tau_s"]) for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, sensor, unit in ((axes[0], "gyro", "rad/s"), (axes[1], "accel", "m/s$^2$")):
        for axis, color in zip("xyz", ("tab:red", "tab:green", "tab:blue")):
            name = f"{sensor}_{axis}"
            adev = [float(r[name]) for r in rows]
            ax.loglog(tau, adev, color=color, label=name)
            fit = fits.get(name)
            if fit:
                # An empty cell: the term is not resolved by the record.
                n = float(fit["white_density"] or 0)
                k = float(fit["random_walk"] or 0)
                if n > 0:
                    ax.loglog(tau, [n / math.sqrt(t) for t in tau], "--", color=color, lw=0.8,
                              label=f"N = {n:.3g}")
                if k > 0:
                    ax.loglog(tau, [k * math.sqrt(t / 3) for t in tau], ":", color=color, lw=0.8,
                              label=f"K = {k:.3g}")
        lo = min(float(r[f"{sensor}_{a}"]) for r in rows for a in "xyz")
        hi = max(float(r[f"{sensor}_{a}"]) for r in rows for a in "xyz")
        ax.set_ylim(lo / 3, hi * 3)
        ax.set_xlabel("cluster time tau [s]")
        ax.set_ylabel(f"Allan deviation [{unit}]")
        ax.set_title(sensor)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
