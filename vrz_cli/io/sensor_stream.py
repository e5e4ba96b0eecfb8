"""Recorded orientation-sensor streams (CSV, JSON lines), sensor-to-joint maps (TOML) and ground-truth files.

**Stream, CSV** (``.csv``): a header row naming the columns, then one row per
sample; lines starting with ``#`` are comments. Columns, by name, in any
order::

    time,sensor,qw,qx,qy,qz,px,py,pz,valid,calibration
    0,head,1,0,0,0,,,,1,1

* ``time``: seconds, never decreasing; samples with equal times form one frame.
* ``sensor``: the sensor id of the map.
* ``qw qx qy qz``: the sensor's global orientation as a quaternion. The
  columns are named, so the order is explicit: vrz writes **w first**.
  A quaternion of zero, infinite or NaN norm is bad data unless ``valid`` is 0.
  Others are normalised.
* ``px py pz``: optional position in metres (empty when unknown).
* ``valid``: optional, 1 (default) or 0 when the hardware marks the sample
  invalid (then the quaternion may be empty).
* ``calibration``: optional, 1 for the calibration samples (the user in the
  avatar's dresspose); they come before the motion. Without any, the first
  frame is the calibration.

**Stream, JSON lines** (``.jsonl``, ``.ndjson``): one object per line, the
same fields: ``{"time": 0.0167, "sensor": "head", "q_wxyz": [w, x, y, z],
"position": [x, y, z], "valid": true, "calibration": false}``. The
quaternion key says the order: ``q_wxyz`` (w first, what vrz writes) or
``q_xyzw`` (w last); exactly one of them.

**Sensor map** (TOML), by H-Anim joint names::

    [sensors.head]
    joint = "skullbase"          # or a list of alternatives: the first the skeleton has
    vmc = "Head"                 # optional: VMC bone name or tracker serial of this sensor
    dtrack = 3                   # optional: ART DTrack body id (as in the 6d/6di record)
    dropout = 0.011              # optional: fraction of time failing (vrz track simulate)

Several sensors may name one joint (redundant sensors, blended).

**Ground truth** (``<stream stem>.truth.npz`` beside a simulated stream):
numpy arrays ``times`` (F,), ``joint_names``, ``hanim_joints`` (J,),
``world`` and ``local`` (F, J, 4, x y z w), ``translations`` (F, J, 3) metres,
``sensors`` (S,), ``mounting`` (S, 4, x y z w).

Internally quaternions are x, y, z, w (w last) as everywhere in vrz.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.io.atomic import atomic_output
from vrz_cli.io.inputs import read_regular_file, read_toml

__all__ = ["STREAM_SUFFIXES", "SensorSpec", "SensorMap", "SensorStream", "read_sensor_map", "read_stream",
           "write_stream", "write_truth", "read_truth", "truth_path_for"]

STREAM_SUFFIXES = (".csv", ".jsonl", ".ndjson")
MAX_STREAM_BYTES = 1 << 28   # 256 MiB: about 2.5 million samples, over an hour of 8 sensors at 60 Hz
MAX_TRUTH_BYTES = 1 << 30    # a truth holds every joint's rotations: an hour of a 31-joint skeleton is 0.6 GB
MAX_SENSORS = 256
_MAP_KEYS = {"joint", "vmc", "dtrack", "dropout"}
_CSV_COLUMNS = ("time", "sensor", "qw", "qx", "qy", "qz", "px", "py", "pz", "valid", "calibration")
_JSON_KEYS = {"time", "sensor", "q_wxyz", "q_xyzw", "position", "valid", "calibration"}


@dataclass(frozen=True)
class SensorSpec:
    """One sensor of a map: id, H-Anim joint alternatives, live ids, simulated drop-out fraction, map line."""

    id: str
    joints: tuple[str, ...]
    vmc: str | None = None
    dtrack: int | None = None
    dropout: float | None = None
    line: int | None = None


@dataclass(frozen=True)
class SensorMap:
    sensors: tuple[SensorSpec, ...]
    path: Path

    @property
    def ids(self) -> tuple[str, ...]:
        return tuple(sensor.id for sensor in self.sensors)

    def resolve(self, hanim_joints) -> list[int]:
        """Joint index of each sensor in a skeleton with these H-Anim names; UsageError listing what it lacks."""
        index = {name: position for position, name in enumerate(hanim_joints) if name}
        chosen, missing = [], []
        for sensor in self.sensors:
            found = next((index[name] for name in sensor.joints if name in index), None)
            if found is None:
                missing.append(f"{sensor.id} → {' | '.join(sensor.joints)}")
            chosen.append(found)
        if missing:
            raise BadDataError(f"the skeleton lacks the H-Anim joints the sensor map names: {'; '.join(missing)}",
                               where=self.path)
        return chosen


def read_sensor_map(path: str | os.PathLike) -> SensorMap:
    """Read a sensor map (format in the module docstring); BadDataError with file and line for what is wrong."""
    from vrz_cli import hanim

    path = Path(path)
    document, text = read_toml(path, what="sensor map")
    lines = {}
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith("[sensors.") and stripped.endswith("]"):
            lines[stripped[len("[sensors."):-1].strip().strip('"')] = number
    unknown = sorted(set(document) - {"sensors"})
    if unknown:
        raise BadDataError(f"unknown key {unknown[0]!r} in the sensor map (expected [sensors.<id>] tables)", where=path)
    sensors = document.get("sensors")
    if not isinstance(sensors, dict) or not sensors:
        raise BadDataError("the sensor map has no [sensors.<id>] tables", where=path)
    if len(sensors) > MAX_SENSORS:
        raise BadDataError(f"the sensor map has {len(sensors)} sensors, more than the {MAX_SENSORS} accepted", where=path)
    result = []
    for sensor_id, entry in sensors.items():
        line = lines.get(sensor_id)

        def fail(message: str) -> BadDataError:
            return BadDataError(f"sensor {sensor_id!r}: {message}", where=path, line=line)

        if not isinstance(entry, dict):
            raise fail("must be a table")
        extra = sorted(set(entry) - _MAP_KEYS)
        if extra:
            raise fail(f"unknown key {extra[0]!r} (keys: {', '.join(sorted(_MAP_KEYS))})")
        joints = entry.get("joint")
        if isinstance(joints, str):
            joints = [joints]
        if not isinstance(joints, list) or not joints or not all(isinstance(name, str) for name in joints):
            raise fail("joint must be an H-Anim joint name or a list of them")
        for name in joints:
            if not hanim.is_known_joint(name):
                raise fail(f"{name!r} is not an H-Anim joint name")
        vmc = entry.get("vmc")
        if vmc is not None and not isinstance(vmc, str):
            raise fail(f"vmc must be a string, got {vmc!r}")
        dtrack = entry.get("dtrack")
        if dtrack is not None and (isinstance(dtrack, bool) or not isinstance(dtrack, int) or dtrack < 0):
            raise fail(f"dtrack must be a body id ≥ 0, got {dtrack!r}")
        dropout = entry.get("dropout")
        if dropout is not None and (isinstance(dropout, bool) or not isinstance(dropout, (int, float))
                                    or not 0.0 <= dropout < 1.0):
            raise fail(f"dropout must be a fraction in [0, 1), got {dropout!r}")
        result.append(SensorSpec(str(sensor_id), tuple(joints), vmc, dtrack,
                                 None if dropout is None else float(dropout), line))
    for key, what in (("vmc", "VMC name"), ("dtrack", "DTrack id")):
        seen = {}
        for spec in result:
            value = getattr(spec, key)
            if value is not None and value in seen:
                raise BadDataError(f"sensors {seen[value]!r} and {spec.id!r} have the same {what} {value!r}",
                                   where=path, line=spec.line)
            if value is not None:
                seen[value] = spec.id
    return SensorMap(tuple(result), path)


@dataclass(frozen=True, eq=False)
class SensorStream:
    """A recorded stream as frames: ``times`` (F,) s; ``samples`` (F, S, 4, x y z w), identity where not
    ``valid`` (F, S); ``positions`` (F, S, 3) m (NaN unknown) or None; ``calibration`` (S, 4) at
    ``calibration_time``; ``lines`` (F,) the file line of each frame's first sample."""

    times: np.ndarray
    sensor_ids: tuple[str, ...]
    samples: np.ndarray
    valid: np.ndarray
    positions: np.ndarray | None
    calibration: np.ndarray
    calibration_time: float
    lines: np.ndarray
    path: Path


def _number(text, what: str, fail) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        raise fail(f"{what} is not a number: {text!r}") from None


def _flag(value, what: str, fail, default: bool) -> bool:
    if value is None or value == "":
        return default
    if isinstance(value, bool):
        return value
    if value in ("1", 1, "true", "True"):
        return True
    if value in ("0", 0, "false", "False"):
        return False
    raise fail(f"{what} must be 0 or 1, got {value!r}")


def _csv_records(text: str, fail_at):
    reader = csv.reader(io.StringIO(text))
    header = None
    for row in reader:
        line = reader.line_num
        if not row or (row[0].lstrip().startswith("#")):
            continue
        if header is None:
            header = [name.strip() for name in row]
            unknown = [name for name in header if name not in _CSV_COLUMNS]
            if unknown:
                raise fail_at(line, f"unknown column {unknown[0]!r} (columns: {', '.join(_CSV_COLUMNS)})")
            for required in ("time", "sensor", "qw", "qx", "qy", "qz"):
                if required not in header:
                    raise fail_at(line, f"the header lacks the column {required!r}")
            columns = {name: position for position, name in enumerate(header)}
            continue
        if len(row) != len(header):
            raise fail_at(line, f"{len(row)} fields, the header has {len(header)}")

        def field(name):
            position = columns.get(name)
            return None if position is None else row[position].strip()

        yield line, field("time"), field("sensor"), (field("qw"), field("qx"), field("qy"), field("qz")), \
            (field("px"), field("py"), field("pz")), field("valid"), field("calibration")
    if header is None:
        raise fail_at(None, "no header row (time,sensor,qw,qx,qy,qz,…)")


def _json_records(text: str, fail_at):
    for line, raw in enumerate(text.splitlines(), start=1):
        if not raw.strip():
            continue
        try:
            record = json.loads(raw)
        except json.JSONDecodeError as problem:
            raise fail_at(line, f"not JSON: {problem.msg}") from None
        if not isinstance(record, dict):
            raise fail_at(line, "each line must be a JSON object")
        unknown = sorted(set(record) - _JSON_KEYS)
        if unknown:
            raise fail_at(line, f"unknown key {unknown[0]!r}")
        if ("q_wxyz" in record) == ("q_xyzw" in record):
            raise fail_at(line, "give exactly one of q_wxyz (w first) and q_xyzw (w last)")
        if "q_wxyz" in record:
            q = record["q_wxyz"]
            order = (0, 1, 2, 3)
        else:
            q = record["q_xyzw"]
            order = (3, 0, 1, 2)
        if q is None:
            q = [None] * 4
        if not isinstance(q, list) or len(q) != 4:
            raise fail_at(line, f"the quaternion must be a list of 4 numbers, got {q!r}")
        position = record.get("position") or [None, None, None]
        if not isinstance(position, list) or len(position) != 3:
            raise fail_at(line, f"position must be a list of 3 numbers, got {position!r}")
        yield line, record.get("time"), record.get("sensor"), tuple(q[i] for i in order), tuple(position), \
            record.get("valid"), record.get("calibration")


def read_stream(path: str | os.PathLike, sensor_ids, *, max_gap: float = 1.0) -> SensorStream:
    """Read a recorded stream for the sensors ``sensor_ids`` (the map's order).

    BadDataError (file:line) for an unknown sensor id, a quaternion of zero or
    NaN norm on a valid sample, time going backwards, a gap longer than
    ``max_gap`` seconds between frames, a sensor twice in one frame, and for a
    sensor without a calibration sample.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in STREAM_SUFFIXES:
        raise UsageError(f"a sensor stream must be {', '.join(STREAM_SUFFIXES)}, got {path.name!r}")
    if not (math.isfinite(max_gap) and max_gap > 0.0):
        raise UsageError(f"max_gap must be positive, got {max_gap!r}", parameters=("max_gap",))
    raw = read_regular_file(path, what="sensor stream", max_bytes=MAX_STREAM_BYTES)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as problem:
        line = raw[:problem.start].count(b"\n") + 1
        raise BadDataError("the sensor stream is not UTF-8 text", where=path, line=line) from None

    def fail_at(line, message):
        return BadDataError(message, where=path, line=line)

    records = _csv_records(text, fail_at) if suffix == ".csv" else _json_records(text, fail_at)
    index = {sensor: position for position, sensor in enumerate(sensor_ids)}
    count = len(sensor_ids)
    times, lines, quats, valids, positions = [], [], [], [], []
    calibration = [None] * count
    calibration_time = None
    current_time = None
    seen: set = set()
    any_position = False
    motion_started = False
    for line, time_value, sensor, q, p, valid_value, calibration_value in records:
        def fail(message, line=line):
            return fail_at(line, message)

        time = _number(time_value, "time", fail)
        if not math.isfinite(time):
            raise fail(f"time must be finite, got {time_value!r}")
        if sensor not in index:
            raise fail(f"unknown sensor id {sensor!r} (the map has {', '.join(map(repr, sensor_ids))})")
        valid = _flag(valid_value, "valid", fail, True)
        is_calibration = _flag(calibration_value, "calibration", fail, False)
        sample = None
        if valid:
            components = [_number(c, "a quaternion component", fail) if c not in (None, "") else math.nan for c in q]
            w, x, y, z = components
            norm = math.sqrt(w * w + x * x + y * y + z * z)
            if not (math.isfinite(norm) and norm > 1e-9):
                raise fail(f"quaternion {tuple(q)!r} has norm {norm!r}: zero, infinite or NaN (mark the sample valid=0)")
            sample = (x / norm, y / norm, z / norm, w / norm)
        position = None
        if any(c not in (None, "") for c in p):
            position = tuple(_number(c, "a position component", fail) for c in p)
            any_position = True
        if current_time is not None and time < current_time:
            raise fail(f"time {time!r} goes backwards (the previous sample is at {current_time!r})")
        if is_calibration:
            if motion_started:
                raise fail("a calibration sample after the motion started")
            if sample is None:
                raise fail("a calibration sample must be valid")
            calibration[index[sensor]] = sample
            calibration_time = time
            current_time = time
            continue
        motion_started = True
        if current_time is None or time > current_time or not times:
            if times and time - times[-1] > max_gap:
                raise fail(f"a gap of {time - times[-1]:.6g} s between frames, more than max_gap {max_gap:g} s")
            if calibration_time is not None and not times and time <= calibration_time:
                raise fail(f"the first motion frame at {time!r} s is not after the calibration at {calibration_time!r} s")
            times.append(time)
            lines.append(line)
            quats.append([None] * count)
            valids.append([False] * count)
            positions.append([None] * count)
            seen = set()
        current_time = time
        slot = index[sensor]
        if slot in seen:
            raise fail(f"sensor {sensor!r} appears twice in the frame at {time!r} s")
        seen.add(slot)
        quats[-1][slot] = sample
        valids[-1][slot] = sample is not None
        positions[-1][slot] = position
    if not times:
        raise fail_at(None, "the sensor stream has no motion samples")
    frames = len(times)
    samples = np.zeros((frames, count, 4))
    samples[..., 3] = 1.0
    valid = np.array(valids, dtype=bool)
    for frame, row in enumerate(quats):
        for slot, sample in enumerate(row):
            if sample is not None:
                samples[frame, slot] = sample
    position_array = None
    if any_position:
        position_array = np.full((frames, count, 3), np.nan)
        for frame, row in enumerate(positions):
            for slot, value in enumerate(row):
                if value is not None:
                    position_array[frame, slot] = value
    times_array = np.array(times)
    if calibration_time is None:
        # No calibration rows: the first frame is the calibration, the motion the rest.
        missing = [sensor_ids[slot] for slot in range(count) if not valid[0, slot]]
        if missing:
            raise fail_at(lines[0], f"no calibration sample for sensor(s) {', '.join(map(repr, missing))} "
                                    "(the first frame is the calibration when no rows are marked calibration=1)")
        if frames < 2:
            raise fail_at(lines[0], "the sensor stream has only the calibration frame")
        calibration_array = samples[0].copy()
        calibration_time = float(times_array[0])
        samples, valid, times_array, lines = samples[1:], valid[1:], times_array[1:], lines[1:]
        position_array = None if position_array is None else position_array[1:]
    else:
        missing = [sensor_ids[slot] for slot in range(count) if calibration[slot] is None]
        if missing:
            raise fail_at(None, f"no calibration sample for sensor(s) {', '.join(map(repr, missing))}")
        calibration_array = np.array(calibration, dtype=np.float64)
    return SensorStream(times=times_array, sensor_ids=tuple(sensor_ids), samples=samples, valid=valid,
                        positions=position_array, calibration=calibration_array,
                        calibration_time=float(calibration_time), lines=np.array(lines), path=path)


def _format(value: float) -> str:
    return repr(float(value))


def stream_text(suffix: str, times, sensor_ids, samples, valid, calibration, calibration_time: float,
                positions=None) -> str:
    """A stream as text, CSV (w-first columns) or JSON lines (``q_wxyz``); quaternions given x, y, z, w."""
    samples = np.asarray(samples, dtype=np.float64)
    valid = np.asarray(valid, dtype=bool)
    rows = []
    csv_format = suffix == ".csv"
    if csv_format:
        rows.append("# vrz sensor stream: time in s; quaternion w first (qw,qx,qy,qz); position in m; "
                    "valid 0 = marked invalid by the hardware; calibration 1 = the dresspose")
        rows.append("time,sensor,qw,qx,qy,qz,px,py,pz,valid,calibration")

    def emit(time, sensor, q, p, ok, is_calibration):
        if csv_format:
            quaternion = ",".join(_format(c) for c in (q[3], q[0], q[1], q[2])) if ok else ",,,"
            position = ",".join(_format(c) for c in p) if p is not None and np.all(np.isfinite(p)) else ",,"
            rows.append(f"{_format(time)},{sensor},{quaternion},{position},{int(ok)},{int(is_calibration)}")
        else:
            record = {"time": float(time), "sensor": sensor,
                      "q_wxyz": [float(q[3]), float(q[0]), float(q[1]), float(q[2])] if ok else None,
                      "valid": bool(ok)}
            if p is not None and np.all(np.isfinite(p)):
                record["position"] = [float(c) for c in p]
            if is_calibration:
                record["calibration"] = True
            rows.append(json.dumps(record, separators=(",", ":")))

    for slot, sensor in enumerate(sensor_ids):
        emit(calibration_time, sensor, calibration[slot], None, True, True)
    for frame, time in enumerate(np.asarray(times, dtype=np.float64)):
        for slot, sensor in enumerate(sensor_ids):
            emit(time, sensor, samples[frame, slot], None if positions is None else positions[frame, slot],
                 bool(valid[frame, slot]), False)
    return "\n".join(rows) + "\n"


def write_stream(path: str | os.PathLike, times, sensor_ids, samples, valid, calibration, calibration_time: float,
                 positions=None) -> Path:
    """Write a stream atomically, CSV or JSON lines by the suffix of ``path``."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in STREAM_SUFFIXES:
        raise UsageError(f"a sensor stream must be {', '.join(STREAM_SUFFIXES)}, got {path.name!r}")
    text = stream_text(suffix, times, sensor_ids, samples, valid, calibration, calibration_time, positions)
    with atomic_output(path) as temporary:
        temporary.write_text(text, encoding="utf-8")
    return path


def truth_path_for(stream_path: str | os.PathLike) -> Path:
    """``<folder>/<stem>.truth.npz`` beside a stream."""
    stream_path = Path(stream_path)
    return stream_path.with_name(f"{stream_path.stem}.truth.npz")


def write_truth(path: str | os.PathLike, **arrays) -> Path:
    """Write the ground truth arrays (names in the module docstring) atomically as an uncompressed npz."""
    path = Path(path)
    with atomic_output(path) as temporary:
        with open(temporary, "wb") as stream:
            np.savez(stream, **{name: np.asarray(value) for name, value in arrays.items()})
    return path


def read_truth(path: str | os.PathLike) -> dict:
    """The arrays of a ground-truth file; BadDataError if it is not one."""
    path = Path(path)
    raw = read_regular_file(path, what="ground truth file", max_bytes=MAX_TRUTH_BYTES)
    try:
        with np.load(io.BytesIO(raw), allow_pickle=False) as archive:
            result = {name: archive[name] for name in archive.files}
    except (ValueError, OSError, KeyError) as problem:
        raise BadDataError(f"not a ground truth file: {problem}", where=path) from None
    for name in ("times", "hanim_joints", "world"):
        if name not in result:
            raise BadDataError(f"the ground truth file lacks {name!r}", where=path)
    frames = len(result["times"])
    if result["world"].shape != (frames, len(result["hanim_joints"]), 4):
        raise BadDataError("the ground truth's world rotations do not match its times and joints", where=path)
    return result
