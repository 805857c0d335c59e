#!/usr/bin/python3
"""Pareto plot of the speed/accuracy study: plot_accuracy.py FOLDER (reads FOLDER/accuracy.csv,
writes FOLDER/accuracy_pareto.png): error of the casing pressure and heat profiles against CPU time,
one marker per setting, grouped by what was varied, with the noise floor as a dashed line."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(folder):
    rows = list(csv.DictReader(open(f"{folder}/accuracy.csv")))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    markers = {"dt": "o", "diameter": "s", "stiffness": "^"}
    for ax, key, noise, title in ((axes[0], "err_casing", "noise_casing", "casing pressure profile"),
                                  (axes[1], "err_heat", "noise_heat", "heat rate profile")):
        for group in markers:
            pts = [r for r in rows if r["group"] == group]
            x = [float(r["cpu_s"]) for r in pts]
            y = [max(float(r[key]), 1e-4) for r in pts]
            ax.plot(x, y, markers[group], label=group, markersize=8)
            for r, xi, yi in zip(pts, x, y):
                ax.annotate(r["setting"], (xi, yi), fontsize=7, xytext=(3, 3), textcoords="offset points")
            floor = [float(r[noise]) for r in pts if r[noise] not in ("nan", "")]
            if floor:
                ax.axhline(floor[0], linestyle="--", linewidth=0.8, color=ax.lines[-1].get_color())
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("CPU time (s, 1 thread)")
        ax.set_ylabel("relative L2 error vs the group's finest run (-)")
        ax.set_title(title + " (dashed: noise floor)")
        ax.legend()
    fig.tight_layout()
    fig.savefig(f"{folder}/accuracy_pareto.png", dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
