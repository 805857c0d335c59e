"""Reader of pressdem checkpoints (io/checkpoint.cpp, format PRESSDEM-CKPT-6) for the regression tests.

read(path) gives a dict of named fields (numpy arrays or numbers) in file order, and under "_offsets" the
byte range (start, length) of each array field, for tests that alter a checkpoint. The layout mirrors
write_checkpoint(); read() raises FormatError when the checksum (the last 8 bytes: FNV-1a 64 of all bytes
before them) does not match or the file does not parse to its very end, so a change of the format shows
up here as a clear failure rather than as a wrong comparison. with_checksum() re-seals altered bytes.
"""
import struct

import numpy as np

MAGIC = b"PRESSDEM-CKPT-6\0"
CHECKSUM_BYTES = 8
WALL_SLOTS = 6          # core/particle_store.hpp kWallSlots
LEDGER_DOUBLES = 9      # physics/energy_ledger.hpp EnergyLedger
SERVO_DOUBLES = 3       # physics/servo_controller.hpp ServoState
OPTIONAL_INSERTION_TIME = 1  # core/particle_store.hpp OptionalField::insertion_time
OPTIONAL_WALL_EXTRA_HISTORY = 2  # core/particle_store.hpp OptionalField::wall_extra_history
OPTIONAL_MATERIAL = 4  # core/particle_store.hpp OptionalField::material
MAX_EXTRA_HISTORY = 4   # core/particle_store.hpp kMaxExtraHistory
LEDGER_NAMES = ["kinetic_translation", "kinetic_rotation", "spring", "gravity_work", "wall_work", "slip",
                "damping", "initial_mechanical", "scale"]


WALL_SLOT = np.dtype([("key", "<i4"), ("shear", "<f8", (3,))])  # written packed: 28 bytes a slot
PAIR_RECORD = np.dtype([("id_a", "<u4"), ("id_b", "<u4"), ("shear", "<f8", (3,))])


def fnv1a64(data):
    """64-bit FNV-1a of bytes, as io/checkpoint.cpp fnv1a64()."""
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def with_checksum(data):
    """The checkpoint bytes `data` (checksum included) with the checksum recomputed over the rest."""
    body = bytes(data[:-CHECKSUM_BYTES])
    return body + struct.pack("<Q", fnv1a64(body))


def altered(path, out_path, field, change):
    """Writes a copy of checkpoint `path` to out_path with array `field` passed through change(array)
    (same shape and type), e.g. to test that a restart really depends on it."""
    c = read(path)
    start, length = c["_offsets"][field]
    data = bytearray(open(path, "rb").read())
    new = np.ascontiguousarray(change(c[field].copy()), dtype=c[field].dtype)
    assert new.nbytes == length, (field, new.nbytes, length)
    data[start:start + length] = new.tobytes()
    with open(out_path, "wb") as f:
        f.write(with_checksum(data))


class FormatError(Exception):
    pass


class _Reader:
    def __init__(self, data, path):
        self.data, self.pos, self.path = data, 0, path

    def take(self, n):
        if self.pos + n > len(self.data):
            raise FormatError(f"{self.path}: truncated at byte {self.pos} (wanted {n} more)")
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return b

    def u64(self):
        return struct.unpack("<Q", self.take(8))[0]

    def u32(self):
        return struct.unpack("<I", self.take(4))[0]

    def f64(self):
        return struct.unpack("<d", self.take(8))[0]

    def u8(self):
        return self.take(1)[0]

    def count(self):
        n = self.u64()
        if n > len(self.data):
            raise FormatError(f"{self.path}: bad array length {n} at byte {self.pos - 8}")
        return n

    def array(self, dtype, per_item=1):
        n = self.count()
        self.last = (self.pos, n * per_item * np.dtype(dtype).itemsize)
        a = np.frombuffer(self.take(n * per_item * np.dtype(dtype).itemsize), dtype=dtype)
        return a.reshape(n, per_item) if per_item > 1 else a.copy()

    def doubles(self, n):
        return np.frombuffer(self.take(8 * n), dtype="<f8").copy()


def read(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:16] != MAGIC:
        raise FormatError(f"{path}: not a pressdem checkpoint (header {data[:16]!r})")
    if len(data) < 16 + CHECKSUM_BYTES or struct.unpack("<Q", data[-CHECKSUM_BYTES:])[0] != fnv1a64(
            data[:-CHECKSUM_BYTES]):
        raise FormatError(f"{path}: checksum does not match")
    data = data[:-CHECKSUM_BYTES]
    r = _Reader(data, path)
    r.take(16)
    c = {"scene_hash": r.u64()}
    offsets = {}
    c["next_id"] = r.u32()
    c["optional_fields"] = r.u32()
    # The checkpointed fields of core/particle_fields.hpp, in manifest order.
    for name in ("position", "velocity", "omega", "force", "torque"):
        c[name] = r.array("<f8", 3)
        offsets[name] = r.last
    for name in ("radius", "mass", "inv_mass", "inv_inertia"):
        c[name] = r.array("<f8")
        offsets[name] = r.last
    c["id"] = r.array("<u4")
    offsets["id"] = r.last
    n = r.count()
    offsets["wall_history"] = (r.pos, n * WALL_SLOTS * WALL_SLOT.itemsize)
    c["wall_history"] = np.frombuffer(r.take(n * WALL_SLOTS * WALL_SLOT.itemsize),
                                      dtype=WALL_SLOT).reshape(n, WALL_SLOTS).copy()
    if c["optional_fields"] & OPTIONAL_INSERTION_TIME:
        c["insertion_time"] = r.array("<f8")
        offsets["insertion_time"] = r.last
    extra = c["optional_fields"] & OPTIONAL_WALL_EXTRA_HISTORY
    if extra:  # a contact law with extra history: per wall slot, MAX_EXTRA_HISTORY float64
        c["wall_extra_history"] = r.array("<f8", WALL_SLOTS * MAX_EXTRA_HISTORY).reshape(-1, WALL_SLOTS,
                                                                                          MAX_EXTRA_HISTORY)
        offsets["wall_extra_history"] = r.last
    if c["optional_fields"] & OPTIONAL_MATERIAL:  # a scene with several materials: uint32 per ball
        c["material"] = r.array("<u4")
        offsets["material"] = r.last
    n = r.count()
    offsets["pair_history"] = (r.pos, n * PAIR_RECORD.itemsize)
    c["pair_history"] = np.frombuffer(r.take(n * PAIR_RECORD.itemsize), dtype=PAIR_RECORD).copy()
    if extra:  # its width, then that many float64 per contact history record
        c["extra_history"] = r.u32()
        c["pair_extra_history"] = np.array(r.doubles(n * c["extra_history"])).reshape(n, c["extra_history"])
    n = r.count()
    c["wall_motion"] = np.array([r.doubles(8) for _ in range(n)]).reshape(n, 8)  # angle, omega, offset, velocity
    c["wall_work"] = r.array("<f8")
    c["previous_wall_power"] = r.array("<f8")
    c["ledger"] = r.doubles(LEDGER_DOUBLES)
    c["previous_damping_power_forward"] = r.f64()
    c["previous_wall_dashpot_power"] = r.f64()
    c["gravity_potential0"] = r.f64()
    c["step"] = r.u64()
    c["time"] = r.f64()
    c["region_start"] = r.array("<u4")
    offsets["region_start"] = r.last
    c["servos"] = r.array("<f8", SERVO_DOUBLES)
    c["has_measurements"] = r.u8()
    acc = {"steps": r.u64(), "step_begin": r.u64(), "time_begin": r.f64(), "slip_begin": r.f64()}
    for name in ("cover_force", "casing_force", "heat", "sector_force", "sector_heat"):
        acc[name] = r.array("<f8")
    acc["torque"] = r.f64()
    acc["power"] = r.f64()
    c["accumulator"] = acc
    windows = []
    for _ in range(r.count()):
        w = {"step_begin": r.u64(), "step_end": r.u64(), "time_begin": r.f64(), "time_end": r.f64()}
        for name in ("cover_pressure", "casing_pressure", "heat_rate", "sector_pressure", "sector_heat_flux"):
            w[name] = r.array("<f8")
        for name in ("shaft_torque", "shaft_power", "slip_energy", "heat_energy"):
            w[name] = r.f64()
        w["ledger"] = r.doubles(LEDGER_DOUBLES)
        windows.append(w)
    c["windows"] = windows
    c["has_flow"] = r.u8()
    if c["has_flow"]:
        c["flow"] = _read_flow(r)
    c["_offsets"] = offsets
    if r.pos != len(data):
        raise FormatError(f"{path}: {len(data) - r.pos} bytes left after the last window (format changed?)")
    return c


def _read_flow(r):
    """The flow state of a continuous press (io/checkpoint.cpp, write_flow)."""
    f = {"random": r.u64(), "owed_mass": r.f64(), "inserted": r.u64(), "inserted_mass": r.f64(),
         "unplaced_mass": r.f64(), "short_events": r.u64(), "next_radius": r.f64()}
    acc = {"step_begin": r.u64(), "time_begin": r.f64()}
    for name in ("inserted", "discharged", "lost", "samples"):
        acc[name] = r.u64()
    for name in ("inserted_mass", "discharged_mass", "lost_mass", "unplaced_mass"):
        acc[name] = r.f64()
    for name in ("bin_volume", "bin_mass", "bin_momentum", "residence"):
        acc[name] = r.array("<f8")
    f["window"] = acc
    windows = []
    for _ in range(r.count()):
        w = {}
        for name in ("step_begin", "step_end", "inserted", "discharged", "lost", "held", "residence_count"):
            w[name] = r.u64()
        for name in ("time_begin", "time_end", "inserted_mass", "discharged_mass", "lost_mass", "held_mass",
                     "unplaced_mass", "throughput", "residence_mean", "residence_std"):
            w[name] = r.f64()
        for name in ("fill_degree", "axial_velocity", "residence_histogram"):
            w[name] = r.array("<f8")
        windows.append(w)
    f["windows"] = windows
    totals = {}
    for name in ("initial", "inserted", "discharged", "lost"):
        totals[name] = r.u64()
    for name in ("initial_mass", "inserted_mass", "discharged_mass", "lost_mass"):
        totals[name] = r.f64()
    totals["first_fed_id"] = r.u32()
    f["totals"] = totals
    f["previous_event_step"] = r.u64()
    return f


def _same(a, b):
    if isinstance(a, dict):
        return isinstance(b, dict) and all(_same(a[k], b.get(k)) for k in a if not k.startswith("_"))
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.shape == b.shape and a.tobytes() == b.tobytes()
    return struct.pack("<d", a) == struct.pack("<d", b) if isinstance(a, float) else a == b


def differences(a, b, prefix=""):
    """Names of the fields (dotted, windows[k].x) whose bits differ between two read() results."""
    out = []
    if isinstance(a, dict):
        for k in (k for k in a if not k.startswith("_")):
            out += differences(a[k], b.get(k), f"{prefix}.{k}" if prefix else k) if k in b else [f"{prefix}.{k} missing"]
        return out
    if isinstance(a, list):
        if len(a) != len(b):
            return [f"{prefix}: {len(a)} vs {len(b)} items"]
        for k, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, f"{prefix}[{k}]")
        return out
    if not _same(a, b):
        detail = ""
        if isinstance(a, np.ndarray) and a.shape == b.shape and a.dtype.names is None:
            d = np.abs(a.astype(float) - b.astype(float))
            detail = f" (max |diff| {d.max():.3g}, {int(np.count_nonzero(d))} of {d.size} values)"
        elif isinstance(a, np.ndarray):
            detail = f" (shapes {a.shape} vs {b.shape})"
        else:
            detail = f" ({a!r} vs {b!r})"
        out.append(prefix + detail)
    return out
