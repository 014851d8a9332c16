#!/usr/bin/env python3
"""Plots of the error-against-run-time report written by `report` (batch/fidelity_report.h).

    python3 plot_report.py --dir REPORT_DIR

Reads REPORT_DIR/report.csv and each setting's fit_errors.csv / consistency.csv, and writes
  error_vs_runtime.png  one point per setting (total run time, error), Pareto front marked;
  error_over_time.png   fit position error at every recorded pose, and the IMU consistency
                        position error per window, over trajectory time, one line per setting.
Needs matplotlib (Debian: python3-matplotlib); draws off-screen (Agg).
"""

import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import matplotlib.ticker  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows if r[name] != ""]


def binned_rms(times, values, bin_s):
    """RMS of `values` in consecutive bins of `bin_s` seconds (a readable line for dense data)."""
    bins = {}
    for t, v in zip(times, values):
        bins.setdefault(int(t // bin_s), []).append(v)
    keys = sorted(bins)
    return ([(k + 0.5) * bin_s for k in keys],
            [(sum(v * v for v in bins[k]) / len(bins[k])) ** 0.5 for k in keys])


def plot_error_vs_runtime(rows, out):
    fig, ax = plt.subplots(figsize=(7, 5))
    times = [float(r["time_total_s"]) for r in rows]
    errors = [float(r["error_m"]) for r in rows]
    pareto = [r["pareto"] == "1" for r in rows]
    ax.scatter(times, errors, color="tab:blue", zorder=2, label="setting")
    front = sorted((t, e) for t, e, p in zip(times, errors, pareto) if p)
    if front:
        ax.plot([t for t, _ in front], [e for _, e in front], "-o", color="tab:red",
                markerfacecolor="none", markersize=12, zorder=3, label="Pareto front")
    for r, t, e in zip(rows, times, errors):
        ax.annotate(r["setting"], (t, e), textcoords="offset points", xytext=(5, 5), fontsize=8)
    if all(t > 0 for t in times):
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%.2g"))
    if all(e > 0 for e in errors):
        ax.set_yscale("log")
    ax.set_xlabel("run time, total [s]")
    ax.set_ylabel("error [m] (fit position RMSE, else IMU consistency)")
    ax.set_title("Error against run time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_error_over_time(rows, report_dir, out):
    fig, (fit_ax, imu_ax) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    any_fit = False
    for r in rows:
        d = os.path.join(report_dir, r["setting"])
        fit = read_csv(os.path.join(d, "fit_errors.csv"))
        if fit:
            any_fit = True
            t, e = binned_rms(column(fit, "t_s"), column(fit, "position_error_m"), 1.0)
            fit_ax.plot(t, e, lw=1.0, label=r["setting"])
        imu = read_csv(os.path.join(d, "consistency.csv"))
        if imu:
            imu_ax.plot(column(imu, "t_end_s"), column(imu, "position_error_m"), "-o", ms=3,
                        lw=0.8, label=r["setting"])
    fit_ax.set_ylabel("fit position error [m]\n(RMS per 1 s)")
    fit_ax.set_title("Spline against the recorded poses")
    if any_fit:
        fit_ax.set_yscale("log")
        fit_ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    else:
        fit_ax.text(0.5, 0.5, "no recorded poses (analytic trajectory)", ha="center",
                    transform=fit_ax.transAxes)
    imu_ax.set_yscale("log")
    imu_ax.set_ylabel("IMU end-pose position error [m]")
    imu_ax.set_xlabel("trajectory time [s]")
    imu_ax.set_title("Noise-free IMU integrated over each window")
    imu_ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    for ax in (fit_ax, imu_ax):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", required=True, help="report folder (holds report.csv)")
    args = parser.parse_args()
    rows = read_csv(os.path.join(args.dir, "report.csv"))
    if not rows:
        print("plot_report.py: report.csv has no rows", file=sys.stderr)
        return 1
    plot_error_vs_runtime(rows, os.path.join(args.dir, "error_vs_runtime.png"))
    plot_error_over_time(rows, args.dir, os.path.join(args.dir, "error_over_time.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
