#!/usr/bin/python3
"""A run killed with SIGKILL mid-run: its results.h5 opens and holds every completed window, its last
checkpoint restarts, and the continued run ends where the uninterrupted one does.

The scene (configs/tiny_press_long.yaml: 12000 steps, a window every 300, a checkpoint every 1600) runs
with its progress lines piped to the test (every 5 % of the steps, printed after that step's window was
written and flushed). The run is killed

  --when random      (default) right after the first progress line at or past 42 % of the steps (45 %), once a
                     checkpoint exists: an arbitrary point, usually between checkpoints and windows;
  --when checkpoint  by SIGKILL raised in the process right after its 2nd checkpoint is in place
                     (tests/cli/checkpoint_spy.c): the crash straight after a checkpoint.

Checks after the kill: results.h5 opens (h5py; HDF5 C library underneath); it holds at least every window
that ended by the last progress line seen, and its windows, per-window profiles, time series and snapshots
equal the uninterrupted run's first ones bit for bit; the checkpoint parses, is of a multiple of
checkpoint_every and holds the windows closed before it, equal to the reference ones. The continued run
(--restart FOLDER/checkpoint.bin --output FOLDER) exits 0, and its final checkpoint equals the
uninterrupted run's byte for byte.

--exact-results additionally requires the continued run's results.h5 to equal the uninterrupted run's
(every dataset, no duplicated or missing rows, windows or snapshots): what docs/outputs.md promises from
ResultsFile::truncate_after() at a restart.
"""
import os
import signal

from make_reference import reference
from regression_support import (Failure, Test, checkpoint_differences, h5_differences, pressdem_checkpoint,
                                run_until, start, timeseries_in, windows_in)


def scene_int(text, key):
    import re
    return int(re.search(rf"^\s*{key}:\s*(\d+)", text, re.M).group(1))


def compare_prefix(t, what, got, ref):
    """Every array in got equals the first len() rows of the same array in ref."""
    bad = []
    for name, a in got.items():
        r = ref.get(name)
        if r is None or len(a) > len(r) or a.tobytes() != r[:len(a)].tobytes():
            bad.append(name)
    t.check(not bad and got.keys() == ref.keys(), f"{what} equal the uninterrupted run's first rows bit for bit"
                                                  f"{' (differ: ' + ', '.join(bad[:6]) + ')' if bad else ''}")


def body(t):
    import h5py

    scene = t.config(t.args.scene)
    text = open(scene).read()
    total, every, window = scene_int(text, "steps"), scene_int(text, "checkpoint_every"), scene_int(text, "window_steps")
    R = reference(t, scene)
    K = t.path("killed")
    ref_windows = windows_in(os.path.join(R, "results.h5"))
    ref_series = timeseries_in(os.path.join(R, "results.h5"))

    if t.args.when == "random":
        p = start(t, "run", scene, "--output", K)
        rc, seen, out, err = run_until(t, p, total, 0.42, K, signal.SIGKILL)
        t.require(rc == -signal.SIGKILL, f"the run died of SIGKILL (status {rc})")
        reached = seen - 7  # the percentage has one decimal: 0.05 % of the steps
    else:
        rc, out, err = t.run("run", scene, "--quiet", "--output", K, env=t.spy_env(keep=False, signal_at="2:9"))
        t.require(rc == -signal.SIGKILL, f"the run died of SIGKILL right after its 2nd checkpoint (status {rc})")
        reached = 2 * every
    print(f"  the run had reached step {reached} or later")

    h5 = os.path.join(K, "results.h5")
    try:
        with h5py.File(h5, "r") as f:
            names = []
            f.visit(names.append)
        t.check(True, f"results.h5 of the killed run opens ({len(names)} objects)")
    except Exception as e:  # noqa: BLE001
        raise Failure(f"results.h5 of the killed run does not open: {e}") from None
    got_windows = windows_in(h5)
    nw = len(got_windows.get("windows/step_end", []))
    must = int((ref_windows["windows/step_end"] <= reached).sum())
    t.check(nw >= must, f"it holds every window completed by step {reached}: {nw} windows, at least {must} needed")
    compare_prefix(t, f"its {nw} windows and their profiles", got_windows, ref_windows)
    got_series = timeseries_in(h5)
    lengths = {len(v) for v in got_series.values()}
    t.check(len(lengths) == 1, f"its time series all have the same length ({sorted(lengths)})")
    compare_prefix(t, f"its {max(lengths)} time series rows", got_series, ref_series)
    with h5py.File(h5, "r") as f, h5py.File(os.path.join(R, "results.h5"), "r") as g:
        snaps = sorted(f["snapshots"]) if "snapshots" in f else []
        bad = [s for s in snaps if s not in g["snapshots"] or any(
            f[f"snapshots/{s}/{d}"][()].tobytes() != g[f"snapshots/{s}/{d}"][()].tobytes() for d in f[f"snapshots/{s}"])]
        t.check(not bad, f"its {len(snaps)} snapshots equal the uninterrupted run's (differ: {bad})")

    ck = os.path.join(K, "checkpoint.bin")
    t.require(os.path.exists(ck), "the killed run left a checkpoint")
    try:
        c = pressdem_checkpoint.read(ck)
    except pressdem_checkpoint.FormatError as e:
        raise Failure(f"the checkpoint left by the killed run does not parse: {e}") from None
    step = c["step"]
    t.check(step > 0 and step % every == 0 and step <= reached + every,
            f"the checkpoint is a periodic one (step {step}, every {every})")
    cw = [w["step_end"] for w in c["windows"]]
    t.check(cw == list(ref_windows["windows/step_end"][:len(cw)]) and len(cw) == step // window,
            f"it holds the {step // window} windows closed before step {step}")

    rc, out, err = t.run("run", scene, "--quiet", "--restart", ck, "--output", K, env=t.env(1), timeout=300)
    t.require(rc == 0, f"the run continued from the checkpoint of step {step} exits 0 (got {rc}; {err.strip()[-300:]})")
    diffs = checkpoint_differences(os.path.join(R, "checkpoint.bin"), ck)
    t.check(not diffs, f"its final checkpoint equals the uninterrupted run's byte for byte"
                       f"{': ' + '; '.join(diffs[:8]) if diffs else ''}")
    if t.args.exact_results:
        got_windows = windows_in(h5)
        got_series = timeseries_in(h5)
        nw, nr = len(got_windows["windows/step_end"]), len(got_series["step"])
        rw, rr = len(ref_windows["windows/step_end"]), len(ref_series["step"])
        steps = list(got_series["step"])
        dup = sorted({int(s) for s in steps if steps.count(s) > 1})
        missing = sorted(set(int(s) for s in ref_series["step"]) - set(int(s) for s in steps))
        t.check(nw == rw, f"continued results.h5: {nw} windows, the uninterrupted run has {rw}")
        t.check(nr == rr and not dup and not missing,
                f"continued results.h5: {nr} time series rows, the uninterrupted run has {rr}"
                f"{'; steps recorded twice: ' + str(dup[:8]) if dup else ''}"
                f"{'; steps missing: ' + str(missing[:8]) if missing else ''}")
        diffs = h5_differences(os.path.join(R, "results.h5"), h5)
        t.check(not diffs, f"continued results.h5 equals the uninterrupted run's{': ' + '; '.join(diffs[:8]) if diffs else ''}")


if __name__ == "__main__":
    Test("kill", [(("--scene",), {"default": "tiny_press_long.yaml"}), (("--reference",), {"default": ""}),
                  (("--when",), {"choices": ["random", "checkpoint"], "default": "random"}),
                  (("--exact-results",), {"action": "store_true"})]).main(body)
