#!/usr/bin/python3
"""Materials per ball and per wall through the command line (configs/tiny_press_materials.yaml).

`pressdem check` names each material with its ball count (77 seeds of the default material, 132 hull pieces,
no steel ball) and the walls' materials (shaft and worm: steel). A run exits 0 and every snapshot of
results.h5 holds a `material` dataset in id order: ids 0-76 (the first fill block) 0, the others 1, the same in
every snapshot although the balls were re-sorted between them. A restart from the step-700 checkpoint ends
with the uninterrupted run's checkpoint byte for byte (the material field travels in the checkpoint), and a
control restart from that checkpoint with every ball made of the default material ends with other positions
(the run reads the field).
"""
import os
import re

from regression_support import Test, checkpoint_differences, copy_run_folder, h5_read, pressdem_checkpoint, same_bytes


def body(t):
    scene = t.config("tiny_press_materials.yaml")
    rc, out, err = t.run("check", scene)
    t.require(rc == 0, f"check exits 0 (got {rc}; {err.strip()[-200:]})")
    t.check(re.search(r"^\s+materials\s+default \(77 balls\), hull \(132 balls\), steel \(0 balls\)$", out, re.M),
            "check prints the materials with their ball counts")
    t.check(re.search(r"^\s+wall material\s+shaft: steel$", out, re.M) and
            re.search(r"^\s+wall material\s+worm: steel$", out, re.M), "check prints the walls' materials")

    A = t.path("A")
    rc, out, err = t.run("run", scene, "--quiet", "--output", A, env=t.spy_env())
    t.require(rc == 0, f"the run exits 0 (got {rc}; {err.strip()[-300:]})")
    import numpy as np
    results = os.path.join(A, "results.h5")
    for k in range(4):
        name = f"/snapshots/{k:06d}"
        ids, material = h5_read(results, name + "/id"), h5_read(results, name + "/material")
        if ids is None:
            break
        t.require(material is not None, f"snapshot {k} holds a material dataset")
        expected = np.where(ids < 77, 0, 1)
        t.check(np.array_equal(material, expected), f"snapshot {k}: ids 0-76 of material 0, the others 1")
    t.check(k >= 2, f"the run wrote at least 3 snapshots (got {k + 1 if ids is not None else k})")

    kept = sorted(f for f in os.listdir(A) if f.startswith("checkpoint.bin."))
    t.require(len(kept) >= 2, f"the run kept its checkpoints (got {kept})")
    first = os.path.join(A, kept[0])
    t.require(pressdem_checkpoint.read(first)["step"] == 700, "the first checkpoint is of step 700")
    B = t.path("B")
    copy_run_folder(A, B)  # a restart continues its run's results.h5 (what came after step 700 is dropped)
    rc, out, err = t.run("run", scene, "--quiet", "--restart", first, "--output", B)
    t.require(rc == 0, f"the restart from step 700 exits 0 (got {rc}; {err.strip()[-300:]})")
    t.check(same_bytes(os.path.join(A, "checkpoint.bin"), os.path.join(B, "checkpoint.bin")),
            "the restarted run ends with the uninterrupted run's checkpoint, byte for byte "
            f"(differs in {checkpoint_differences(os.path.join(A, 'checkpoint.bin'), os.path.join(B, 'checkpoint.bin'))[:4]})")

    C = t.path("C")
    copy_run_folder(A, C)
    altered = t.path("one_material.bin")
    pressdem_checkpoint.altered(first, altered, "material", lambda m: np.zeros_like(m))
    rc, out, err = t.run("run", scene, "--quiet", "--restart", altered, "--output", C)
    diffs = checkpoint_differences(os.path.join(A, "checkpoint.bin"), os.path.join(C, "checkpoint.bin"))
    t.check(rc == 0 and any(d.startswith("position") for d in diffs),
            f"control: a restart with every ball of the default material ends with other positions (differs in "
            f"{', '.join(d.split(' ')[0] for d in diffs[:6])})")


if __name__ == "__main__":
    Test("materials").main(body)
