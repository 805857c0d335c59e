"""ctest io_plot_regimes: scripts/plot_regimes.py on the sample run io_sample_run writes, taken as both
regimes. The figure is written; the profiles it draws are the summary windows' casing pressure over the
mean servo pressure (checked against results.h5 read here) and heat shares that sum to 1 in every window.

Usage: check_plot_regimes.py PLOT_SCRIPT SAMPLE_RUN_FOLDER OUT_FOLDER
"""
import importlib.util
import os
import subprocess
import sys

import h5py
import numpy as np

script, run, out = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(out, exist_ok=True)
png = os.path.join(out, "regimes.png")
if os.path.exists(png):
    os.remove(png)
result = subprocess.run([sys.executable, script, run, run, png, "--labels", "a", "b"], capture_output=True, text=True)
print(result.stdout, result.stderr, sep="")
failures = []
if result.returncode != 0:
    failures.append(f"plot_regimes.py exited {result.returncode}")
if not os.path.exists(png) or open(png, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
    failures.append(f"{png} is not a PNG file")

spec = importlib.util.spec_from_file_location("plot_regimes", script)
regimes = importlib.util.module_from_spec(spec)
spec.loader.exec_module(regimes)
p = regimes.profiles(run)
with h5py.File(os.path.join(run, "results.h5"), "r") as h5:
    casing, heat = h5["casing_pressure"][()], h5["heat_rate"][()]
    ends = h5["windows/time_end"][: casing.shape[0]]
    time, servo = h5["timeseries/time"][()], h5["timeseries/servo_pressure"][()]
import json
try:  # the summary's interval; without summary.json every window and row
    summary = json.load(open(os.path.join(run, "summary.json")))
    start, end = summary["summary_from_s"], summary["summary_to_s"]
except OSError:
    start, end = -np.inf, np.inf
keep = (ends >= start - 1e-12) & (ends <= end + 1e-12)
rows = keep if keep.any() else np.ones_like(keep)
in_interval = (time >= start) & (time <= end)
cover = servo[in_interval].mean() if in_interval.any() else servo.mean()
expected = (casing[rows] / cover).mean(axis=0)
if not np.allclose(p["casing"][0], expected, rtol=1e-12, atol=0.0):
    failures.append(f"casing / cover: {p['casing'][0]} against {expected}")
if not abs(p["heat"][0].sum() - 1.0) < 1e-12:
    failures.append(f"the heat shares sum to {p['heat'][0].sum()}, expected 1")
for f in failures:
    print("FAIL", f)
sys.exit(1 if failures else 0)
