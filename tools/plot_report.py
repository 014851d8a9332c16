#!/usr/bin/env python3
"""Plots of the fidelity report written by `report` (batch/fidelity_report.h).

    python3 plot_report.py --dir REPORT_DIR

Reads REPORT_DIR/report.csv and each setting's truth_errors.csv, fit_errors.csv and
dead_reckoning_<W>s.csv, and writes
  error_vs_runtime.png  one point per setting (median CPU time with output, ranking error), the
                        Pareto front joined; settings whose error is negligible next to the
                        others (e.g. exact interpolation of the poses) are marked on the bottom
                        edge instead of stretching the axis; failed settings listed below;
  error_over_time.png   per setting over time since the input's first pose [s]: accelerometer and gyro error
                        against the truth (RMS per bin), the fit residual, and the
                        dead-reckoning position error per window.
Every setting has its own colour + marker pair (10 colours, markers shifted every 10 settings)
and a numbered legend entry outside the axes, so 15+ settings stay readable.
Needs matplotlib (Debian: python3-matplotlib); draws off-screen (Agg).
"""

import argparse
import csv
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import matplotlib.ticker  # noqa: E402

COLOURS = plt.get_cmap("tab10").colors
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "<", ">"]
# An error below this share of the largest is drawn on the axis edge, not to scale.
NEGLIGIBLE = 1e-6


def style(i):
    """Distinct (colour, marker) for setting i: the marker shifts by one every 10 settings."""
    return COLOURS[i % 10], MARKERS[(i + i // 10) % len(MARKERS)]


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows if r.get(name, "") != ""]


def binned_rms(times, values, bin_s):
    """RMS of `values` in consecutive bins of `bin_s` seconds (a readable line for dense data)."""
    bins = {}
    for t, v in zip(times, values):
        bins.setdefault(int(t // bin_s), []).append(v)
    keys = sorted(bins)
    return ([(k + 0.5) * bin_s for k in keys],
            [(sum(v * v for v in bins[k]) / len(bins[k])) ** 0.5 for k in keys])


def label(i, row):
    return "%d %s" % (i + 1, row["setting"])


def plot_error_vs_runtime(rows, out):
    ok = [(i, r) for i, r in enumerate(rows) if r["status"] == "ok" and r.get("error", "") != ""]
    failed = [r for r in rows if r["status"] != "ok"]
    fig, ax = plt.subplots(figsize=(10, 6))
    if ok:
        errors = [float(r["error"]) for _, r in ok]
        floor = max(errors) * NEGLIGIBLE
        shown = [e for e in errors if e >= floor]
        # Room below the smallest error only when something is marked on the edge.
        bottom = min(shown) / (3.0 if len(shown) < len(errors) else 1.0)
        for (i, r), e in zip(ok, errors):
            colour, marker = style(i)
            t = float(r["time_run_with_output_cpu_median_s"])
            if e >= floor:
                ax.plot([t], [e], marker=marker, color=colour, linestyle="none", markersize=9,
                        label=label(i, r), zorder=3)
            else:
                # Marked hollow on the bottom edge with an arrow, its value in the legend.
                ax.plot([t], [bottom], marker=marker, markerfacecolor="none", markeredgewidth=2,
                        color=colour, linestyle="none", markersize=10, zorder=3,
                        label="%s  (%.1e: below %.0e x max, not to scale)" %
                        (label(i, r), e, NEGLIGIBLE))
                ax.annotate("", xy=(t, bottom / 1.4), xytext=(t, bottom * 1.6),
                            arrowprops=dict(arrowstyle="->", color=colour, lw=1.5))
        front = sorted((float(r["time_run_with_output_cpu_median_s"]), max(e, bottom))
                       for (_, r), e in zip(ok, errors) if r["pareto"] == "1")
        if front:
            ax.plot([t for t, _ in front], [e for _, e in front], "-", color="0.4", lw=1.2,
                    zorder=2, label="Pareto front")
            ax.plot([t for t, _ in front], [e for _, e in front], "o", color="0.4",
                    markerfacecolor="none", markersize=16, zorder=2)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_ylim(bottom=bottom / 1.5, top=max(errors) * 1.5)
        low, high = ax.get_ylim()
        if high / low < 30:  # under 1.5 decades: label the minor ticks too
            ax.yaxis.set_minor_formatter(matplotlib.ticker.LogFormatterSciNotation(
                labelOnlyBase=False, minor_thresholds=(2, 0.5)))
        ax.set_ylabel(ok[0][1]["error_name"])
    ax.set_xlabel("CPU time of a run with output, median of %s repeats [s]" %
                  (rows[0].get("repeats", "?").split(".")[0] if rows else "?"))
    ax.set_title("Error against run time (circled: Pareto front)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    if failed:
        text = "failed: " + "; ".join(
            "%s (%s)" % (r["setting"], short_message(r["message"])) for r in failed)
        fig.text(0.01, 0.01, text, fontsize=7, color="tab:red", wrap=True)
    fig.tight_layout(rect=(0, 0.05 if failed else 0, 1, 1))
    fig.savefig(out, dpi=110)
    plt.close(fig)


def draw_series(ax, series, ylabel, title):
    """series: list of (index, row, times, values). Log axis floored at NEGLIGIBLE x max."""
    values = [v for _, _, _, vs in series for v in vs]
    if not values or max(values) <= 0:
        ax.text(0.5, 0.5, "no data", ha="center", transform=ax.transAxes)
        ax.set_title(title, fontsize=10)
        return
    floor = max(values) * NEGLIGIBLE
    clipped = False
    for i, r, ts, vs in series:
        colour, marker = style(i)
        shown = [max(v, floor) for v in vs]
        clipped |= any(v < floor for v in vs)
        ax.plot(ts, shown, color=colour, marker=marker, markevery=max(1, len(ts) // 8), ms=4,
                lw=1.0, label=label(i, r))
    ax.set_yscale("log")
    ax.set_ylabel(ylabel)
    ax.set_title(title + ("  (values below %.0e drawn at it)" % floor if clipped else ""),
                 fontsize=10)
    ax.grid(True, which="both", alpha=0.3)


def short_message(message, width=110):
    """A failure's message for the plot: its last part, which says what is wrong
    ("trajectory.knot_spacing: unknown key ..."); the first often only names the setting and
    counts the errors. report.csv keeps a message's lines on one line, its line breaks and
    indents as runs of spaces."""
    parts = [p.strip() for p in re.split(r"\n|\s{3,}", message.strip()) if p.strip()]
    last = parts[-1] if parts else ""
    return last if len(last) <= width else last[:width - 3] + "..."


def plot_error_over_time(rows, report_dir, out):
    ok = [(i, r) for i, r in enumerate(rows) if r["status"] == "ok"]
    accel, gyro, fit, reckoning = [], [], [], []
    window = None
    for i, r in ok:
        d = os.path.join(report_dir, r["setting"])
        truth = read_csv(os.path.join(d, "truth_errors.csv"))
        if truth:
            t = column(truth, "t_s")
            accel.append((i, r) + binned_rms(t, column(truth, "accel_error_m_s2"), 0.25))
            gyro.append((i, r) + binned_rms(t, column(truth, "gyro_error_rad_s"), 0.25))
        f = read_csv(os.path.join(d, "fit_errors.csv"))
        if f:
            fit.append((i, r) + binned_rms(column(f, "t_s"), column(f, "position_error_m"), 0.25))
        files = sorted(glob.glob(os.path.join(d, "dead_reckoning_*s.csv")),
                       key=lambda p: float(p.rsplit("_", 1)[1][:-5]))
        if files:
            window = window or files[0].rsplit("_", 1)[1][:-5]
            w = read_csv(os.path.join(d, "dead_reckoning_%ss.csv" % window))
            if w:
                reckoning.append((i, r, column(w, "t_end_s"), column(w, "position_error_m")))
    panels = []
    if accel:
        panels.append((accel, "accel error [m/s²]\n(RMS per 0.25 s)",
                       "Accelerometer written vs truth"))
        panels.append((gyro, "gyro error [rad/s]\n(RMS per 0.25 s)", "Gyro written vs truth"))
    if fit:
        panels.append((fit, "fit position error [m]\n(RMS per 0.25 s)",
                       "Trajectory against the recorded poses"))
    if reckoning:
        panels.append((reckoning, "position error [m]",
                       "Estimator-facing: written IMU dead-reckoned (midpoint) over %s s windows"
                       % window))
    if not panels:
        panels.append(([], "", "nothing to plot"))
    fig, axes = plt.subplots(len(panels), 1, figsize=(12, 2.4 * len(panels) + 0.8), sharex=True,
                             squeeze=False)
    for ax, (series, ylabel, title) in zip(axes[:, 0], panels):
        draw_series(ax, series, ylabel, title)
    axes[-1, 0].set_xlabel("time since the input's first pose [s]")
    # One legend for all panels, beside them, so it never shrinks or covers a panel.
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.tight_layout(rect=(0, 0, 0.8, 1))
    if handles:
        fig.legend(handles, labels, fontsize=8, loc="upper left", bbox_to_anchor=(0.805, 0.98))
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
