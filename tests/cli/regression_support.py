"""Shared helpers of the run-level regression tests (tests/cli/test_*.py).

Every test drives the real `pressdem` binary through its command line, in a fresh temporary folder that
is removed when the test passes and kept (its path is printed) when it fails. Exit status: 0 pass,
1 fail, 77 skipped (ctest SKIP_RETURN_CODE).
"""
import argparse
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import pressdem_checkpoint  # noqa: E402

SKIP = 77


class Skip(Exception):
    pass


class Failure(Exception):
    pass


class Test:
    """Argument parsing, work folder, checks collected by name, and the exit status."""

    def __init__(self, name, extra_args=None):
        p = argparse.ArgumentParser(description=name)
        p.add_argument("--pressdem", required=True, help="the pressdem binary")
        p.add_argument("--source", default=os.path.dirname(os.path.dirname(HERE)), help="repository root")
        p.add_argument("--spy", default="", help="libcheckpoint_spy.so (LD_PRELOAD helper)")
        p.add_argument("--full-disk", default="", help="libfull_disk_shim.so (LD_PRELOAD helper)")
        p.add_argument("--threads", type=int, default=1)
        p.add_argument("--keep", action="store_true", help="keep the work folder")
        for args, kwargs in extra_args or []:
            p.add_argument(*args, **kwargs)
        self.args = p.parse_args()
        self.name = name
        self.pressdem = os.path.abspath(self.args.pressdem)
        self.source = os.path.abspath(self.args.source)
        self.threads = self.args.threads
        self.failures = []
        self.notes = []
        self.work = tempfile.mkdtemp(prefix=f"pressdem_{name}_")
        self.t0 = time.monotonic()

    def config(self, name):
        return os.path.join(self.source, "configs", name)

    def path(self, *parts):
        return os.path.join(self.work, *parts)

    def check(self, ok, what):
        if ok:
            print(f"  ok    {what}")
        else:
            print(f"  FAIL  {what}")
            self.failures.append(what)
        return ok

    def require(self, ok, what):
        """A check the rest of the test cannot do without."""
        if not self.check(ok, what):
            raise Failure(what)

    def note(self, text):
        print(f"  note  {text}")
        self.notes.append(text)

    def env(self, threads=None, **extra):
        e = dict(os.environ)
        e["OMP_NUM_THREADS"] = str(threads or self.threads)
        e["OMP_WAIT_POLICY"] = "passive"  # 2 shared cores: idle threads must not spin
        e.pop("LD_PRELOAD", None)
        for k, v in extra.items():
            if v is None:
                e.pop(k, None)
            else:
                e[k] = str(v)
        return e

    def spy_env(self, keep=True, signal_at=None, threads=None):
        if not self.args.spy or not os.path.exists(self.args.spy):
            raise Skip(f"the LD_PRELOAD helper checkpoint_spy ({self.args.spy!r}) was not built")
        # verify_asan_link_order: a sanitizer build of pressdem accepts the preloaded helper
        return self.env(threads, LD_PRELOAD=os.path.abspath(self.args.spy), PRESSDEM_SPY_KEEP=1 if keep else 0,
                        PRESSDEM_SPY_SIGNAL=signal_at,
                        ASAN_OPTIONS=("verify_asan_link_order=0:" + os.environ.get("ASAN_OPTIONS", "")).rstrip(":"))

    def run(self, *args, env=None, cwd=None, timeout=120):
        """Runs pressdem ARGS; returns (status, stdout, stderr)."""
        cmd = [self.pressdem, *args]
        t = time.monotonic()
        p = subprocess.run(cmd, env=env or self.env(), cwd=cwd or self.work, capture_output=True, text=True,
                           errors="replace", timeout=timeout)
        print(f"  ran   pressdem {' '.join(args)}  -> {p.returncode} ({time.monotonic() - t:.2f} s)")
        return p.returncode, p.stdout, p.stderr

    def main(self, body):
        status = 0
        try:
            body(self)
        except Skip as e:
            print(f"SKIP {self.name}: {e}")
            status = SKIP
        except Failure:
            status = 1
        except Exception:  # a crash of the test itself is a failure too
            traceback.print_exc()
            self.failures.append("exception in the test")
            status = 1
        if status == 0 and self.failures:
            status = 1
        elapsed = time.monotonic() - self.t0
        if status == 1:
            print(f"FAIL {self.name} ({elapsed:.1f} s): {len(self.failures)} failed check(s):")
            for f in self.failures:
                print(f"  - {f}")
            print(f"work folder kept: {self.work}")
        else:
            if status == 0:
                print(f"PASS {self.name} ({elapsed:.1f} s)")
            if not self.args.keep:
                shutil.rmtree(self.work, ignore_errors=True)
        sys.exit(status)


# ---- run control -----------------------------------------------------------------------------------

def start(test, *args, env=None, cwd=None):
    """Starts pressdem ARGS with stdout piped (line by line) and stderr to a file; returns the Popen."""
    err = open(test.path(f"stderr_{len(os.listdir(test.work))}.txt"), "w+")
    p = subprocess.Popen([test.pressdem, *args], env=env or test.env(), cwd=cwd or test.work,
                         stdout=subprocess.PIPE, stderr=err, text=True, errors="replace", bufsize=1)
    p.stderr_file = err
    print(f"  start pressdem {' '.join(args)} (pid {p.pid})")
    return p


def progress_step(line, total):
    """Step of a progress line '  40.0 %  t = ...' of a non-terminal run (printed every 5 %), or None."""
    parts = line.split()
    if len(parts) >= 2 and parts[1] == "%":
        try:
            return round(float(parts[0]) / 100.0 * total)
        except ValueError:
            return None
    return None


def run_until(test, proc, total_steps, min_fraction, folder, sig, timeout=120):
    """Reads progress lines until the run has passed min_fraction of its steps and has written a
    checkpoint, then sends sig. Returns (status, last progress step seen, stdout, stderr)."""
    seen = None
    out = []
    deadline = time.monotonic() + timeout
    for line in proc.stdout:
        out.append(line)
        s = progress_step(line, total_steps)
        if s is not None:
            seen = s
            if s >= min_fraction * total_steps and os.path.exists(os.path.join(folder, "checkpoint.bin")):
                proc.send_signal(sig)
                print(f"  sent  {signal.Signals(sig).name} after the progress line at step ~{s}")
                break
        if time.monotonic() > deadline:
            proc.kill()
            raise Failure("the run did not reach the point to interrupt it in time")
    rest, _ = proc.communicate(timeout=timeout)
    out.append(rest or "")
    proc.stderr_file.seek(0)
    err = proc.stderr_file.read()
    proc.stderr_file.close()
    return proc.returncode, seen, "".join(out), err


# ---- files -------------------------------------------------------------------------------------------

def same_bytes(a, b):
    with open(a, "rb") as f, open(b, "rb") as g:
        return f.read() == g.read()


def checkpoint_differences(a, b):
    """[] when the checkpoints are bit-identical, else the names of the differing fields."""
    if same_bytes(a, b):
        return []
    try:
        return pressdem_checkpoint.differences(pressdem_checkpoint.read(a), pressdem_checkpoint.read(b)) or [
            "bytes differ but every parsed field is equal (padding?)"]
    except pressdem_checkpoint.FormatError as e:
        return [f"bytes differ; could not parse: {e}"]


def copy_run_folder(src, dst):
    """Copies a results folder, without the checkpoint copies the spy made (checkpoint.bin.N)."""
    shutil.copytree(src, dst, ignore=lambda d, names: [n for n in names if n.startswith("checkpoint.bin.")])


def h5_contents(path):
    """{object name: description}: datasets as (shape, dtype, raw bytes, attributes), groups as attributes.
    The root is '/'. Attribute values are compared as raw bytes."""
    import h5py
    import numpy as np

    def attrs(obj):
        out = {}
        for k, v in obj.attrs.items():
            out[k] = v.tobytes() if isinstance(v, np.ndarray) else (v if isinstance(v, (bytes, str)) else
                                                                   np.asarray(v).tobytes())
        return out

    out = {}
    with h5py.File(path, "r") as f:
        out["/"] = ("group", attrs(f))

        def visit(name, obj):
            if isinstance(obj, h5py.Dataset):
                out[name] = ("dataset", obj.shape, obj.dtype.str, obj[()].tobytes(), attrs(obj))
            else:
                out[name] = ("group", attrs(obj))

        f.visititems(visit)
    return out


def h5_differences(a, b, ignore_root=("start_time",), skip=lambda name: False):
    """Differences between two results files: objects present in only one, differing shapes, values, attributes."""
    ca, cb = h5_contents(a), h5_contents(b)
    diffs = []
    for name in sorted(set(ca) | set(cb)):
        if skip(name):
            continue
        if name not in ca or name not in cb:
            diffs.append(f"{name}: only in {'the first' if name in ca else 'the second'} file")
            continue
        x, y = ca[name], cb[name]
        ax, ay = dict(x[-1]), dict(y[-1])
        if name == "/":
            for k in ignore_root:
                ax.pop(k, None)
                ay.pop(k, None)
        if x[0] != y[0]:
            diffs.append(f"{name}: a {x[0]} and a {y[0]}")
        elif x[0] == "dataset":
            if x[1] != y[1] or x[2] != y[2]:
                diffs.append(f"{name}: shape/type {x[1]} {x[2]} vs {y[1]} {y[2]}")
            elif x[3] != y[3]:
                diffs.append(f"{name}: values differ")
        if ax != ay:
            diffs.append(f"{name}: attributes differ: {sorted(k for k in set(ax) | set(ay) if ax.get(k) != ay.get(k))}")
    return diffs


def h5_read(path, name):
    import h5py
    with h5py.File(path, "r") as f:
        return f[name][()] if name in f else None


def windows_in(path):
    """Per-window datasets of a results file: {name: array [W, ...]} for /windows/* and the profiles."""
    import h5py
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.maxshape and obj.maxshape[0] is None and (
                    name.startswith("windows/") or len(obj.shape) == 2) and not name.startswith("snapshots/"):
                out[name] = obj[()]
        f.visititems(visit)
    return out


def timeseries_in(path):
    import h5py
    with h5py.File(path, "r") as f:
        return {k: v[()] for k, v in f["timeseries"].items()} if "timeseries" in f else {}


def read_csv_row(path):
    with open(path) as f:
        lines = f.read().splitlines()
    return dict(zip(lines[0].split(","), lines[1].split(",")))


TIMING_COLUMNS = ("wall_seconds", "particle_steps_per_second")


def bits(x):
    return struct.pack("<d", float(x))


def three_ball_scene(name, snapshot_every):
    """A scene of three balls between a floor and a closing lid, 80 steps, a checkpoint every 40:
    small enough to rewrite or fault its files many times in a test."""
    return f"""name: {name}
material: {{density: 1000, normal_stiffness: 5000, shear_stiffness: 4000, friction: 0.3}}
damping: {{model: viscous, coefficient: 0.3}}
gravity: [0, 0, -9.81]
walls:
  - {{name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}}
  - {{name: lid, type: plane, point: [0, 0, 0.02], normal: [0, 0, -1], velocity: [0, 0, -0.1]}}
particles:
  - ball: {{position: [0, 0, 0.0034], radius: 0.0034, velocity: [0.05, 0, 0]}}
  - ball: {{position: [0.0005, 0, 0.01019], radius: 0.0034, velocity: [-0.05, 0, 0], omega: [0, 0, 20]}}
  - ball: {{position: [0, 0.008, 0.0030], radius: 0.0030, velocity: [0, -0.05, 0]}}
time: {{dt_fraction: 0.9, steps: 80}}
measurements: {{window_steps: 10, bin_width: 0.01, z_range: [0.0, 0.02], heat: true, shaft: []}}
output: {{directory: run, record_every: 5, snapshot_every: {snapshot_every}, checkpoint_every: 40, plots: false}}
"""
