#!/usr/bin/python3
"""No text of a scene reaches a shell: the plot script is started with an argument vector.

Short runs (300 steps) of configs/tiny_press.yaml with plots on, from an empty working folder, whose
results folder holds shell syntax that would run `touch PWNED_k` (a file in the working folder) if any
part of pressdem passed it through a shell: quotes that close the folder's quoting, $(...), backticks
and `;`. The folder reaches pressdem three ways: the scene's name (default folder results/<name>), its
output.directory, and `run --output`; then `pressdem plot FOLDER` draws the same folder again. Each
run must exit 0, leave its figures (fig3_cover_pressure.png) and plots.log in the folder of that very
name (so the name reached the script intact), and no PWNED_* file may exist anywhere in the working
folder or the repository. The old code started the script through std::system with the folder in
single quotes and ran the injected commands.
"""
import json
import os

from regression_support import Test

STEPS = 300


def scene(t, name, directory=None):
    """tiny_press.yaml with the given name (and output.directory, else the default), plots on, STEPS steps."""
    text = open(t.config("tiny_press.yaml")).read()
    # JSON strings are YAML double-quoted strings: any character is written safely.
    text = text.replace("name: tiny_press\n", f"name: {json.dumps(name, ensure_ascii=False)}\n", 1)
    directory_line = "  directory: results/tiny_press\n"
    assert directory_line in text and "plots: false" in text and "steps: 1400" in text
    if directory is None:
        text = text.replace(directory_line, "", 1)
    else:
        text = text.replace(directory_line, f"  directory: {json.dumps(directory, ensure_ascii=False)}\n", 1)
    return text.replace("plots: false", "plots: true", 1).replace("steps: 1400", f"steps: {STEPS}", 1)


def injected(t):
    found = []
    for root in (t.work, t.source):
        for folder, dirs, files in os.walk(root):
            dirs[:] = [d for d in dirs if d not in (".git", "build")]
            found += [os.path.join(folder, f) for f in files + dirs if f.startswith("PWNED")]
    return found


def body(t):
    cwd = t.path("cwd")
    os.makedirs(cwd)
    runs = [
        # (what, scene name, output.directory or None, --output or None, the folder the results go to)
        ("name", "a'$(touch PWNED_1)'b", None, None, "results/a'$(touch PWNED_1)'b"),
        ("output.directory", "quoted_directory", "results/q'`touch PWNED_2`';touch PWNED_3;'\"$(touch PWNED_4)\"", None,
         "results/q'`touch PWNED_2`';touch PWNED_3;'\"$(touch PWNED_4)\""),
        ("--output", "quoted_output", None, "o';touch PWNED_5;'x$(touch PWNED_6)`touch PWNED_7`",
         "o';touch PWNED_5;'x$(touch PWNED_6)`touch PWNED_7`"),
    ]
    for k, (what, name, directory, output, folder) in enumerate(runs):
        path = t.path(f"scene_{k}.yaml")
        with open(path, "w") as f:
            f.write(scene(t, name, directory))
        args = ["run", path, "--quiet"] + (["--output", output] if output else [])
        rc, out, err = t.run(*args, cwd=cwd)
        t.check(rc == 0, f"{what}: the run exits 0 (got {rc}; {err.strip()[-300:]})")
        results = os.path.join(cwd, folder)
        t.check(os.path.exists(os.path.join(results, "results.h5")), f"{what}: results.h5 is in the folder {folder!r}")
        figure = os.path.join(results, "fig3_cover_pressure.png")
        t.check(os.path.exists(figure) and os.path.exists(os.path.join(results, "plots.log")),
                f"{what}: the plot script got the folder intact (fig3_cover_pressure.png and plots.log there)")
        t.check("plotting failed" not in err, f"{what}: no plotting warning ({err.strip()[-200:]})")
        t.check(not injected(t), f"{what}: no injected command ran (found {injected(t)})")

        if os.path.exists(figure):
            os.remove(figure)
        rc, out, err = t.run("plot", folder, cwd=cwd)
        t.check(rc == 0 and os.path.exists(figure), f"{what}: `pressdem plot` on the folder exits 0 and draws "
                                                    f"fig3_cover_pressure.png again (got {rc}; {err.strip()[-200:]})")
        t.check(not injected(t), f"{what}: `pressdem plot` ran no injected command (found {injected(t)})")


if __name__ == "__main__":
    Test("no_shell").main(body)
