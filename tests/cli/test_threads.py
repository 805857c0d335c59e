#!/usr/bin/python3
"""The trajectory does not depend on the thread count (physics/simulation.hpp: every write goes to memory
owned by the loop index, reductions in a fixed order): a scene run with 1 and with 2 OpenMP threads ends
with byte-identical checkpoints and results.h5 files (but for the root attributes threads and start_time).
Scenes: configs/tiny_press.yaml (worm, servo, helicoid sectors, casing and heat bins) and
configs/tiny_box.yaml (planes, random fill, viscous damping).
"""
import os

from regression_support import Test, checkpoint_differences, h5_differences


def body(t):
    for name in ("tiny_press.yaml", "tiny_box.yaml"):
        folders = {}
        for threads in (1, 2):
            folders[threads] = t.path(f"{name[:-5]}_{threads}")
            rc, out, err = t.run("run", t.config(name), "--quiet", "--output", folders[threads], env=t.env(threads))
            t.require(rc == 0 and f"threads            {threads}" in out,
                      f"{name} with {threads} thread(s) exits 0 (got {rc}; {err.strip()[-200:]})")
        diffs = checkpoint_differences(os.path.join(folders[1], "checkpoint.bin"), os.path.join(folders[2], "checkpoint.bin"))
        t.check(not diffs, f"{name}: final checkpoints of 1 and 2 threads equal byte for byte"
                           f"{': ' + '; '.join(diffs[:8]) if diffs else ''}")
        diffs = h5_differences(os.path.join(folders[1], "results.h5"), os.path.join(folders[2], "results.h5"),
                               ignore_root=("start_time", "threads"))
        t.check(not diffs, f"{name}: results.h5 of 1 and 2 threads equal{': ' + '; '.join(diffs[:8]) if diffs else ''}")


if __name__ == "__main__":
    Test("threads").main(body)
