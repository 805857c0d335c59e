#!/usr/bin/python3
"""A full disk at any moment ends the run cleanly and keeps the last good checkpoint.

A three-ball scene (written into the work folder: 80 steps, windows of 10, snapshots every 20, a
checkpoint at step 40) runs into a disk that fills up. Every run must end with exit status 0 (it fit)
or 1 with exactly one line on stderr, "pressdem: cannot write FOLDER/FILE: No space left on device",
never a signal or HDF5's diagnostics; no *.tmp file is left in the folder; a checkpoint.bin there is a
good one (it parses, its checksum matches, and its bytes are those of a checkpoint the undisturbed run
wrote), so a previous good checkpoint is never destroyed; and results.h5, where it exists, still opens.

  shim   the LD_PRELOAD helper full_disk_shim fails writes under the folder with ENOSPC after N bytes,
         N swept from 0 to 4 MiB past what the run writes (results.h5 wants room for what
         a flush may write, a few MiB here, before it writes), then with PRESSDEM_FULL_ONLY each file
         written whole (scene.yaml, particles.xdmf, checkpoint.bin, the summaries) failing alone: (a) fresh runs (scene.yaml, the first write of
         results.h5, window flushes, snapshots, the XDMF file, checkpoints, summaries), (b) restarts
         from the checkpoint of step 40 of a run killed right after it (checkpoint_spy), in a copy of
         its folder.
  tmpfs  where mount is allowed (root): a 12 MiB tmpfs filled to leave 0 to 6 MiB free, the same fresh
         runs and restarts into it. Elsewhere this part is skipped with a note; without the shim
         too, the test is skipped (exit 77).
"""
import os
import re
import shutil
import subprocess

from regression_support import Skip, Test, pressdem_checkpoint, same_bytes, three_ball_scene

SCENE = three_ball_scene("tiny_full_disk", snapshot_every=20)


def sweep_points(total, count):
    """count byte limits from 0 to past total: dense at the start (scene.yaml, the file's creation)."""
    points = {0, 1, 100, 1000, 4000, total - 1, total + 1000, total + (4 << 20)}
    points |= {int(total * k / (count - 8)) for k in range(count - 8)}
    return sorted(p for p in points if p >= 0)


def body(t):
    scene = t.path("tiny_full_disk.yaml")
    with open(scene, "w") as f:
        f.write(SCENE)
    shim = os.path.abspath(t.args.full_disk) if t.args.full_disk else ""
    have_shim = bool(shim) and os.path.exists(shim)

    # The undisturbed run keeps its checkpoints (step 40, 80, the end-of-run one); a second one is
    # killed right after its first checkpoint: the folder a restart continues.
    rc, out, err = t.run("run", scene, "--quiet", "--output", t.path("reference"), env=t.spy_env(keep=True))
    t.require(rc == 0, f"the undisturbed run ends (status {rc}: {err.strip()[-200:]})")
    good = {}
    for name in sorted(os.listdir(t.path("reference"))):
        if name.startswith("checkpoint.bin"):
            good[name] = open(t.path("reference", name), "rb").read()
    rc, out, err = t.run("run", scene, "--quiet", "--output", t.path("killed"), env=t.spy_env(keep=False, signal_at="1:9"))
    t.require(rc == -9 and same_bytes(t.path("killed", "checkpoint.bin"), t.path("reference", "checkpoint.bin.1")),
              f"a run killed right after its first checkpoint leaves the checkpoint of step 40 (status {rc})")
    good_bytes = set(good.values())

    def check_outcome(label, folder, rc, err, failures):
        # A restart continues a killed run, whose run.lock is stale: the note that it was taken over
        # (io/folder_lock.cpp) is not an error line.
        lines = [l for l in err.strip().splitlines() if not re.fullmatch(
            rf"pressdem: note: {re.escape(folder)}/run.lock was left by process \d+, .*: taken over", l)]
        problems = []
        if rc == 0:
            if lines:
                problems.append(f"status 0 with stderr {err.strip()[-120:]!r}")
        elif not (rc == 1 and len(lines) == 1 and re.fullmatch(
                rf"pressdem: cannot write {re.escape(folder)}/[\w.]+: No space left on device", lines[0])):
            problems.append(f"status {rc}, stderr {err.strip()[-200:]!r}")
        left = [n for n in os.listdir(folder) if n.endswith(".tmp")]
        if left:
            problems.append(f"left {left}")
        ck = os.path.join(folder, "checkpoint.bin")
        if os.path.exists(ck):
            data = open(ck, "rb").read()
            try:
                pressdem_checkpoint.read(ck)
                if data not in good_bytes:
                    problems.append("checkpoint.bin is none of the undisturbed run's checkpoints")
            except pressdem_checkpoint.FormatError as e:
                problems.append(f"checkpoint.bin damaged: {e}")
        h5 = os.path.join(folder, "results.h5")
        if rc != 0 and os.path.exists(h5) and os.path.getsize(h5) > 0 and "scene.yaml" not in err:
            probe = subprocess.run(["/usr/bin/python3", "-c", "import h5py, sys; f = h5py.File(sys.argv[1], 'r'); "
                                    "[f['timeseries'][k][()] for k in f.get('timeseries', {})]", h5], capture_output=True, text=True)
            if probe.returncode != 0:
                problems.append("results.h5 does not open: " + probe.stderr.strip().splitlines()[-1][-120:])
        if problems:
            failures.append(f"{label}: {'; '.join(problems)}")
        return rc

    def fresh_folder(parent, name, restart):
        folder = os.path.join(parent, name)
        shutil.rmtree(folder, ignore_errors=True)
        if restart:
            shutil.copytree(t.path("killed"), folder)
        else:
            os.makedirs(folder)
        return folder

    def args_for(folder, restart):
        return ["run", scene, "--quiet", "--output", folder] + (
            ["--restart", os.path.join(folder, "checkpoint.bin")] if restart else [])

    if have_shim:
        for restart in (False, True):
            kind = "restart" if restart else "fresh run"
            folder = fresh_folder(t.work, "count", restart)
            count_file = t.path("count.txt")
            rc, out, err = t.run(*args_for(folder, restart), env=t.env(LD_PRELOAD=shim, PRESSDEM_FULL_DIR=folder,
                                                                      PRESSDEM_FULL_COUNT=count_file))
            total = int(open(count_file).read())
            t.require(rc == 0 and total > 100000, f"{kind}: writes {total} bytes when the disk does not fill")
            failures, outcomes = [], {}
            for n in sweep_points(total, 30):
                folder = fresh_folder(t.work, "full", restart)
                rc, out, err = t.run(*args_for(folder, restart),
                                     env=t.env(LD_PRELOAD=shim, PRESSDEM_FULL_DIR=folder, PRESSDEM_FULL_AFTER=n))
                rc = check_outcome(f"{kind}, full after {n} bytes", folder, rc, err, failures)
                what = err.strip().rsplit("/", 1)[-1].split(":")[0] if rc == 1 else "done"
                outcomes[what] = outcomes.get(what, 0) + 1
            t.check(not failures, f"{kind} into a disk full after N bytes (N from 0 to {total} + 4 MiB): one line, "
                                  f"no .tmp, good checkpoint, results.h5 opens; failed at {outcomes} "
                                  f"{failures[:3]}")
            t.check(outcomes.get("done", 0) >= 1 and outcomes.get("results.h5", 0) >= 10,
                    f"{kind}: the sweep stops in results.h5 and also runs to the end ({sorted(outcomes)})")
            # One file at a time fails, whatever room the disk shows: the files written whole.
            failures, outcomes = [], {}
            for only in ("scene.yaml.tmp", "particles.xdmf.tmp", "checkpoint.bin.tmp", "summary.txt.tmp",
                         "summary.json.tmp", "summary_row.csv.tmp"):
                for n in (0, 100):
                    folder = fresh_folder(t.work, "full", restart)
                    rc, out, err = t.run(*args_for(folder, restart), env=t.env(
                        LD_PRELOAD=shim, PRESSDEM_FULL_DIR=folder, PRESSDEM_FULL_AFTER=n, PRESSDEM_FULL_ONLY=only))
                    rc = check_outcome(f"{kind}, {only} full after {n} bytes", folder, rc, err, failures)
                    if rc != 1 or not err.strip().endswith(f"/{only[:-4]}: No space left on device"):
                        failures.append(f"{kind}, {only} full after {n} bytes: status {rc}, {err.strip()[-120:]!r}")
                    if restart and not same_bytes(os.path.join(folder, "checkpoint.bin"), t.path("killed", "checkpoint.bin")) \
                            and only == "checkpoint.bin.tmp":
                        failures.append(f"{kind}, {only} full after {n} bytes: the previous checkpoint changed")
            t.check(not failures, f"{kind}: each file written whole (scene copy, XDMF, checkpoint, summaries) failing "
                                  f"alone ends in status 1 with its one line and keeps the previous checkpoint "
                                  f"{failures[:3]}")
    else:
        t.note(f"the LD_PRELOAD helper full_disk_shim ({t.args.full_disk!r}) was not built: its part is skipped")

    mount_point = t.path("tmpfs")
    os.makedirs(mount_point)
    mounted = os.geteuid() == 0 and subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=12m", "tmpfs", mount_point], capture_output=True).returncode == 0
    if not mounted:
        if not have_shim:
            raise Skip("neither mount (not root or not allowed) nor the full_disk_shim helper is available")
        t.note("mount -t tmpfs is not allowed here: the tmpfs part is skipped")
        return
    try:
        for restart in (False, True):
            kind = "restart" if restart else "fresh run"
            failures, outcomes = [], {}
            for free_kib in (0, 4, 64, 512, 1024, 2048, 3072, 4096, 6144):
                for name in os.listdir(mount_point):
                    entry = os.path.join(mount_point, name)
                    shutil.rmtree(entry) if os.path.isdir(entry) else os.remove(entry)
                folder = fresh_folder(mount_point, "run", restart)
                st = os.statvfs(mount_point)
                room = st.f_bavail * st.f_frsize - free_kib * 1024
                with open(os.path.join(mount_point, "filler"), "wb") as f:
                    f.write(b"\0" * max(room, 0))
                rc, out, err = t.run(*args_for(folder, restart))
                rc = check_outcome(f"{kind}, tmpfs with {free_kib} KiB free", folder, rc, err, failures)
                outcomes[free_kib] = rc
            t.check(not failures, f"{kind} into a full tmpfs: one line, no .tmp, good checkpoint, results.h5 opens "
                                  f"(status by KiB free {outcomes}) {failures[:3]}")
            t.check(0 in outcomes.values() and 1 in outcomes.values(),
                    f"{kind}: the tmpfs levels include failed and finished runs")
    finally:
        subprocess.run(["umount", mount_point])


if __name__ == "__main__":
    Test("full_disk").main(body)
