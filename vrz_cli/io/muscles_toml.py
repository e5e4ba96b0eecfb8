"""Muscle files: action lines attached to any H-Anim humanoid by segment names and offsets (TOML).

A muscle file looks like::

    format = "vrz-muscles"
    version = 1
    axes = "skeleton"          # offsets in the rest pose's skel-space axes, or "joint" (the joint's own frame)

    [defaults]                 # optional; any per-muscle parameter below
    twist_weight = 0.5

    [[muscle]]
    name = "r_vas_lat"
    shape = "fusiform"         # or "fan"
    max_isometric_force = 1871.0      # N
    optimal_fiber_length = 0.084      # m
    tendon_slack_length = 0.157       # m
    points = [                 # origin, via points, insertion
      { segment = "r_thigh", offset = [-0.0424, 0.1958, 0.0047] },
      { segment = "r_calf",  offset = [-0.0353, 0.0330, 0.0398] },
    ]

``segment`` is an H-Anim segment name (``r_thigh``) or joint name
(``r_hip``); the point is bound to the skeleton joint that moves that
segment. ``offset`` is metres from that joint's centre: with
``axes = "skeleton"`` along the skel-space axes of the rest pose (for the
H-Anim default pose: +Y up, +Z forward, +X the humanoid's left), with
``axes = "joint"`` in the joint's local frame. Optional per-muscle (or
``[defaults]``) parameters: ``pennation_angle`` (rad), ``rest_length`` (m),
``stiffness`` (N/m), ``damping`` (N·s/m), ``twist_weight`` ξ in [0, 1],
``width_height_ratio``, ``radius`` (m, belly), ``source`` (text).

:func:`read_muscle_file` checks the file; :func:`bind_muscles` turns it into
the action-line model for one skeleton, and refuses a segment the skeleton
does not have, naming the muscle and the segment.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vrz_cli.errors import BadDataError
from vrz_cli.io.inputs import read_toml

FORMAT = "vrz-muscles"
VERSIONS = (1,)
AXES = ("skeleton", "joint")
SHAPES = ("fusiform", "fan")
MAX_MUSCLES = 10_000
MAX_POINTS = 64

_TOP_KEYS = {"format", "version", "axes", "defaults", "muscle", "description"}
_NUMBER_KEYS = {
    "max_isometric_force": (0.0, None), "optimal_fiber_length": (0.0, None), "tendon_slack_length": (0.0, None),
    "pennation_angle": (0.0, math.pi / 2), "rest_length": (0.0, None), "stiffness": (0.0, None),
    "damping": (0.0, None), "twist_weight": (0.0, 1.0), "width_height_ratio": (0.0, None), "radius": (0.0, None),
}
_TEXT_KEYS = {"shape", "source"}
_MUSCLE_KEYS = {"name", "points"} | set(_NUMBER_KEYS) | _TEXT_KEYS
_POSITIVE = {"width_height_ratio", "radius", "rest_length"}
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class MusclePoint:
    """A path point as written: an H-Anim ``segment`` (or joint) name and an ``offset`` (3,) in metres."""

    segment: str
    offset: tuple[float, float, float]


@dataclass(frozen=True)
class MuscleEntry:
    """One ``[[muscle]]``: its name, points, parameters (only those given, defaults applied) and file line."""

    name: str
    points: tuple[MusclePoint, ...]
    parameters: dict
    line: int | None = None

    def number(self, key: str, default: float | None = None) -> float | None:
        return self.parameters.get(key, default)

    @property
    def shape(self) -> str:
        return self.parameters.get("shape", "fusiform")


@dataclass(frozen=True)
class MuscleFile:
    """A read muscle file: its path, the offsets' ``axes`` and the muscles in file order."""

    path: Path
    axes: str
    muscles: tuple[MuscleEntry, ...]


def _name_lines(text: str) -> dict[str, int]:
    """Line (1-based) of each ``name = "..."`` entry, to point errors at the muscle."""
    lines: dict[str, int] = {}
    for number, line in enumerate(text.splitlines(), start=1):
        found = re.match(r'^\s*name\s*=\s*["\']([^"\']*)["\']', line)
        if found:
            lines.setdefault(found.group(1), number)
    return lines


def _number(value, key: str, where: str, path: Path, line: int | None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(float(value)):
        raise BadDataError(f"{where}: {key} must be a finite number, got {value!r}", where=path, line=line)
    low, high = _NUMBER_KEYS[key]
    value = float(value)
    if value < low or (key in _POSITIVE and value <= 0) or (high is not None and value > high):
        bounds = f"> {low:g}" if key in _POSITIVE else f"≥ {low:g}" + ("" if high is None else f" and ≤ {high:g}")
        raise BadDataError(f"{where}: {key} must be {bounds}, got {value!r}", where=path, line=line)
    return value


def _parameters(table: dict, where: str, path: Path, line: int | None, allowed: set[str]) -> dict:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise BadDataError(f"{where}: unknown key {unknown[0]!r}; known: {', '.join(sorted(allowed))}", where=path, line=line)
    result = {}
    for key, value in table.items():
        if key in _NUMBER_KEYS:
            result[key] = _number(value, key, where, path, line)
        elif key == "shape":
            if value not in SHAPES:
                raise BadDataError(f"{where}: shape must be one of {', '.join(SHAPES)}, got {value!r}", where=path, line=line)
            result[key] = value
        elif key == "source":
            if not isinstance(value, str):
                raise BadDataError(f"{where}: source must be text, got {value!r}", where=path, line=line)
            result[key] = value
    return result


def _points(value, where: str, path: Path, line: int | None) -> tuple[MusclePoint, ...]:
    if not isinstance(value, list) or not 2 <= len(value) <= MAX_POINTS:
        count = len(value) if isinstance(value, list) else value
        raise BadDataError(f"{where}: points must be a list of 2 to {MAX_POINTS} points (origin … insertion), got {count!r}",
                           where=path, line=line)
    points = []
    for index, point in enumerate(value):
        label = f"{where} point {index + 1}"
        if not isinstance(point, dict) or set(point) != {"segment", "offset"}:
            raise BadDataError(f"{label}: must be {{ segment = \"…\", offset = [x, y, z] }}, got {point!r}", where=path, line=line)
        segment, offset = point["segment"], point["offset"]
        if not isinstance(segment, str) or not segment:
            raise BadDataError(f"{label}: segment must be a name, got {segment!r}", where=path, line=line)
        if (not isinstance(offset, list) or len(offset) != 3
                or any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(float(v)) for v in offset)):
            raise BadDataError(f"{label}: offset must be 3 finite numbers (m), got {offset!r}", where=path, line=line)
        points.append(MusclePoint(segment, tuple(float(v) for v in offset)))
    return tuple(points)


def read_muscle_file(path: str | os.PathLike) -> MuscleFile:
    """Read and check a muscle file; every fault is one :class:`BadDataError` naming the file, line and muscle."""
    path = Path(path)
    document, text = read_toml(path, what="muscle file")
    lines = _name_lines(text)
    unknown = sorted(set(document) - _TOP_KEYS)
    if unknown:
        raise BadDataError(f"unknown key {unknown[0]!r}; known: {', '.join(sorted(_TOP_KEYS))}", where=path)
    if document.get("format", FORMAT) != FORMAT:
        raise BadDataError(f"format must be {FORMAT!r}, got {document.get('format')!r}", where=path)
    if document.get("version", 1) not in VERSIONS:
        raise BadDataError(f"unknown muscle file version {document.get('version')!r}; known: {VERSIONS}", where=path)
    axes = document.get("axes", "skeleton")
    if axes not in AXES:
        raise BadDataError(f"axes must be one of {', '.join(AXES)}, got {axes!r}", where=path)
    defaults_table = document.get("defaults", {})
    if not isinstance(defaults_table, dict):
        raise BadDataError("[defaults] must be a table", where=path)
    defaults = _parameters(defaults_table, "[defaults]", path, None, set(_NUMBER_KEYS) | {"shape"})
    entries = document.get("muscle", [])
    if not isinstance(entries, list) or not entries:
        raise BadDataError("the file has no [[muscle]] entries", where=path)
    if len(entries) > MAX_MUSCLES:
        raise BadDataError(f"the file has {len(entries)} muscles, more than {MAX_MUSCLES}", where=path)
    muscles: list[MuscleEntry] = []
    seen: set[str] = set()
    for index, table in enumerate(entries):
        if not isinstance(table, dict):
            raise BadDataError(f"muscle {index + 1} must be a table", where=path)
        name = table.get("name")
        line = lines.get(name) if isinstance(name, str) else None
        if not isinstance(name, str) or not _NAME.match(name):
            raise BadDataError(f"muscle {index + 1}: name must be an identifier (letters, digits, _), got {name!r}",
                               where=path, line=line)
        where = f"muscle {name!r}"
        if name in seen:
            raise BadDataError(f"two muscles are named {name!r}", where=path, line=line)
        seen.add(name)
        parameters = {**defaults, **_parameters({k: v for k, v in table.items() if k not in ("name", "points")},
                                                where, path, line, _MUSCLE_KEYS)}
        if "points" not in table:
            raise BadDataError(f"{where}: has no points", where=path, line=line)
        muscles.append(MuscleEntry(name, _points(table["points"], where, path, line), parameters, line))
    return MuscleFile(path, axes, tuple(muscles))


def segment_joints(hanim_joints, hanim_segments=()) -> dict[str, int]:
    """H-Anim segment and joint name → skeleton joint index, from a skeleton's ``hanim:joints`` (and ``hanim:segments``).

    A segment maps to the joint that moves it (H-Anim tables); an entry of
    ``hanim_segments`` wins over the table.
    """
    from vrz_cli import hanim

    segment_of = {joint.name: joint.segment for joint in hanim.joints(4)}
    for loa in range(4):
        for joint in hanim.joints(loa):
            segment_of.setdefault(joint.name, joint.segment)
    result: dict[str, int] = {}
    for index, name in enumerate(hanim_joints):
        if not name:
            continue
        result.setdefault(str(name), index)
        segment = segment_of.get(str(name))
        if segment:
            result.setdefault(segment, index)
    for index, segment in enumerate(hanim_segments or ()):
        if segment:
            result[str(segment)] = index
    return result


def bind_muscles(muscle_file: MuscleFile, joint_names, hanim_joints, rest_world_rotations: np.ndarray,
                 hanim_segments=()):
    """The :class:`~vrz_cli.core.muscle_path.ActionLineModel` of each muscle, bound to a skeleton.

    ``joint_names`` are the skeleton's joints, ``hanim_joints`` their H-Anim
    names (parallel; empty for none), ``rest_world_rotations`` (J, 4) their
    rest-pose skel-space rotations (x y z w), used to turn ``axes =
    "skeleton"`` offsets into joint-local locations. Returns ``(models,
    entries)``. A segment the skeleton lacks is a :class:`BadDataError` naming
    the muscle and the segment.
    """
    from vrz_cli.core import quat
    from vrz_cli.core.muscle_path import ActionLineModel, PathPoint

    lookup = segment_joints(hanim_joints, hanim_segments)
    for index, name in enumerate(joint_names):
        lookup.setdefault(str(name), index)
    models = []
    for entry in muscle_file.muscles:
        points = []
        for number, point in enumerate(entry.points):
            joint = lookup.get(point.segment)
            if joint is None:
                raise BadDataError(f"muscle {entry.name!r}: segment {point.segment!r} (point {number + 1}) is not a segment "
                                   f"or joint of the skeleton", where=muscle_file.path, line=entry.line)
            offset = np.asarray(point.offset, dtype=np.float64)
            if muscle_file.axes == "skeleton":
                offset = quat.rotate(quat.conjugate(np.asarray(rest_world_rotations[joint], dtype=np.float64)), offset)
            kind = "origin" if number == 0 else ("insertion" if number == len(entry.points) - 1 else f"via{number}")
            points.append(PathPoint(f"{entry.name}_{kind}_pt", str(joint_names[joint]), tuple(float(v) for v in offset)))
        models.append(ActionLineModel(
            entry.name, tuple(points),
            max_isometric_force=entry.number("max_isometric_force", 0.0),
            optimal_fiber_length=entry.number("optimal_fiber_length", 0.0),
            tendon_slack_length=entry.number("tendon_slack_length", 0.0),
            rest_length=entry.number("rest_length"),
            pennation_angle=entry.number("pennation_angle", 0.0),
            muscle_type="vrz-muscles",
        ))
    return tuple(models), muscle_file.muscles
