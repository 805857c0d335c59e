#!/usr/bin/python3
"""ctest fixture: the uninterrupted run of a scene (default configs/tiny_press_long.yaml, one thread) that
the kill and signal tests compare their stopped-and-continued runs with. Writes the results folder given
by --out (replacing it). Each of those tests makes its own reference when run without it."""
import os
import shutil

from regression_support import Test


def make_reference(t, scene, out):
    shutil.rmtree(out, ignore_errors=True)
    rc, _, err = t.run("run", scene, "--quiet", "--output", out, env=t.env(1), timeout=300)
    t.require(rc == 0, f"the reference run of {os.path.basename(scene)} exits 0 (got {rc}; {err.strip()[-300:]})")
    with open(os.path.join(out, "reference_of"), "w") as f:
        f.write(open(scene).read())


def reference(t, scene):
    """The fixture's folder when it is there and was made from this very scene text, else a new one."""
    given = getattr(t.args, "reference", "")
    text = open(scene).read()
    if given and os.path.exists(os.path.join(given, "reference_of")) and open(
            os.path.join(given, "reference_of")).read() == text and os.path.exists(os.path.join(given, "checkpoint.bin")):
        print(f"  using the reference run in {given}")
        return given
    out = t.path("reference")
    make_reference(t, scene, out)
    return out


if __name__ == "__main__":
    def body(t):
        make_reference(t, t.config(t.args.scene), os.path.abspath(t.args.out))

    Test("reference", [(("--scene",), {"default": "tiny_press_long.yaml"}), (("--out",), {"required": True})]).main(body)
