#!/usr/bin/python3
"""Figures of a pressdem run or parameter sweep (PNG, matplotlib Agg backend).

  plot_results.py RESULTS_FOLDER        reads RESULTS_FOLDER/results.h5, writes the figures there
  plot_results.py --sweep SWEEP_FOLDER  reads SWEEP_FOLDER/summary.csv, writes fig4_*.png there

Run figures (numbers as in the reference paper):
  fig3_cover_pressure.png      cover pressure vs time, one line per /timeseries/cover_pressure_*
  fig5_casing_pressure.png     /casing_pressure per axial bin: mean over the summary's windows, +-1 std band
  fig6_heat_rate.png           /heat_rate per axial bin, the same way
  fig7_helicoid_pressure.png   /helicoid/pressure per sector: mean over the summary's windows, +-1 std bars
  fig8_helicoid_heat_flux.png  /helicoid/heat_flux per sector, the same way
  energy_terms.png             the energy ledger's time series vs time
  flow_throughput.png          a continuous press: /flow/throughput and the holdup (/flow/mass) per window
  flow_residence.png           the residence-time histogram of the fed balls discharged, all windows
  flow_profiles.png            /flow/fill_degree and /flow/axial_velocity per axial bin, mean over the
                               windows from the steady state on (summary.json), else over all
  calibration_*.png            the calibration scenes' figures (scripts/plot_calibration.py)
A figure whose data the file lacks is skipped (and said so). Layout of results.h5: docs/outputs.md.
Sweep figures, one per swept key and figure the cases measured (a column of summary.csv with a
finite value in some case; a cover pressure of 0 in every case counts as not measured):
  fig4_cover_pressure_vs_<key>.png      mean cover pressure (+-1 std) vs the swept value
  calibration_<name>_vs_<key>.png       a calibration figure (docs/outputs.md "Calibration"), with
                                        +-1 <name>_std where the cases give it, vs the swept value
"""
import argparse
import csv
import os
import re
import sys

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot_calibration
except ImportError as error:
    sys.exit(f"plot_results.py: {sys.executable} cannot import {error.name}: "
             "install python3-matplotlib and python3-h5py (scripts/setup.sh does)")

ENERGY_TERMS = ["kinetic_translation", "kinetic_rotation", "spring", "gravity_work", "wall_work",
                "slip", "damping", "residual"]

# Larger display units, tried in order: (factor, name).
DISPLAY_UNITS = {"Pa": [(1e6, "MPa"), (1e3, "kPa")], "W": [(1e3, "kW")], "W/m^2": [(1e3, "kW/m^2")]}


def unit_of(dataset):
    unit = dataset.attrs.get("unit", b"")
    return unit.decode() if isinstance(unit, bytes) else str(unit)


def display_unit(values, unit):
    """(factor, name) of a readable unit for values given in unit: values / factor are in name."""
    finite = np.abs(np.asarray(values, dtype=float))
    finite = finite[np.isfinite(finite)]
    largest = float(finite.max()) if finite.size else 0.0
    for factor, name in DISPLAY_UNITS.get(unit, []):
        if largest >= factor:
            return factor, name
    return 1.0, unit


def save(fig, folder, name, written):
    path = os.path.join(folder, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)


def window_rows(h5, path):
    """The [window, bin] dataset at path, or None when absent or empty."""
    if path not in h5 or h5[path].ndim != 2 or h5[path].shape[0] == 0:
        return None
    return h5[path]


def mean_std(rows):
    """Mean and sample standard deviation over windows (axis 0), as the press measurements compute."""
    data = np.asarray(rows, dtype=float)
    std = data.std(axis=0, ddof=1) if data.shape[0] > 1 else np.zeros(data.shape[1])
    return data.mean(axis=0), std


def cover_pressure(h5, folder, written):
    series = h5.get("timeseries")
    names = sorted(n for n in series if n.startswith("cover_pressure_")) if series is not None else []
    if series is None or "time" not in series or not names:
        return "no /timeseries/time or /timeseries/cover_pressure_*"
    time = series["time"][()]
    factor, unit = display_unit(np.concatenate([series[n][()] for n in names]), unit_of(series[names[0]]))
    fig, ax = plt.subplots(figsize=(7, 4))
    for name in names:
        ax.plot(time, series[name][()] / factor, label=name[len("cover_pressure_"):])
    ax.set_xlabel(f"time ({unit_of(series['time'])})")
    ax.set_ylabel(f"cover pressure ({unit})")
    ax.set_title("Cover pressure")
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, folder, "fig3_cover_pressure.png", written)
    return None


def summary_interval(folder):
    """The summary's interval (from, to) in s from summary.json, or None (no file, no finite interval)."""
    import json
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        return None
    start, end = summary.get("summary_from_s"), summary.get("summary_to_s")
    return (start, end) if isinstance(start, (int, float)) and isinstance(end, (int, float)) else None


def summary_rows(h5, folder, rows):
    """The rows of the windows that end in the summary's interval (as summary.txt averages them); all rows
    where the interval is unknown or holds none of them."""
    data = rows[()]
    everything = (data, f"all {data.shape[0]} windows")
    interval = summary_interval(folder)
    if interval is None or "windows/time_end" not in h5 or h5["windows/time_end"].shape[0] < data.shape[0]:
        return everything
    ends = h5["windows/time_end"][: data.shape[0]]
    keep = (ends >= interval[0] - 1e-12) & (ends <= interval[1] + 1e-12)
    if not keep.any():
        return everything
    return data[keep], f"{int(keep.sum())} windows ending in t = {interval[0]:.3g} to {interval[1]:.3g} s"


def window_statistics(h5, folder, path):
    """The summary's windows of `path` as (which, mean, std, unit): which names the windows, mean and std
    are scaled to a display unit; None if absent."""
    dataset = window_rows(h5, path)
    if dataset is None:
        return None
    rows, which = summary_rows(h5, folder, dataset)
    mean, std = mean_std(rows)
    factor, unit = display_unit(mean, unit_of(dataset))
    return which, mean / factor, std / factor, unit


def axial_profile(h5, folder, written, path, file_name, quantity):
    windows = window_statistics(h5, folder, path)
    if windows is None:
        return f"no {path}"
    which, mean, std, unit = windows
    edges = h5["bin_edges"][()] if "bin_edges" in h5 else None
    if edges is not None and len(edges) == len(mean) + 1:
        x = 0.5 * (edges[:-1] + edges[1:]) * 1e3
        x_label = "axial position of the bin centre (mm)"
    else:
        x = np.arange(len(mean))
        x_label = "axial bin (from 0)"
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.fill_between(x, mean - std, mean + std, alpha=0.3, label="±1 std")
    ax.plot(x, mean, marker="o", label=f"mean over {which}")
    ax.set_xlabel(x_label)
    ax.set_ylabel(f"{quantity} ({unit})")
    ax.set_title(f"{quantity.capitalize()} per axial bin")
    ax.legend()
    ax.grid(alpha=0.3)
    save(fig, folder, file_name, written)
    return None


# Sectors are numbered as in results.h5 (column k of /helicoid/*), summary.txt and docs/outputs.md.
SECTOR_AXIS = "helicoid sector (0 = next to the thread's end)"


def sector_numbers(count):
    return np.arange(count)


def sector_profile(h5, folder, written, path, file_name, quantity):
    windows = window_statistics(h5, folder, path)
    if windows is None:
        return f"no {path}"
    which, mean, std, unit = windows
    sectors = sector_numbers(len(mean))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.bar(sectors, mean, yerr=std, capsize=3, label=f"mean over {which}, ±1 std")
    ax.set_xticks(sectors)
    ax.set_xlabel(SECTOR_AXIS)
    ax.set_ylabel(f"{quantity} ({unit})")
    ax.set_title(f"{quantity.capitalize()} on the helicoid sectors")
    ax.legend()
    ax.grid(alpha=0.3, axis="y")
    save(fig, folder, file_name, written)
    return None


def energy_terms(h5, folder, written):
    series = h5.get("timeseries")
    names = [n for n in ENERGY_TERMS if series is not None and n in series]
    if series is None or "time" not in series or not names:
        return "no /timeseries/time or energy terms"
    fig, ax = plt.subplots(figsize=(7, 4))
    for name in names:
        ax.plot(series["time"][()], series[name][()], label=name)
    ax.set_xlabel(f"time ({unit_of(series['time'])})")
    ax.set_ylabel(f"energy ({unit_of(series[names[0]])})")
    ax.set_title("Energy terms")
    ax.legend(fontsize="small", ncol=2)
    ax.grid(alpha=0.3)
    save(fig, folder, "energy_terms.png", written)
    return None


def window_end_times(h5, count):
    if "windows/time_end" in h5 and h5["windows/time_end"].shape[0] >= count:
        return h5["windows/time_end"][:count], "end of the window (s)"
    return np.arange(count), "window (from 0)"


def steady_from(folder):
    """The flow's steady start (s) from summary.json, or None."""
    import json
    try:
        with open(os.path.join(folder, "summary.json")) as f:
            flow = json.load(f).get("flow") or {}
    except (OSError, ValueError):
        return None
    return flow.get("steady_from_s") if flow.get("steady") else None


def flow_throughput(h5, folder, written):
    rows = window_rows(h5, "/flow/throughput")
    mass = window_rows(h5, "/flow/mass")
    if rows is None or mass is None:
        return "no /flow/throughput or /flow/mass (not a continuous press)"
    throughput = rows[()][:, 0]
    held = mass[()][:, 3]
    t, t_label = window_end_times(h5, len(throughput))
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, throughput, marker="o", color="C0", label="throughput")
    ax.set_xlabel(t_label)
    ax.set_ylabel("throughput (kg/h)", color="C0")
    holdup = ax.twinx()
    holdup.plot(t, held, marker="s", color="C1", label="holdup")
    holdup.set_ylabel("holdup at the window's end (kg)", color="C1")
    start = steady_from(folder)
    if start is not None:
        ax.axvline(start, color="grey", linestyle="--", label=f"steady from {start:.3g} s")
    ax.set_title("Throughput and holdup per window")
    ax.legend(loc="lower right")
    ax.grid(alpha=0.3)
    save(fig, folder, "flow_throughput.png", written)
    return None


def flow_residence(h5, folder, written):
    rows = window_rows(h5, "/flow/residence_histogram")
    if rows is None:
        return "no /flow/residence_histogram (not a continuous press)"
    counts = rows[()].sum(axis=0)
    if counts.sum() == 0:
        return "no fed ball was discharged"
    names = [c.decode() if isinstance(c, bytes) else str(c) for c in rows.attrs.get("columns", [])]
    edges = [float(re.match(r"\[([-0-9.e+]+),", n).group(1)) for n in names] if names else list(range(len(counts)))
    width = edges[1] - edges[0] if len(edges) > 1 else 1.0
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.bar(edges, counts, width=width, align="edge", edgecolor="black", alpha=0.7)
    ax.set_xlabel("residence time (s); the last bin holds every longer one")
    ax.set_ylabel("fed balls discharged")
    ax.set_title(f"Residence-time distribution ({int(counts.sum())} balls)")
    ax.grid(alpha=0.3)
    save(fig, folder, "flow_residence.png", written)
    return None


def flow_profiles(h5, folder, written):
    fill = window_rows(h5, "/flow/fill_degree")
    velocity = window_rows(h5, "/flow/axial_velocity")
    if fill is None or velocity is None:
        return "no /flow/fill_degree or /flow/axial_velocity (not a continuous press)"
    first = 0
    start = steady_from(folder)
    if start is not None and "windows/time_begin" in h5:
        begins = h5["windows/time_begin"][: fill.shape[0]]
        first = int(np.searchsorted(begins, start - 1e-12))
    fill_rows, velocity_rows = fill[first:], velocity[first:]
    edges = h5["flow/bin_edges"][()] if "flow/bin_edges" in h5 else np.arange(fill.shape[1] + 1)
    x = 0.5 * (edges[:-1] + edges[1:]) * 1e3
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for ax, data, label in ((top, fill_rows, "fill degree (-)"), (bottom, velocity_rows, "axial velocity (m/s)")):
        mean, std = mean_std(data)
        ax.fill_between(x, mean - std, mean + std, alpha=0.3)
        ax.plot(x, mean, marker="o")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    which = f"the {len(fill_rows)} windows from the steady state at {start:.3g} s" if start is not None \
        else f"all {len(fill_rows)} windows"
    top.set_title(f"Fill degree and axial velocity per axial bin (mean over {which})")
    bottom.set_xlabel("axial position of the bin centre (mm)")
    save(fig, folder, "flow_profiles.png", written)
    return None


def plot_run(folder):
    path = os.path.join(folder, "results.h5")
    if not os.path.isfile(path):
        sys.exit(f"plot_results.py: no results file {path}")
    written, skipped = [], []
    with h5py.File(path, "r") as h5:
        figures = [
            ("fig3_cover_pressure.png", lambda: cover_pressure(h5, folder, written)),
            ("fig5_casing_pressure.png", lambda: axial_profile(h5, folder, written, "/casing_pressure",
                                                               "fig5_casing_pressure.png", "casing pressure")),
            ("fig6_heat_rate.png", lambda: axial_profile(h5, folder, written, "/heat_rate",
                                                         "fig6_heat_rate.png", "heat rate")),
            ("fig7_helicoid_pressure.png", lambda: sector_profile(h5, folder, written, "/helicoid/pressure",
                                                                  "fig7_helicoid_pressure.png", "pressure")),
            ("fig8_helicoid_heat_flux.png", lambda: sector_profile(h5, folder, written, "/helicoid/heat_flux",
                                                                   "fig8_helicoid_heat_flux.png", "heat flux")),
            ("energy_terms.png", lambda: energy_terms(h5, folder, written)),
            ("flow_throughput.png", lambda: flow_throughput(h5, folder, written)),
            ("flow_residence.png", lambda: flow_residence(h5, folder, written)),
            ("flow_profiles.png", lambda: flow_profiles(h5, folder, written)),
            ("calibration_bulk_density.png", lambda: plot_calibration.bulk_density(h5, folder, written, save)),
            ("calibration_compression.png", lambda: plot_calibration.compression(h5, folder, written, save)),
            ("calibration_heap.png", lambda: plot_calibration.heap(h5, folder, written, save)),
        ]
        for name, plot in figures:
            reason = plot()
            if reason:
                skipped.append(f"{name} ({reason})")
    for path in written:
        print(f"wrote {path}")
    for entry in skipped:
        print(f"skipped {entry}")


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return None


# The calibration columns of summary.csv (docs/outputs.md "Calibration") and their units.
CALIBRATION_FIGURES = {"bulk_density": "kg/m^3", "bed_top": "m", "piston_peak_pressure": "Pa",
                       "piston_pressure_at_turn": "Pa", "piston_density_at_max_pressure": "kg/m^3",
                       "piston_density_after_unloading": "kg/m^3", "angle_of_repose": "deg"}


def column(cases, name):
    """Column `name` of the cases as floats (NaN where missing, empty or not a number)."""
    values = [as_number(r.get(name) or "") for r in cases]
    return np.array([np.nan if v is None else v for v in values])


def sweep_figure(folder, key, cases, numeric, mean, std, unit, quantity, file_name):
    """mean (+-std) of the cases vs the swept value of key, written as file_name in folder."""
    x = [as_number(r["value"]) for r in cases] if numeric else np.arange(len(cases))
    factor, shown = display_unit(mean, unit)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.errorbar(x, mean / factor, yerr=np.nan_to_num(std) / factor, marker="o", capsize=3)
    if not numeric:
        ax.set_xticks(x)
        ax.set_xticklabels([r["value"] for r in cases], rotation=30, ha="right")
    ax.set_xlabel(key)
    ax.set_ylabel(f"{quantity} ({shown})")
    ax.set_title(f"{quantity[0].upper()}{quantity[1:]} vs {key}")
    ax.grid(alpha=0.3)
    written = []
    save(fig, folder, file_name, written)
    print(f"wrote {written[0]}")


def plot_sweep(folder):
    path = os.path.join(folder, "summary.csv")
    if not os.path.isfile(path):
        sys.exit(f"plot_results.py: no sweep summary {path}")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    needed = {"case", "key", "value", "mean_cover_pressure_Pa"}
    if not rows or not needed <= set(rows[0]):
        sys.exit(f"plot_results.py: {path} needs the columns {', '.join(sorted(needed))} and one row per case")
    for key in dict.fromkeys(r["key"] for r in rows):
        cases = [r for r in rows if r["key"] == key]
        numeric = all(as_number(r["value"]) is not None for r in cases)
        if numeric:
            cases.sort(key=lambda r: as_number(r["value"]))
        safe_key = re.sub(r"[^A-Za-z0-9_.-]", "_", key)
        drawn = 0
        cover = column(cases, "mean_cover_pressure_Pa")
        if np.any(np.isfinite(cover) & (cover != 0.0)):
            sweep_figure(folder, key, cases, numeric, cover, column(cases, "std_cover_pressure_Pa"), "Pa",
                         "mean cover pressure", f"fig4_cover_pressure_vs_{safe_key}.png")
            drawn += 1
        for name, unit in CALIBRATION_FIGURES.items():
            mean = column(cases, name)
            if np.any(np.isfinite(mean)):
                sweep_figure(folder, key, cases, numeric, mean, column(cases, f"{name}_std"), unit,
                             name.replace("_", " "), f"calibration_{name}_vs_{safe_key}.png")
                drawn += 1
        if not drawn:
            print(f"no figure for {key}: no case measured a cover pressure or a calibration figure")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", help="run folder holding results.h5, or with --sweep the sweep folder")
    parser.add_argument("--sweep", action="store_true", help="plot SWEEP_FOLDER/summary.csv")
    args = parser.parse_args()
    if args.sweep:
        plot_sweep(args.folder)
    else:
        plot_run(args.folder)


if __name__ == "__main__":
    main()
