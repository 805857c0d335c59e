#!/usr/bin/python3
"""One run per results folder: FOLDER/run.lock, flock()ed by the run that owns the folder, with its pid.

  concurrent  a run A of configs/tiny_press_long.yaml (12000 steps, one thread) into the folder `busy`;
              after its first progress line A is paused (SIGSTOP: it keeps its lock and its trajectory) and
              a second run of the same scene, a run of tiny_press.yaml and a sweep (output.directory `busy`)
              are started on `busy`: each exits 2 with "pressdem: busy: the results folder is in use by
              another run (pid A, holding busy/run.lock); ..." and the sweep makes no case folder. A goes
              on (SIGCONT), exits 0, and its results.h5 and checkpoint.bin equal those of the undisturbed
              reference run (fixture regression_reference_long; every dataset and attribute but
              start_time); run.lock is gone. On the old code the two runs failed with pages of HDF5
              diagnostics and the sweep ran its cases into `busy`, leaving A's results.h5 unreadable.
  held        run.lock flocked by this test (a live process other than pressdem): a run is refused naming
              this test's pid and leaves the folder as it was; a sweep whose folder is held is refused and
              makes no case folder; a sweep whose case_1 folder is held runs case 0 and reports case 1 with
              exit status 2 and the message in its run.log.
  stale       a run.lock naming a process that no longer exists (nothing holds it) is taken over: the run
              exits 0, says so in one note on stderr, and removes run.lock at its end.
"""
import fcntl
import os
import re
import signal
import subprocess

from make_reference import reference
from regression_support import Test, checkpoint_differences, h5_differences, progress_step, start

SHORT = 300  # steps of the short runs


def in_use(folder, pid):
    return (f"pressdem: {folder}: the results folder is in use by another run (pid {pid}, holding {folder}/run.lock); "
            f"wait for it to end or choose another folder with --output")


def short_scene(t, name, directory, sweep=False):
    text = open(t.config("tiny_sweep.yaml" if sweep else "tiny_press.yaml")).read()
    text = re.sub(r"^  directory: .*$", f"  directory: {directory}", text, count=1, flags=re.M)
    text = text.replace("steps: 1400", f"steps: {SHORT}", 1)
    path = t.path(name)
    with open(path, "w") as f:
        f.write(text)
    return path


def hold(path):
    """Creates path and flocks it from this process, with this process's pid in it, as a run does."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    f = open(path, "w")
    fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    f.write(f"{os.getpid()}\n")
    f.flush()
    return f


def body(t):
    cwd = t.path("cwd")
    os.makedirs(cwd)
    long_scene = t.config("tiny_press_long.yaml")
    R = reference(t, long_scene)

    # concurrent: a second run, another scene and a sweep on the folder of a running run
    sweep_busy = short_scene(t, "sweep_busy.yaml", "busy", sweep=True)
    press = short_scene(t, "press.yaml", "unused")
    a = start(t, "run", long_scene, "--output", "busy", cwd=cwd)
    for line in a.stdout:
        if progress_step(line, 12000) is not None:
            break
    t.require(a.poll() is None, "run A is running after its first progress line")
    lock = os.path.join(cwd, "busy", "run.lock")
    t.check(os.path.exists(lock) and open(lock).read() == f"{a.pid}\n", "busy/run.lock holds run A's pid")
    # Run A is paused (SIGSTOP) while the three try: it keeps its lock and its trajectory, and the test
    # does not depend on how fast the three are refused.
    a.send_signal(signal.SIGSTOP)
    tries = {what: subprocess.Popen([t.pressdem, *args], cwd=cwd, env=t.env(), stdout=subprocess.PIPE,
                                    stderr=subprocess.PIPE, text=True, errors="replace")
             for what, args in (("the same scene", ["run", long_scene, "--quiet", "--output", "busy"]),
                                ("another scene", ["run", press, "--quiet", "--output", "busy"]),
                                ("a sweep", ["sweep", sweep_busy]))}
    for what, p in tries.items():
        out, err = p.communicate(timeout=120)
        t.check(p.returncode == 2 and err.splitlines()[:1] == [in_use("busy", a.pid)],
                f"{what} on the folder in use: exit 2 and the message naming run A's pid "
                f"(got {p.returncode}: {err.strip()[:300]!r})")
    t.check(not any(n.startswith("case_") for n in os.listdir(os.path.join(cwd, "busy"))),
            "the refused sweep made no case folder")
    t.check(a.poll() is None, "run A was still running when the three were refused")
    a.send_signal(signal.SIGCONT)
    a.communicate(timeout=300)
    a.stderr_file.seek(0)
    a_err = a.stderr_file.read()
    t.require(a.returncode == 0, f"run A exits 0 (got {a.returncode}; {a_err.strip()[-300:]})")
    busy = os.path.join(cwd, "busy")
    diffs = h5_differences(os.path.join(busy, "results.h5"), os.path.join(R, "results.h5"))
    t.check(not diffs, f"run A's results.h5 equals the undisturbed run's ({diffs[:5]})")
    diffs = checkpoint_differences(os.path.join(busy, "checkpoint.bin"), os.path.join(R, "checkpoint.bin"))
    t.check(not diffs, f"run A's checkpoint equals the undisturbed run's ({diffs[:5]})")
    t.check(not os.path.exists(os.path.join(busy, "run.lock")), "run A removed run.lock at its end")

    # held by another process
    held = hold(os.path.join(cwd, "held", "run.lock"))
    rc, out, err = t.run("run", press, "--quiet", "--output", "held", cwd=cwd)
    t.check(rc == 2 and err.splitlines()[:1] == [in_use("held", os.getpid())],
            f"a run on a folder another process holds: exit 2 naming its pid (got {rc}: {err.strip()[:300]!r})")
    t.check(os.listdir(os.path.join(cwd, "held")) == ["run.lock"], "the refused run wrote nothing in the folder")
    held.seek(0)
    t.check(open(os.path.join(cwd, "held", "run.lock")).read() == f"{os.getpid()}\n", "run.lock left as it was")
    held.close()

    sweep_held = short_scene(t, "sweep_held.yaml", "sweep_held", sweep=True)
    held = hold(os.path.join(cwd, "sweep_held", "run.lock"))
    rc, out, err = t.run("sweep", sweep_held, cwd=cwd)
    t.check(rc == 2 and err.splitlines()[:1] == [in_use("sweep_held", os.getpid())],
            f"a sweep whose folder is held: exit 2 naming the holder (got {rc}: {err.strip()[:300]!r})")
    t.check(os.listdir(os.path.join(cwd, "sweep_held")) == ["run.lock"], "the refused sweep made no case folder")
    held.close()
    os.remove(os.path.join(cwd, "sweep_held", "run.lock"))

    held = hold(os.path.join(cwd, "sweep_held", "case_1", "run.lock"))
    rc, out, err = t.run("sweep", sweep_held, cwd=cwd, timeout=170)
    status = {k: open(os.path.join(cwd, "sweep_held", f"case_{k}", "exit_status")).read().strip()
              for k in (0, 1) if os.path.exists(os.path.join(cwd, "sweep_held", f"case_{k}", "exit_status"))}
    t.check(rc == 1 and status == {0: "0", 1: "2"},
            f"a sweep with case_1's folder held: case 0 runs (status 0), case 1 is refused (status 2); sweep exit 1 "
            f"(got {rc}, {status})")
    log = open(os.path.join(cwd, "sweep_held", "case_1", "run.log")).read()
    t.check(in_use("sweep_held/case_1", os.getpid()) in log, f"case_1/run.log names the holder ({log.strip()[-300:]!r})")
    t.check(not os.path.exists(os.path.join(cwd, "sweep_held", "run.lock")), "the sweep removed its run.lock at its end")
    held.close()

    # stale: a lock file that no process holds
    os.makedirs(os.path.join(cwd, "stale"))
    with open(os.path.join(cwd, "stale", "run.lock"), "w") as f:
        f.write("4194305\n")  # above Linux's largest pid_max: no such process
    rc, out, err = t.run("run", press, "--quiet", "--output", "stale", cwd=cwd)
    note = ("pressdem: note: stale/run.lock was left by process 4194305, which no longer holds it (it ended without "
            "removing it): taken over")
    t.check(rc == 0 and err.splitlines()[:1] == [note], f"a stale run.lock is taken over with a note (got {rc}: {err.strip()[:300]!r})")
    t.check(os.path.exists(os.path.join(cwd, "stale", "results.h5")) and not os.path.exists(
        os.path.join(cwd, "stale", "run.lock")), "the run wrote its results and removed run.lock at its end")


if __name__ == "__main__":
    Test("folder_lock", [(("--reference",), {"default": ""})]).main(body)
