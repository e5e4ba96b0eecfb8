"""Muscles as action lines: the data model and the path geometry, vectorised over frames × muscles.

Spaces and units
----------------
* A path point is bound to a **segment**: the name of a joint of the asset's
  skeleton (``Skeleton.joints`` last path component). Its ``location`` is in
  metres in that joint's frame (the frame whose skel-space transform the
  skeleton animation gives; for an asset imported from OpenSim it is the
  OpenSim body frame).
* Joint transforms come in as ``joint_world``: (F, J, 4, 4) float64
  column-vector matrices (``p_world = M @ [p, 1]``), joint j of
  :attr:`Musculature.joint_names` at frame f, translations in metres. "World"
  is skel space (the skeleton's own frame); lengths do not depend on it.
* Frames are the clip's time samples in order; the geometry has no notion of
  time (velocities are the caller's finite differences over its time codes).
* Lengths are metres; forces Newtons; angles radians.

Point kinds (OpenSim semantics)
-------------------------------
* ``fixed``: ``location`` in the segment frame.
* ``conditional``: like fixed, but part of the path only while ``coordinate``
  lies in ``active_range`` (inclusive), OpenSim's ``ConditionalPathPoint``.
* ``moving``: ``location[i] = evaluate(moving_functions[i], value of
  moving_coordinates[i])``, OpenSim's ``MovingPathPoint`` (``location`` holds
  the value at the default pose, for display only).

Coordinate values (radians or metres) are passed as a mapping name -> (F,)
array; :func:`coordinates_from_transforms` recovers hinge coordinates from the
joint transforms when a clip only has joint rotations.

Wrapping: a muscle's :class:`PathWrap` entries name :class:`WrapObject`
prims; see :mod:`vrz_cli.core.muscle_wrap_path` for the method.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from vrz_cli.core.muscle_wrap_path import wrapped_lengths
from vrz_cli.core.osim_functions import Function, evaluate

POINT_KINDS = ("fixed", "conditional", "moving")
WRAP_KINDS = ("cylinder", "ellipsoid", "sphere", "torus")
WRAP_QUADRANTS = ("all", "+x", "-x", "+y", "-y", "+z", "-z")

Vector3 = tuple[float, float, float]


class MusclePathError(ValueError):
    """Bad muscle data or degenerate geometry; the message names the muscle (and the frame or segment)."""


@dataclass(frozen=True)
class PathPoint:
    """One point of an action line (origin, via point or insertion); see the module docstring for kinds."""

    name: str
    segment: str
    location: Vector3
    kind: str = "fixed"
    # conditional: the coordinate and its inclusive active range (radians or metres)
    coordinate: str = ""
    active_range: tuple[float, float] | None = None
    # moving: one coordinate name and one function per axis x, y, z
    moving_coordinates: tuple[str, ...] = ()
    moving_functions: tuple[Function, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in POINT_KINDS:
            raise MusclePathError(f"path point {self.name!r}: unknown kind {self.kind!r}; known: {', '.join(POINT_KINDS)}")
        if self.kind == "conditional" and (not self.coordinate or self.active_range is None):
            raise MusclePathError(f"conditional path point {self.name!r} needs a coordinate and an active range")
        if self.kind == "moving" and (len(self.moving_coordinates) != 3 or len(self.moving_functions) != 3):
            raise MusclePathError(f"moving path point {self.name!r} needs 3 coordinates and 3 functions (x, y, z)")


@dataclass(frozen=True)
class WrapObject:
    """A surface muscles wrap over, fixed in a segment frame.

    ``translation`` (metres) and ``rotation`` (body-fixed X-Y-Z Euler angles,
    radians, OpenSim's ``xyz_body_rotation``) place the object's own frame in
    the segment frame. Cylinders and tori have their axis along the object's
    z; ``radius`` (cylinder, sphere), ``length`` (cylinder), ``dimensions``
    (ellipsoid semi-axes), ``inner_radius``/``outer_radius`` (torus), metres.
    ``quadrant`` restricts wrapping to one side (e.g. ``"-y"``) or ``"all"``.
    """

    name: str
    segment: str
    kind: str
    translation: Vector3 = (0.0, 0.0, 0.0)
    rotation: Vector3 = (0.0, 0.0, 0.0)
    radius: float = 0.0
    length: float = 0.0
    dimensions: Vector3 = (0.0, 0.0, 0.0)
    inner_radius: float = 0.0
    outer_radius: float = 0.0
    quadrant: str = "all"
    active: bool = True

    def __post_init__(self) -> None:
        if self.kind not in WRAP_KINDS:
            raise MusclePathError(f"wrap object {self.name!r}: unknown kind {self.kind!r}; known: {', '.join(WRAP_KINDS)}")
        if self.quadrant not in WRAP_QUADRANTS:
            raise MusclePathError(f"wrap object {self.name!r}: unknown quadrant {self.quadrant!r}")


@dataclass(frozen=True)
class PathWrap:
    """A muscle's use of a wrap object: its name, the method (OpenSim's ``hybrid``/``midpoint``/``axial``,
    kept for the record) and the 1-based point range it applies to (``(-1, -1)``: the whole path)."""

    wrap_object: str
    method: str = "hybrid"
    range: tuple[int, int] = (-1, -1)


@dataclass(frozen=True)
class ActionLineModel:
    """A muscle: its path and its parameters.

    ``max_isometric_force`` N; ``optimal_fiber_length``, ``tendon_slack_length``
    and ``rest_length`` metres (``rest_length`` None: the caller uses the path
    length at the rest pose); ``pennation_angle`` radians at optimal fibre
    length; ``muscle_type`` the source class (e.g. ``Thelen2003Muscle``).
    """

    name: str
    points: tuple[PathPoint, ...]
    max_isometric_force: float = 0.0
    optimal_fiber_length: float = 0.0
    tendon_slack_length: float = 0.0
    rest_length: float | None = None
    wraps: tuple[PathWrap, ...] = ()
    pennation_angle: float = 0.0
    muscle_type: str = ""

    def __post_init__(self) -> None:
        if len(self.points) < 2:
            raise MusclePathError(f"muscle {self.name!r} needs at least an origin and an insertion, "
                                  f"got {len(self.points)} path point(s)")

    @property
    def segments(self) -> tuple[str, ...]:
        return tuple(point.segment for point in self.points)


@dataclass(frozen=True)
class Coordinate:
    """A generalised coordinate of the source model, kept so conditional/moving points can be evaluated.

    ``segment`` is the joint whose local motion the coordinate drives, with its
    ``parent`` joint. For ``kind == "rotational"`` hinges, the coordinate is
    recovered from joint transforms as ``(twist - intercept) / slope``, where
    twist is the rotation about ``axis`` (unit, in the joint's parent-side
    frame) of ``parent_frame.T @ R_parent.T @ R_child @ child_frame``, with
    ``parent_frame``/``child_frame`` the row-major 3×3 rotations of the joint's
    offset frames in the parent and child segments. For a joint with three
    orthogonal rotation axes (a hip), ``joint_axes`` holds them (row-major,
    in their body-fixed order) and ``axis_index`` says which one this
    coordinate turns: its angle comes from the Euler decomposition of the
    relative rotation instead of the twist. ``range`` and ``default`` in
    radians (rotational) or metres (translational).
    """

    name: str
    segment: str
    parent: str = ""
    kind: str = "rotational"
    axis: Vector3 = (0.0, 0.0, 1.0)
    slope: float = 1.0
    intercept: float = 0.0
    parent_frame: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    child_frame: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
    range: tuple[float, float] = (-np.pi, np.pi)
    default: float = 0.0
    joint_axes: tuple[float, ...] = ()
    axis_index: int = 0


@dataclass(frozen=True)
class Musculature:
    """All muscles of an asset: the joint order of ``joint_world`` arrays, the action lines, wrap objects
    and the source coordinates that conditional/moving points depend on."""

    joint_names: tuple[str, ...]
    action_lines: tuple[ActionLineModel, ...]
    wrap_objects: tuple[WrapObject, ...] = ()
    coordinates: tuple[Coordinate, ...] = ()
    _index: dict = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_index", {name: i for i, name in enumerate(self.joint_names)})
        validate_musculature(self)

    @property
    def muscle_names(self) -> tuple[str, ...]:
        return tuple(line.name for line in self.action_lines)

    def joint_index(self, segment: str) -> int:
        return self._index[segment]

    def wrap_object(self, name: str) -> WrapObject:
        for wrap in self.wrap_objects:
            if wrap.name == name:
                return wrap
        raise KeyError(name)

    @property
    def needs_coordinates(self) -> tuple[str, ...]:
        """Names of the coordinates conditional and moving points read (sorted)."""
        names = set()
        for line in self.action_lines:
            for point in line.points:
                if point.kind == "conditional":
                    names.add(point.coordinate)
                elif point.kind == "moving":
                    names.update(point.moving_coordinates)
        return tuple(sorted(names))


def validate_musculature(musculature: Musculature) -> None:
    """Raise :class:`MusclePathError` naming the muscle and segment/wrap object when one is missing."""
    joints = set(musculature.joint_names)
    wraps = {wrap.name for wrap in musculature.wrap_objects}
    for wrap in musculature.wrap_objects:
        if wrap.segment not in joints:
            raise MusclePathError(f"wrap object {wrap.name!r} is attached to {wrap.segment!r}, "
                                  f"which is not a joint of the skeleton")
    seen = set()
    for line in musculature.action_lines:
        if line.name in seen:
            raise MusclePathError(f"two muscles are named {line.name!r}")
        seen.add(line.name)
        for point in line.points:
            if point.segment not in joints:
                raise MusclePathError(f"muscle {line.name!r}: path point {point.name!r} is attached to "
                                      f"{point.segment!r}, which is not a joint of the skeleton")
        for wrap in line.wraps:
            if wrap.wrap_object not in wraps:
                raise MusclePathError(f"muscle {line.name!r} wraps over {wrap.wrap_object!r}, "
                                      f"which is not a wrap object of the model")


# --------------------------------------------------------------------------- geometry


@dataclass(frozen=True, eq=False)
class _Layout:
    """Index arrays over all path points of all muscles, flattened in muscle order."""

    segment: np.ndarray  # (P,) joint index of each point
    location: np.ndarray  # (P, 3) metres, segment frame
    start: np.ndarray  # (M,) index of each muscle's first point
    count: np.ndarray  # (M,) points per muscle
    moving: tuple  # indices of moving points
    conditional: tuple  # indices of conditional points
    points: tuple  # the PathPoint objects, flattened
    homogeneous: np.ndarray  # (J·4, P): column p holds [location, 1] in the rows of its joint
    simple: np.ndarray  # (M,) muscles of fixed points only and no wrapping
    segments: np.ndarray  # (J·4, S): column per segment of the simple muscles between two joints, end minus start
    varying: np.ndarray  # (simple,) simple muscles with at least one segment between two joints
    segment_start: np.ndarray  # (varying.sum(),) first column of each of those in ``segments``
    constant: np.ndarray  # (simple,) metres: the summed segments between points on one joint (rigid, so fixed)
    end_groups: tuple  # per joint holding simple muscles' first or last points (see _layout)


_LAYOUTS: dict[int, tuple[Musculature, _Layout]] = {}


def _layout(musculature: Musculature) -> _Layout:
    cached = _LAYOUTS.get(id(musculature))
    if cached is not None and cached[0] is musculature:
        return cached[1]
    points = tuple(point for line in musculature.action_lines for point in line.points)
    count = np.array([len(line.points) for line in musculature.action_lines], dtype=np.int64)
    start = np.concatenate([[0], np.cumsum(count)[:-1]]).astype(np.int64) if len(count) else np.zeros(0, np.int64)
    segment = np.array([musculature.joint_index(p.segment) for p in points], dtype=np.int64)
    location = np.array([p.location for p in points], dtype=np.float64).reshape(-1, 3)
    joints = len(musculature.joint_names)
    homogeneous = np.zeros((joints * 4, len(points)))
    for axis in range(3):
        homogeneous[segment * 4 + axis, np.arange(len(points))] = location[:, axis]
    homogeneous[segment * 4 + 3, np.arange(len(points))] = 1.0
    simple = np.array([not line.wraps and all(p.kind == "fixed" for p in line.points)
                       for line in musculature.action_lines], dtype=bool)
    # a segment between two points on one joint keeps its length; only those between joints vary with the pose
    columns, owners = [], []
    constant = np.zeros(int(simple.sum()))
    for index, m in enumerate(np.flatnonzero(simple)):
        s = int(start[m])
        for k in range(s, s + int(count[m]) - 1):
            if segment[k] == segment[k + 1]:
                constant[index] += float(np.linalg.norm(location[k + 1] - location[k]))
            else:
                columns.append(homogeneous[:, k + 1] - homogeneous[:, k])
                owners.append(index)
    per_muscle = np.bincount(np.asarray(owners, dtype=np.int64), minlength=len(constant))
    varying = per_muscle > 0
    segment_start = (np.cumsum(per_muscle) - per_muscle)[varying]
    # the simple muscles' first and last points, grouped by joint: (joint, muscles whose origin is on it,
    # muscles whose insertion is, [location, 1] of those origins then insertions)
    simple_muscles = np.flatnonzero(simple)
    firsts, lasts = start[simple_muscles], (start + count - 1)[simple_muscles]
    end_groups = []
    for j in np.unique(np.concatenate([segment[firsts], segment[lasts]])):
        on_first, on_last = segment[firsts] == j, segment[lasts] == j
        points_here = np.concatenate([firsts[on_first], lasts[on_last]])
        end_groups.append((int(j), simple_muscles[on_first], simple_muscles[on_last],
                           np.concatenate([location[points_here], np.ones((len(points_here), 1))], axis=1).T))
    end_groups = tuple(end_groups)
    layout = _Layout(
        segment=segment, location=location, start=start, count=count,
        moving=tuple(i for i, p in enumerate(points) if p.kind == "moving"),
        conditional=tuple(i for i, p in enumerate(points) if p.kind == "conditional"),
        points=points, homogeneous=homogeneous, simple=simple,
        segments=np.array(columns).T.reshape(joints * 4, -1) if columns else np.zeros((joints * 4, 0)),
        varying=varying, segment_start=segment_start, constant=constant, end_groups=end_groups,
    )
    if len(_LAYOUTS) > 64:
        _LAYOUTS.clear()
    _LAYOUTS[id(musculature)] = (musculature, layout)
    return layout


def muscle_point_slices(musculature: Musculature) -> tuple[slice, ...]:
    """For each muscle, the slice of its points in the flattened point axis of :func:`world_path_points`."""
    layout = _layout(musculature)
    return tuple(slice(int(s), int(s + c)) for s, c in zip(layout.start, layout.count))


def _check_joint_world(musculature: Musculature, joint_world) -> np.ndarray:
    joint_world = np.asarray(joint_world, dtype=np.float64)
    if joint_world.ndim == 3:
        joint_world = joint_world[None]
    if joint_world.ndim != 4 or joint_world.shape[1:] != (len(musculature.joint_names), 4, 4):
        raise MusclePathError(f"joint_world must be (frames, {len(musculature.joint_names)}, 4, 4), "
                              f"got {joint_world.shape!r}")
    return joint_world


def _coordinate_values(musculature: Musculature, coordinates, frames: int) -> dict[str, np.ndarray]:
    needed = musculature.needs_coordinates
    coordinates = {} if coordinates is None else coordinates
    missing = [name for name in needed if name not in coordinates]
    if missing:
        raise MusclePathError(f"coordinates {', '.join(map(repr, missing))} are needed by conditional or "
                              f"moving path points but were not given (see coordinates_from_transforms)")
    values = {}
    for name in needed:
        value = np.broadcast_to(np.asarray(coordinates[name], dtype=np.float64), (frames,))
        values[name] = value
    return values


def point_locations(musculature: Musculature, coordinates: Mapping[str, np.ndarray] | None = None,
                    frames: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Segment-frame locations (F, P, 3) metres and active flags (F, P) of all points, given coordinate values (F,)."""
    layout = _layout(musculature)
    values = _coordinate_values(musculature, coordinates, frames)
    location = np.broadcast_to(layout.location, (frames, *layout.location.shape)).copy()
    active = np.ones((frames, len(layout.points)), dtype=bool)
    for i in layout.moving:
        point = layout.points[i]
        for axis in range(3):
            location[:, i, axis] = evaluate(point.moving_functions[axis], values[point.moving_coordinates[axis]])
    for i in layout.conditional:
        point = layout.points[i]
        low, high = point.active_range
        value = values[point.coordinate]
        active[:, i] = (value >= low) & (value <= high)
    return location, active


def world_path_points(musculature: Musculature, joint_world, coordinates: Mapping[str, np.ndarray] | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """World (skel-space) positions (F, P, 3) metres and active flags (F, P) of every path point.

    The point axis is all muscles' points in order (:func:`muscle_point_slices`).
    Inactive conditional points keep their position but are not part of the path.
    """
    joint_world = _check_joint_world(musculature, joint_world)
    world, active = _world_points(musculature, joint_world, coordinates)
    return np.ascontiguousarray(np.swapaxes(world, 1, 2)), active


def _world_points(musculature: Musculature, joint_world: np.ndarray, coordinates) -> tuple[np.ndarray, np.ndarray]:
    """World positions as (F, 3, P) (coordinate-major, so per-axis work is contiguous) and active flags (F, P)."""
    frames = joint_world.shape[0]
    layout = _layout(musculature)
    values = _coordinate_values(musculature, coordinates, frames)
    # one (F·3, J·4) × (J·4, P) product: every point through its joint's transform at once
    world = (_stacked(joint_world) @ layout.homogeneous).reshape(frames, 3, len(layout.points))
    moving = layout.moving
    for i in moving:
        point = layout.points[i]
        location = np.stack([evaluate(point.moving_functions[axis], values[point.moving_coordinates[axis]])
                             for axis in range(3)], axis=-1)
        joint = layout.segment[i]
        world[:, :, i] = np.einsum("fij,fj->fi", joint_world[:, joint, :3, :3], location) + joint_world[:, joint, :3, 3]
    active = np.ones((frames, len(layout.points)), dtype=bool)
    for i in layout.conditional:
        point = layout.points[i]
        low, high = point.active_range
        value = values[point.coordinate]
        active[:, i] = (value >= low) & (value <= high)
    return world, active


_PARTS: dict[int, tuple[Musculature, Musculature]] = {}


def _complex_part(musculature: Musculature, layout: _Layout) -> Musculature:
    """The muscles of ``musculature`` that are not simple (cached with the layout)."""
    cached = _PARTS.get(id(musculature))
    if cached is not None and cached[0] is musculature:
        return cached[1]
    lines = tuple(line for line, simple in zip(musculature.action_lines, layout.simple) if not simple)
    part = Musculature(musculature.joint_names, lines, musculature.wrap_objects, musculature.coordinates)
    if len(_PARTS) > 64:
        _PARTS.clear()
    _PARTS[id(musculature)] = (musculature, part)
    return part


def _stacked(joint_world: np.ndarray) -> np.ndarray:
    """(F·3, J·4): row (f, i) holds the i-th rows of every joint's 3×4 transform at frame f."""
    frames, joints = joint_world.shape[:2]
    return np.ascontiguousarray(np.swapaxes(joint_world[:, :, :3, :], 1, 2)).reshape(frames * 3, joints * 4)


def _fill_inactive(world: np.ndarray, active: np.ndarray, layout: _Layout) -> None:
    """Move, in place, each inactive point of ``world`` (F, 3, P) onto the previous active point of its muscle
    (the next one at the start), so the polyline through all points has the length of the one through the active."""
    if not layout.conditional:
        return
    first = set(int(v) for v in layout.start)
    leading = []
    for i in layout.conditional:  # in point order: a filled predecessor is already in place
        if i in first:
            leading.append(i)
            continue
        off = ~active[:, i]
        if off.any():
            world[off, :, i] = world[off, :, i - 1]
    for i in leading:  # a muscle starting with a conditional point: take the next active point
        m = int(np.searchsorted(layout.start, i, side="right") - 1)
        s, c = int(layout.start[m]), int(layout.count[m])
        flags = active[:, s:s + c]
        index = np.where(flags, np.arange(c), c)
        backward = np.minimum.accumulate(index[:, ::-1], axis=1)[:, ::-1]
        forward = np.maximum.accumulate(np.where(flags, np.arange(c), -1), axis=1)
        source = np.where(forward >= 0, forward, np.minimum(backward, c - 1))
        world[:, :, s:s + c] = np.take_along_axis(world[:, :, s:s + c], source[:, None, :], axis=2)


def path_lengths(musculature: Musculature, joint_world, coordinates: Mapping[str, np.ndarray] | None = None,
                 *, wrapping: bool = True, check: bool = True) -> np.ndarray:
    """Length (F, M) metres of each muscle's path at each frame.

    The path is the polyline through the active points in world space; with
    ``wrapping`` a muscle with :class:`PathWrap` entries is routed over its wrap
    objects (:mod:`vrz_cli.core.muscle_wrap_path`). With ``check``, a NaN or a zero
    length raises :class:`MusclePathError` naming the muscle and the frame.
    """
    return _geometry(musculature, joint_world, coordinates, wrapping, check, ends=False)[0]


def path_geometry(musculature: Musculature, joint_world, coordinates: Mapping[str, np.ndarray] | None = None,
                  *, wrapping: bool = True, check: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lengths (F, M) metres as :func:`path_lengths`, and the world origins and insertions (F, M, 3) metres
    as :func:`endpoints`, from one pass over the world path points (what a bake needs)."""
    return _geometry(musculature, joint_world, coordinates, wrapping, check, ends=True)


def _geometry(musculature, joint_world, coordinates, wrapping, check, ends):
    joint_world = _check_joint_world(musculature, joint_world)
    layout = _layout(musculature)
    frames, muscles = joint_world.shape[0], len(musculature.action_lines)
    lengths = np.empty((frames, muscles))
    origins = insertions = None
    if ends:  # coordinate-major (F, 3, M) while filled, returned as (F, M, 3) views
        origins, insertions = np.empty((frames, 3, muscles)), np.empty((frames, 3, muscles))
    if layout.simple.any():
        # fixed points only: each segment vector between two joints is linear in the joint transforms, one
        # product for all; segments within one joint are rigid and were summed once (layout.constant)
        step = (_stacked(joint_world) @ layout.segments).reshape(frames, 3, -1)
        np.square(step, out=step)
        distance = np.sqrt(step[:, 0] + step[:, 1] + step[:, 2])
        simple_lengths = np.broadcast_to(layout.constant, (frames, layout.constant.size)).copy()
        if layout.varying.any():
            simple_lengths[:, layout.varying] += np.add.reduceat(distance, layout.segment_start, axis=1)
        lengths[:, layout.simple] = simple_lengths
        if ends:
            for joint, first_of, last_of, homogeneous in layout.end_groups:
                placed = (joint_world[:, joint, :3, :].reshape(-1, 4) @ homogeneous).reshape(frames, 3, -1)
                origins[:, :, first_of] = placed[:, :, :len(first_of)]
                insertions[:, :, last_of] = placed[:, :, len(first_of):]
    if not layout.simple.all():
        # the others (conditional or moving points, wrapping) through their world points
        part = _complex_part(musculature, layout)
        part_layout = _layout(part)
        world, active = _world_points(part, joint_world, coordinates)
        _fill_inactive(world, active, part_layout)
        part_lengths = _polyline_lengths(world, part_layout)
        if wrapping and any(line.wraps for line in part.action_lines):
            part_lengths = wrapped_lengths(part, joint_world, np.swapaxes(world, 1, 2), active, part_lengths,
                                           muscle_point_slices(part))
        lengths[:, ~layout.simple] = part_lengths
        if ends:
            origins[:, :, ~layout.simple] = world[:, :, part_layout.start]
            insertions[:, :, ~layout.simple] = world[:, :, part_layout.start + part_layout.count - 1]
    if check:
        check_lengths(musculature, lengths)
    if ends:
        origins, insertions = np.swapaxes(origins, 1, 2), np.swapaxes(insertions, 1, 2)
    return lengths, origins, insertions


def _polyline_lengths(points: np.ndarray, layout: _Layout) -> np.ndarray:
    """Lengths (F, M) of the polylines through ``points`` (F, 3, P), one per muscle's run of points."""
    frames = points.shape[0]
    if points.shape[2] == 0:
        return np.zeros((frames, 0))
    step = np.diff(points, axis=2)
    np.square(step, out=step)
    distance = np.sqrt(step[:, 0] + step[:, 1] + step[:, 2])  # (F, P-1)
    distance = np.concatenate([distance, np.zeros((frames, 1))], axis=1)
    # the step from a muscle's last point to the next muscle's first is not part of either path
    distance[:, layout.start[1:] - 1] = 0.0
    return np.add.reduceat(distance, layout.start, axis=1)


def check_lengths(musculature: Musculature, lengths: np.ndarray, *, minimum: float = 1e-9) -> None:
    """Raise :class:`MusclePathError` for the first NaN/inf or length ≤ ``minimum`` metres, naming muscle and frame."""
    bad = ~np.isfinite(lengths) | (lengths <= minimum)
    if bad.any():
        frame, muscle = (int(v) for v in np.argwhere(bad)[0])
        value = lengths[frame, muscle]
        what = "is not a number" if not np.isfinite(value) else f"has zero length ({value!r} m)"
        raise MusclePathError(f"muscle {musculature.action_lines[muscle].name!r} {what} at frame {frame}")


def endpoints(musculature: Musculature, joint_world, coordinates: Mapping[str, np.ndarray] | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
    """World positions (F, M, 3) metres of each muscle's first and last active point (origin and insertion)."""
    joint_world = _check_joint_world(musculature, joint_world)
    layout = _layout(musculature)
    world, active = _world_points(musculature, joint_world, coordinates)
    _fill_inactive(world, active, layout)
    return (np.swapaxes(world[:, :, layout.start], 1, 2),
            np.swapaxes(world[:, :, layout.start + layout.count - 1], 1, 2))


def coordinates_from_transforms(musculature: Musculature, joint_world) -> dict[str, np.ndarray]:
    """Values (F,) of the rotational coordinates the muscles need, recovered from joint transforms.

    Each coordinate's value is the twist angle about its axis of the joint's
    relative rotation (see :class:`Coordinate`), inverted through its linear
    function; exact for hinge joints such as gait2392's knees.
    """
    joint_world = _check_joint_world(musculature, joint_world)
    by_name = {c.name: c for c in musculature.coordinates}
    values = {}
    for name in musculature.needs_coordinates:
        coordinate = by_name.get(name)
        if coordinate is None or coordinate.kind != "rotational":
            raise MusclePathError(f"coordinate {name!r} cannot be recovered from joint transforms "
                                  f"(it is not a rotational coordinate of the model)")
        child = joint_world[:, musculature.joint_index(coordinate.segment), :3, :3]
        if coordinate.parent:
            parent = joint_world[:, musculature.joint_index(coordinate.parent), :3, :3]
            relative = np.swapaxes(parent, -1, -2) @ child
        else:
            relative = child
        relative = (np.asarray(coordinate.parent_frame).reshape(3, 3).T @ relative
                    @ np.asarray(coordinate.child_frame).reshape(3, 3))
        if coordinate.joint_axes:
            angle = _euler_angle(relative, np.asarray(coordinate.joint_axes, dtype=np.float64).reshape(3, 3),
                                 coordinate.axis_index)
            values[name] = (angle - coordinate.intercept) / coordinate.slope
            continue
        axis = np.asarray(coordinate.axis, dtype=np.float64)
        axis = axis / np.linalg.norm(axis)
        # swing-twist: twist = 2 atan2(v·axis, w) of the quaternion, = 2 atan2(d·axis, 1 + trace)
        # with d the skew part (R32 - R23, R13 - R31, R21 - R12) = 4 w v
        skew = np.stack([relative[:, 2, 1] - relative[:, 1, 2], relative[:, 0, 2] - relative[:, 2, 0],
                         relative[:, 1, 0] - relative[:, 0, 1]], axis=-1)
        twist = 2.0 * np.arctan2(skew @ axis, 1.0 + np.trace(relative, axis1=-2, axis2=-1))
        values[name] = (twist - coordinate.intercept) / coordinate.slope
    return values


def _euler_angle(relative: np.ndarray, axes: np.ndarray, index: int) -> np.ndarray:
    """Angle (F,) of rotation ``index`` when ``relative`` (F, 3, 3) = R(a0, q0) R(a1, q1) R(a2, q2), axes orthonormal."""
    basis = axes.T / np.linalg.norm(axes, axis=1)  # columns a0, a1, a2
    flip = 1.0
    if np.linalg.det(basis) < 0:
        # a left-handed axis set: turn about -a2 by -q2 instead, making the basis a rotation
        basis[:, 2] = -basis[:, 2]
        flip = -1.0
    local = basis.T @ relative @ basis  # = Rx(q0) Ry(q1) Rz(q2)
    if index == 0:
        return np.arctan2(-local[:, 1, 2], local[:, 2, 2])
    if index == 1:
        return np.arcsin(np.clip(local[:, 0, 2], -1.0, 1.0))
    return flip * np.arctan2(-local[:, 0, 1], local[:, 0, 0])
