#!/usr/bin/python3
"""A strict command line, and JSON/CSV outputs that stay valid whatever the scene's names hold.

  command line  every malformed call (a bad, negative, partial, huge or out-of-range --case, an unknown
                command or option, an option of another command, an option without its value or given
                twice, a stray argument) exits 2 with the exact message naming the option and what was
                expected, run from an empty working folder that stays empty (nothing ran).
  summaries     a short run of configs/tiny_press.yaml named `rapsöl-üß "q" 'x', y` whose outlet cover is
                named `outlet "ö", \\c`: summary.json parses with Python's json module (strict) and holds
                the names exactly; summary_row.csv parses with the csv module into a header and one row of
                the same length, the scene and cover names exact. A scene name with an invalid UTF-8 byte
                (Latin-1 ö) gives U+FFFD in summary.json.
  sweep         configs/tiny_sweep.yaml with that name, sweeping `gravity` over two lists (values that
                hold commas): summary.csv parses into rows as long as its header, the value and scene
                columns exact, and summary.h5's /summary/steps and /summary/particles hold the step and
                particle counts (a name with a comma shifted every column on the old code).
"""
import csv
import json
import os
import re
import shutil

from regression_support import Test, h5_read

NAME = "rapsöl-üß \"q\" 'x', y"
COVER = "outlet \"ö\", \\c"
STEPS = 300


def cli_cases(press, sweep):
    case_k = "a case index (a whole number >= 0)"
    run_options = "--quiet, --restart CHECKPOINT, --case K or --output FOLDER"

    def range_message(value):
        return f"--case: found '{value}', expected a case index from 0 to 1 ({sweep} has 2 sweep cases)"

    return [
        ([], "missing the command, expected run, check, sweep or plot"),
        (["frobnicate", press], "unknown command 'frobnicate', expected run, check, sweep or plot"),
        (["run"], "run: missing the scene file"),
        (["plot"], "plot: missing the results folder"),
        (["run", "--quiet", press], "run: found the option '--quiet' where the scene file goes, expected pressdem "
                                    "run SCENE.yaml [options]"),
        (["run", sweep, "--case", "abc"], f"--case: found 'abc', expected {case_k}"),
        (["run", sweep, "--case", "1x"], f"--case: found '1x', expected {case_k}"),
        (["run", sweep, "--case", "-1"], f"--case: found '-1', expected {case_k}"),
        (["run", sweep, "--case", "+1"], f"--case: found '+1', expected {case_k}"),
        (["run", sweep, "--case", " 1"], f"--case: found ' 1', expected {case_k}"),
        (["run", sweep, "--case", "1.0"], f"--case: found '1.0', expected {case_k}"),
        (["run", sweep, "--case", ""], f"--case: found '', expected {case_k}"),
        (["check", sweep, "--case", "x"], f"--case: found 'x', expected {case_k}"),
        (["run", sweep, "--case", "2"], range_message("2")),
        (["run", sweep, "--case", "99999999999"], range_message("99999999999")),
        (["run", sweep, "--case", "123456789012345678901234567890"], range_message("123456789012345678901234567890")),
        (["check", sweep, "--case", "4294967297"], range_message("4294967297")),
        (["run", sweep, "--case"], f"--case: missing its value, expected {case_k}"),
        (["run", sweep, "--case", "--quiet"], f"--case: missing its value (found the option '--quiet'), expected {case_k}"),
        (["run", press, "--output"], "--output: missing its value, expected a results folder"),
        (["run", press, "--restart"], "--restart: missing its value, expected a checkpoint file"),
        (["run", sweep, "--case", "0", "--case", "1"], "--case: given twice ('0' and '1'), expected it at most once"),
        (["run", press, "--quiet", "--quiet"], "--quiet: given twice, expected it at most once"),
        (["run", press, "--output", "a", "--output", "b"], "--output: given twice ('a' and 'b'), expected it at most once"),
        (["run", press, "--frobnicate"], f"run: unknown option '--frobnicate', expected {run_options}"),
        (["run", press, "-q"], f"run: unknown option '-q', expected {run_options}"),
        (["run", press, "other.yaml"], f"run: unexpected argument 'other.yaml' after the scene file, expected {run_options}"),
        (["check", press, "--output", "x"], "check: unknown option '--output', expected --case K"),
        (["check", press, "--quiet"], "check: unknown option '--quiet', expected --case K"),
        (["sweep", sweep, "--quiet"], "sweep: unknown option '--quiet', expected no options"),
        (["sweep", sweep, "--case", "0"], "sweep: unknown option '--case', expected no options"),
        (["plot", "somewhere", "--sweep"], "plot: unknown option '--sweep', expected no options"),
    ]


def renamed(text, name, cover=None, directory=None):
    """The scene text with this name, the outlet cover renamed, STEPS steps and output.directory set
    (removed when None: the default results/<name>)."""
    text = re.sub(r"^name: .*$", lambda m: f"name: {json.dumps(name, ensure_ascii=False)}", text, count=1, flags=re.M)
    if cover is not None:
        assert text.count("outlet_cover") == 2
        text = text.replace("outlet_cover", json.dumps(cover, ensure_ascii=False))
    text = text.replace("steps: 1400", f"steps: {STEPS}", 1)
    line = "" if directory is None else f"  directory: {directory}\n"
    return re.sub(r"^  directory: .*\n", lambda m: line, text, count=1, flags=re.M)


def yaml_numbers(text):
    """The numbers of a YAML list of numbers, in flow ([a, b]) or block (- a) form."""
    text = text.strip()
    if text.startswith("["):
        return [float(x) for x in text.strip("[]").split(",")]
    return [float(line.lstrip("- ")) for line in text.splitlines()]


def check_summaries(t, folder, name, cover):
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        raw = f.read()
    try:
        summary = json.loads(raw)
    except ValueError as e:
        t.check(False, f"summary.json parses as JSON ({e}; {raw[:120]!r})")
        return
    t.check(summary.get("scene") == name, f"summary.json: scene {summary.get('scene')!r} == {name!r}")
    t.check(cover is None or sorted(summary.get("covers", {})) == sorted(["inlet_cover", cover]),
            f"summary.json: covers {sorted(summary.get('covers', {}))} are inlet_cover and {cover!r}")
    with open(os.path.join(folder, "summary_row.csv"), encoding="utf-8", errors="replace", newline="") as f:
        rows = list(csv.reader(f, strict=True))
    t.check(len(rows) == 2 and len(rows[0]) == len(rows[1]),
            f"summary_row.csv: a header and one row of the same length ({[len(r) for r in rows]})")
    if len(rows) == 2:
        t.check(rows[1][0] == name.encode("utf-8", "surrogateescape").decode("utf-8", "replace"),
                f"summary_row.csv: scene column {rows[1][0]!r}")
        if cover is not None:
            t.check(f"mean_cover_pressure_{cover}_Pa" in rows[0] and f"std_cover_pressure_{cover}_Pa" in rows[0],
                    f"summary_row.csv: the header names the cover {cover!r}")
            t.check(dict(zip(rows[0], rows[1])).get("steps") == str(STEPS), "summary_row.csv: steps column")


def body(t):
    cwd = t.path("cwd")
    os.makedirs(cwd)
    press, sweep = "../press.yaml", "../sweep.yaml"
    press_text = open(t.config("tiny_press.yaml"), encoding="utf-8").read()
    sweep_text = open(t.config("tiny_sweep.yaml"), encoding="utf-8").read()
    with open(t.path("press.yaml"), "w", encoding="utf-8") as f:
        f.write(press_text)
    with open(t.path("sweep.yaml"), "w", encoding="utf-8") as f:
        f.write(sweep_text)

    for args, message in cli_cases(press, sweep):
        rc, out, err = t.run(*args, cwd=cwd)
        first = err.splitlines()[0] if err else ""
        t.check(rc == 2 and first == "pressdem: " + message,
                f"pressdem {' '.join(repr(a) for a in args)}: exit 2 and '{message}' (got {rc}: {first!r})")
        t.check(os.listdir(cwd) == [], f"pressdem {' '.join(args)}: created nothing (found {os.listdir(cwd)})")
        shutil.rmtree(cwd)
        os.makedirs(cwd)
    rc, out, err = t.run("check", sweep, "--case", "01", cwd=cwd)
    t.check(rc == 0 and "scene tiny_sweep_case1 " in out, f"positive control: check --case 01 picks case 1 (got {rc})")

    # summary.json and summary_row.csv of a run whose scene and cover names need escaping
    with open(t.path("named.yaml"), "w", encoding="utf-8") as f:
        f.write(renamed(press_text, NAME, COVER))
    rc, out, err = t.run("run", "../named.yaml", "--quiet", "--output", "named", cwd=cwd)
    t.require(rc == 0, f"the run of {NAME!r} exits 0 (got {rc}; {err.strip()[-300:]})")
    check_summaries(t, os.path.join(cwd, "named"), NAME, COVER)

    latin1 = renamed(press_text, "raps\udcf6l").encode("utf-8", "surrogateescape")  # the byte 0xf6 alone
    with open(t.path("latin1.yaml"), "wb") as f:
        f.write(latin1)
    rc, out, err = t.run("run", "../latin1.yaml", "--quiet", "--output", "latin1", cwd=cwd)
    t.require(rc == 0, f"the run of a name with byte 0xf6 exits 0 (got {rc}; {err.strip()[-300:]})")
    check_summaries(t, os.path.join(cwd, "latin1"), "raps\ufffdl", None)

    # the sweep's summary.csv and summary.h5
    text = renamed(sweep_text, NAME, directory="sweep").replace("key: walls.worm.angular_velocity", "key: gravity", 1)
    values = "values: [6.283185307179586, 12.566370614359172]"
    assert values in text
    text = text.replace(values, "values: [[0, -9.81, 0], [0, -4.9, 0.5]]", 1)
    with open(t.path("named_sweep.yaml"), "w", encoding="utf-8") as f:
        f.write(text)
    rc, out, err = t.run("sweep", "../named_sweep.yaml", cwd=cwd, timeout=170)
    t.require(rc == 0, f"the sweep exits 0 (got {rc}; {err.strip()[-300:]})")
    with open(os.path.join(cwd, "sweep", "summary.csv"), encoding="utf-8", newline="") as f:
        rows = list(csv.reader(f, strict=True))
    t.check(len(rows) == 3 and all(len(r) == len(rows[0]) for r in rows),
            f"summary.csv: a header and two rows of its length ({[len(r) for r in rows]})")
    if len(rows) == 3:
        table = [dict(zip(rows[0], r)) for r in rows[1:]]
        for k, want in enumerate(([0, -9.81, 0], [0, -4.9, 0.5])):
            got = table[k].get("value", "")
            t.check(yaml_numbers(got) == want,
                    f"summary.csv case {k}: value {got!r} is {want}")
            t.check(table[k].get("scene") == f"{NAME}_case{k}" and table[k].get("key") == "gravity",
                    f"summary.csv case {k}: scene {table[k].get('scene')!r}, key {table[k].get('key')!r}")
    steps = h5_read(os.path.join(cwd, "sweep", "summary.h5"), "summary/steps")
    particles = h5_read(os.path.join(cwd, "sweep", "summary.h5"), "summary/particles")
    t.check(steps is not None and list(steps) == [STEPS, STEPS], f"summary.h5 /summary/steps = {STEPS} twice ({steps})")
    t.check(particles is not None and list(particles) == [310, 310],
            f"summary.h5 /summary/particles = 310 twice ({particles})")


if __name__ == "__main__":
    Test("cli_strict").main(body)
