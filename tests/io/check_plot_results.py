"""ctest io_plot_results: runs scripts/plot_results.py on the sample folders io_sample_run writes and
checks which PNG files come out.

Usage: check_plot_results.py PLOT_SCRIPT SAMPLE_FOLDER
"""
import os
import subprocess
import sys

try:
    import h5py  # noqa: F401  (the plot script needs both)
    import matplotlib  # noqa: F401
except ImportError as error:
    sys.exit(f"io_plot_results: {sys.executable} cannot import {error.name}: "
             "install python3-matplotlib and python3-h5py (scripts/setup.sh does)")

script, sample = sys.argv[1], sys.argv[2]
RUN_FIGURES = {"fig3_cover_pressure.png", "fig5_casing_pressure.png", "fig6_heat_rate.png",
               "fig7_helicoid_pressure.png", "fig8_helicoid_heat_flux.png", "energy_terms.png"}
failures = []


def plot(*args):
    result = subprocess.run([sys.executable, script, *args], capture_output=True, text=True)
    print(result.stdout, result.stderr, sep="")
    return result


def check_figures(folder, expected, *flags):
    """plot_results.py [flags] folder writes exactly the expected PNG files (for --sweep: a cover
    pressure only where a cover was measured, a calibration figure only where some case has it)."""
    for name in os.listdir(folder):
        if name.endswith(".png"):
            os.remove(os.path.join(folder, name))
    if plot(*flags, folder).returncode != 0:
        failures.append(f"plot_results.py {' '.join(flags)} {folder} failed")
        return
    found = {n for n in os.listdir(folder) if n.endswith(".png")}
    if found != expected:
        failures.append(f"{folder}: wrote {sorted(found)}, expected {sorted(expected)}")
    for name in found:
        with open(os.path.join(folder, name), "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                failures.append(f"{folder}/{name} is not a PNG file")


check_figures(os.path.join(sample, "run"), RUN_FIGURES)
check_figures(os.path.join(sample, "partial"), {"fig3_cover_pressure.png"})
check_figures(os.path.join(sample, "sweep"), {"fig4_cover_pressure_vs_friction.png"}, "--sweep")
check_figures(os.path.join(sample, "calibration_sweep"),
              {"calibration_angle_of_repose_vs_material.rolling_friction.png"}, "--sweep")

missing = plot(os.path.join(sample, "no_such_folder"))
if missing.returncode == 0 or "results.h5" not in missing.stderr:
    failures.append("a folder without results.h5 must fail naming it")


def sector_axis(results):
    """Tick labels and axis label of the sector figure plot_results.py draws for the results file."""
    import importlib.util
    import h5py
    spec = importlib.util.spec_from_file_location("plot_results", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    drawn = {}

    def keep(fig, folder, name, written):
        ax = fig.axes[0]
        drawn["ticks"] = [t.get_text() for t in ax.get_xticklabels()]
        drawn["label"] = ax.get_xlabel()
        module.plt.close(fig)

    module.save = keep
    with h5py.File(results, "r") as h5:
        sectors = h5["helicoid/pressure"].shape[1]
        module.sector_profile(h5, os.path.dirname(results), [], "/helicoid/pressure", "unused.png", "pressure")
    return sectors, drawn


# The sectors are numbered from 0 in the figure, as in the summary and docs/outputs.md.
sectors, drawn = sector_axis(os.path.join(sample, "run", "results.h5"))
if drawn.get("ticks") != [str(k) for k in range(sectors)] or "0 = next to the thread's end" not in drawn.get("label", ""):
    failures.append(f"the sector figure numbers its {sectors} sectors {drawn.get('ticks')} "
                    f"(label {drawn.get('label')!r}), expected 0..{sectors - 1} from the thread's end")

for failure in failures:
    print(f"FAIL: {failure}")
sys.exit(1 if failures else 0)
