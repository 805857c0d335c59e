#!/usr/bin/python3
"""SIGINT / SIGTERM: the run stops at the end of the step it is in, writes a checkpoint of that step, closes
results.h5 and exits 128 + the signal (130 / 143); continued with --restart it ends exactly where the
uninterrupted run does.

The scene (configs/tiny_press_long.yaml) runs with its progress lines piped to the test; the signal is sent
by the test (os.kill, as Ctrl-C or a batch system would) right after the first progress line at or past
42 % of the steps, so the run is stopped at an arbitrary step K between its periodic checkpoints.

Checks: exit status 130 / 143; stderr names the step K and the checkpoint; checkpoint.bin is of step K (no
checkpoint.bin.tmp left); results.h5 opens and holds exactly the windows that ended by step K and the time
series rows up to step K, equal to the uninterrupted run's bit for bit; the continued run exits 0, its final
checkpoint equals the uninterrupted run's byte for byte, and its results.h5 has the uninterrupted run's
windows and per-window profiles exactly. Its time series equal the uninterrupted run's once the one row the
stopped run records at step K on its way out is set aside (that row is reported when it is off the
record_every grid: an uninterrupted run has no row there).
"""
import os
import re
import signal

from make_reference import reference
from regression_support import (Test, checkpoint_differences, pressdem_checkpoint, run_until, start, timeseries_in,
                                windows_in)


def scene_int(text, key):
    return int(re.search(rf"^\s*{key}:\s*(\d+)", text, re.M).group(1))


def body(t):
    sig = {"INT": signal.SIGINT, "TERM": signal.SIGTERM}[t.args.signal]
    scene = t.config(t.args.scene)
    text = open(scene).read()
    total, record = scene_int(text, "steps"), scene_int(text, "record_every")
    R = reference(t, scene)
    ref_windows = windows_in(os.path.join(R, "results.h5"))
    ref_series = timeseries_in(os.path.join(R, "results.h5"))
    F = t.path("stopped")

    p = start(t, "run", scene, "--output", F, env=t.env(t.threads))
    rc, seen, out, err = run_until(t, p, total, 0.42, F, sig)
    t.require(rc == 128 + sig, f"the run stopped by SIG{t.args.signal} exits {128 + sig} (got {rc}; {err.strip()[-300:]})")
    m = re.search(r"interrupted at step (\d+); checkpoint (\S+); continue with --restart", err)
    t.require(m is not None, f"stderr says where it stopped and names the checkpoint ({err.strip()[-200:]})")
    k = int(m.group(1))
    ck = os.path.join(F, "checkpoint.bin")
    t.check(os.path.samefile(m.group(2), ck), f"the checkpoint named is {ck}")
    t.check(seen - 7 <= k < total, f"it stopped at step {k}, after the progress line at step ~{seen}")
    t.check(not os.path.exists(ck + ".tmp"), "no checkpoint.bin.tmp is left")
    c = pressdem_checkpoint.read(ck)
    t.require(c["step"] == k, f"checkpoint.bin is of step {k} (got {c['step']})")

    h5 = os.path.join(F, "results.h5")
    got_w = windows_in(h5)
    n = int((ref_windows["windows/step_end"] <= k).sum())
    t.check(len(got_w["windows/step_end"]) == n and all(got_w[x].tobytes() == ref_windows[x][:n].tobytes() for x in got_w),
            f"results.h5 holds exactly the {n} windows that ended by step {k}, equal to the uninterrupted run's")
    got_s = timeseries_in(h5)
    rows = int((ref_series["step"] <= k).sum())
    t.check(len(got_s["step"]) == rows and all(got_s[x][:rows].tobytes() == ref_series[x][:rows].tobytes()
                                                for x in got_s),
            f"results.h5 holds the time series rows up to step {k} ({rows}), equal to the uninterrupted run's")

    rc, out, err = t.run("run", scene, "--quiet", "--restart", ck, "--output", F, env=t.env(t.threads), timeout=300)
    t.require(rc == 0, f"the run continued from step {k} exits 0 (got {rc}; {err.strip()[-300:]})")
    diffs = checkpoint_differences(os.path.join(R, "checkpoint.bin"), ck)
    t.check(not diffs, f"its final checkpoint equals the uninterrupted run's byte for byte"
                       f"{': ' + '; '.join(diffs[:8]) if diffs else ''}")
    got_w = windows_in(h5)
    bad = [x for x in ref_windows if x not in got_w or got_w[x].tobytes() != ref_windows[x].tobytes()]
    t.check(not bad, f"the continued results.h5 has the uninterrupted run's windows and profiles exactly (differ: {bad[:6]})")
    got_s = timeseries_in(h5)
    bad = [x for x in ref_series if x not in got_s or got_s[x].tobytes() != ref_series[x].tobytes()]
    t.check(not bad, f"its time series equal the uninterrupted run's exactly (differ: {bad[:6]})")


if __name__ == "__main__":
    Test("signals", [(("--scene",), {"default": "tiny_press_long.yaml"}), (("--reference",), {"default": ""}),
                     (("--signal",), {"choices": ["INT", "TERM"], "default": "INT"})]).main(body)
