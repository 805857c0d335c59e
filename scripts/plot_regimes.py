#!/usr/bin/python3
"""Two press runs side by side, each profile scaled by its own run (PNG, matplotlib Agg backend).

  plot_regimes.py PAPER_FOLDER REAL_FOLDER OUT.png [--labels A B]

Reads each folder's results.h5 and summary.json (pressdem run folders of scenes with the same axial
bins) and draws, over the windows of each run's summary interval (as summary.txt averages them):
  left   the casing pressure per axial bin over the mean pressure of the servo cover (-), +-1 std band;
  right  the heat rate per axial bin as a fraction of the run's total heat rate (-), +-1 std band.
The legend gives each run's cover pressure and total heat rate, so that the absolute scales stay
readable. Used for docs/validation.md "The real-press regime".
"""
import argparse
import os
import sys

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot_results
except ImportError as error:
    sys.exit(f"plot_regimes.py: {sys.executable} cannot import {error.name}: "
             "install python3-matplotlib and python3-h5py (scripts/setup.sh does)")


def summary_windows(h5, folder, path):
    """The rows of `path` ([window, bin]) over the summary's windows, in SI units."""
    dataset = plot_results.window_rows(h5, path)
    if dataset is None:
        sys.exit(f"plot_regimes.py: {folder}/results.h5 has no {path}")
    rows, _ = plot_results.summary_rows(h5, folder, dataset)
    return np.asarray(rows, dtype=float)


def servo_pressure(h5, folder):
    """Mean servo cover pressure (Pa) over the summary interval's time-series rows."""
    series = h5["timeseries"]
    time, pressure = series["time"][()], series["servo_pressure"][()]
    interval = plot_results.summary_interval(folder) or (time[0], time[-1])
    keep = (time >= interval[0]) & (time <= interval[1])
    return float(pressure[keep].mean() if keep.any() else pressure.mean())


def profiles(folder):
    with h5py.File(os.path.join(folder, "results.h5"), "r") as h5:
        edges = h5["bin_edges"][()]
        casing = summary_windows(h5, folder, "/casing_pressure")
        heat = summary_windows(h5, folder, "/heat_rate")
        cover = servo_pressure(h5, folder)
    totals = heat.sum(axis=1, keepdims=True)
    share = heat / np.where(totals > 0, totals, 1.0)
    return {"x": 0.5 * (edges[:-1] + edges[1:]) * 1e3, "casing": plot_results.mean_std(casing / cover),
            "heat": plot_results.mean_std(share), "cover": cover, "total_heat": float(totals.mean())}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("paper", help="run folder of the paper-regime scene")
    parser.add_argument("real", help="run folder of the real-press scene")
    parser.add_argument("out", help="the PNG to write")
    parser.add_argument("--labels", nargs=2, default=["paper regime", "real press"])
    args = parser.parse_args()
    runs = [profiles(args.paper), profiles(args.real)]
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    for run, label, marker in zip(runs, args.labels, ("o", "s")):
        cover_factor, cover_unit = plot_results.display_unit(np.array([run["cover"]]), "Pa")
        mean, std = run["casing"]
        left.fill_between(run["x"], mean - std, mean + std, alpha=0.25)
        left.plot(run["x"], mean, marker=marker, label=f"{label} (cover {run['cover'] / cover_factor:.3g} {cover_unit})")
        mean, std = run["heat"]
        right.fill_between(run["x"], mean - std, mean + std, alpha=0.25)
        right.plot(run["x"], mean, marker=marker, label=f"{label} (total {run['total_heat']:.3g} W)")
    left.set_ylabel("casing pressure / cover pressure (-)")
    left.set_title("Casing pressure per axial bin")
    right.set_ylabel("share of the heat rate (-)")
    right.set_title("Heat rate per axial bin")
    for ax in (left, right):
        ax.set_xlabel("axial position of the bin centre (mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"plot_regimes.py: wrote {args.out}")


if __name__ == "__main__":
    main()
