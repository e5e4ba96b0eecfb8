"""Forward kinematics of OpenSim models: coordinate values -> body transforms, vectorised over frames.

The model (:class:`OsimKinematics`) is what :mod:`vrz_cli.io.osim` reads from
a ``.osim`` file's JointSet. Each joint connects a parent frame P (an offset
frame on the parent body) to a child frame C (an offset on the child body);
its mobility is a spatial transform from P's coordinates F to the moving
frame M, which coincides with C:

* rotations ``R_FM = R(a1, f1(q)) · R(a2, f2(q)) · R(a3, f3(q))``: rotation1
  about its axis in F, rotation2 about its axis after rotation1, rotation3
  after both (body-fixed order, as Simbody's function-based mobilizer);
* translation ``p_FM = Σ t_i(q) · b_i`` along the translation axes expressed
  in F (not rotated), so e.g. gait2392's knee translations, SimmSplines of the
  knee angle, move the tibia in the femur frame.

Offset frames: ``translation`` metres and ``orientation`` body-fixed X-Y-Z
Euler angles (radians), ``R = Rx · Ry · Rz``. Body transforms are (F, B, 4, 4)
column-vector matrices (``p_ground = X @ [p, 1]``), metres, in the ground
frame (OpenSim's Y up). Coordinates are radians (rotational) or metres
(translational); a coordinate's ``range`` bounds the random poses of
:func:`random_poses` only (vrz does not clamp, as OpenSim does not unless
``clamped``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from vrz_cli.core.osim_functions import Function, constant, evaluate

Vector3 = tuple[float, float, float]

JOINT_TYPES = ("CustomJoint", "WeldJoint", "PinJoint", "SliderJoint", "PlanarJoint", "FreeJoint", "UniversalJoint")


class KinematicsError(ValueError):
    """The joint set does not form a tree, or a coordinate is missing."""


@dataclass(frozen=True)
class TransformAxis:
    """One axis of a spatial transform: ``kind`` rotation or translation, unit ``axis`` in F, the coordinate
    driving it (``""`` for a constant) and the function of that coordinate."""

    kind: str
    axis: Vector3
    coordinate: str
    function: Function


@dataclass(frozen=True)
class OsimFrame:
    """An offset frame on ``body``: ``translation`` metres, ``orientation`` body-fixed XYZ radians."""

    body: str
    translation: Vector3 = (0.0, 0.0, 0.0)
    orientation: Vector3 = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class OsimCoordinate:
    """A generalised coordinate: ``kind`` rotational/translational, ``range`` and ``default`` in radians or metres."""

    name: str
    joint: str
    kind: str = "rotational"
    range: tuple[float, float] = (-np.pi, np.pi)
    default: float = 0.0
    locked: bool = False
    clamped: bool = False


@dataclass(frozen=True)
class OsimJoint:
    """A joint: parent and child offset frames and its axes (rotations first, in order, then translations)."""

    name: str
    joint_type: str
    parent: OsimFrame
    child: OsimFrame
    axes: tuple[TransformAxis, ...] = ()
    coordinates: tuple[str, ...] = ()


@dataclass(frozen=True)
class OsimKinematics:
    """The tree of bodies: ``bodies[i]`` is the child of ``joints[i]``; parents come before children."""

    ground: str
    bodies: tuple[str, ...]
    joints: tuple[OsimJoint, ...]
    coordinates: tuple[OsimCoordinate, ...]

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.coordinates)

    def parent_index(self, body: int) -> int:
        """Index of the parent body of ``bodies[body]``, -1 for ground."""
        parent = self.joints[body].parent.body
        return -1 if parent == self.ground else self.bodies.index(parent)


def standard_axes(joint_type: str, coordinates: tuple[str, ...]) -> tuple[TransformAxis, ...]:
    """The spatial transform OpenSim gives the fixed-form joint types, over their coordinates in order."""
    identity = Function("linear", coefficients=(1.0, 0.0))
    x, y, z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
    layouts = {
        "WeldJoint": (),
        "PinJoint": (("rotation", z),),
        "SliderJoint": (("translation", x),),
        "UniversalJoint": (("rotation", x), ("rotation", y)),
        "PlanarJoint": (("rotation", z), ("translation", x), ("translation", y)),
        "FreeJoint": (("rotation", x), ("rotation", y), ("rotation", z),
                      ("translation", x), ("translation", y), ("translation", z)),
    }
    layout = layouts[joint_type]
    if len(coordinates) != len(layout):
        raise KinematicsError(f"a {joint_type} has {len(layout)} coordinate(s), got {len(coordinates)}")
    return tuple(TransformAxis(kind, axis, name, identity) for (kind, axis), name in zip(layout, coordinates))


def euler_xyz_matrix(angles) -> np.ndarray:
    """(…, 3, 3) body-fixed X-Y-Z rotation ``Rx(a) Ry(b) Rz(c)`` of angles (…, 3), radians."""
    angles = np.asarray(angles, dtype=np.float64)
    rx = axis_angle_matrices(np.array([1.0, 0.0, 0.0]), angles[..., 0])
    ry = axis_angle_matrices(np.array([0.0, 1.0, 0.0]), angles[..., 1])
    rz = axis_angle_matrices(np.array([0.0, 0.0, 1.0]), angles[..., 2])
    return rx @ ry @ rz


def axis_angle_matrices(axis, angles) -> np.ndarray:
    """(…, 3, 3) rotations by ``angles`` (…,) radians about the unit ``axis`` (3,) (Rodrigues)."""
    axis = np.asarray(axis, dtype=np.float64)
    axis = axis / np.linalg.norm(axis)
    angles = np.asarray(angles, dtype=np.float64)
    c, s = np.cos(angles)[..., None, None], np.sin(angles)[..., None, None]
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + s * k + (1.0 - c) * (k @ k)


def frame_matrix(frame: OsimFrame) -> np.ndarray:
    """(4, 4) transform of an offset frame in its body."""
    matrix = np.eye(4)
    matrix[:3, :3] = euler_xyz_matrix(frame.orientation)
    matrix[:3, 3] = frame.translation
    return matrix


def default_values(kinematics: OsimKinematics) -> dict[str, float]:
    return {c.name: c.default for c in kinematics.coordinates}


def random_poses(kinematics: OsimKinematics, count: int, seed: int = 0) -> dict[str, np.ndarray]:
    """``count`` poses with every coordinate uniform in its range (seeded), name -> (count,)."""
    rng = np.random.default_rng(seed)
    return {c.name: rng.uniform(c.range[0], c.range[1], count) for c in kinematics.coordinates}


def _values(kinematics: OsimKinematics, coordinates: Mapping[str, np.ndarray]) -> tuple[dict, int]:
    arrays = {name: np.atleast_1d(np.asarray(value, dtype=np.float64)) for name, value in coordinates.items()}
    frames = max((a.shape[0] for a in arrays.values()), default=1)
    values = {}
    for c in kinematics.coordinates:
        value = arrays.get(c.name)
        values[c.name] = np.full(frames, c.default) if value is None else np.broadcast_to(value, (frames,))
    return values, frames


def joint_motion(joint: OsimJoint, values: Mapping[str, np.ndarray], frames: int) -> np.ndarray:
    """(F, 4, 4) transform X_FM of ``joint`` at coordinate values (name -> (F,))."""
    motion = np.broadcast_to(np.eye(4), (frames, 4, 4)).copy()
    rotation = motion[:, :3, :3]
    for axis in joint.axes:
        if axis.function.is_constant or not axis.coordinate:
            amount = evaluate(axis.function, np.zeros(frames)) if axis.function.is_constant else np.zeros(frames)
        else:
            amount = evaluate(axis.function, values[axis.coordinate])
        if axis.kind == "rotation":
            if np.any(amount != 0.0):
                rotation = rotation @ axis_angle_matrices(axis.axis, amount)
        else:
            direction = np.asarray(axis.axis, dtype=np.float64)
            motion[:, :3, 3] += amount[:, None] * (direction / np.linalg.norm(direction))
    motion[:, :3, :3] = rotation
    return motion


def local_transforms(kinematics: OsimKinematics, coordinates: Mapping[str, np.ndarray]) -> np.ndarray:
    """(F, B, 4, 4) transform of each body in its parent body's frame (ground for the root)."""
    values, frames = _values(kinematics, coordinates)
    local = np.empty((frames, len(kinematics.bodies), 4, 4))
    for index, joint in enumerate(kinematics.joints):
        parent = frame_matrix(joint.parent)
        child_inverse = np.linalg.inv(frame_matrix(joint.child))
        local[:, index] = parent @ joint_motion(joint, values, frames) @ child_inverse
    return local


def body_transforms(kinematics: OsimKinematics, coordinates: Mapping[str, np.ndarray]) -> np.ndarray:
    """(F, B, 4, 4) ground-frame transforms of the bodies at the coordinate values (name -> (F,) or scalar;
    missing coordinates take their defaults)."""
    local = local_transforms(kinematics, coordinates)
    world = np.empty_like(local)
    for index in range(len(kinematics.bodies)):
        parent = kinematics.parent_index(index)
        world[:, index] = local[:, index] if parent < 0 else world[:, parent] @ local[:, index]
    return world


def order_bodies(ground: str, joints: list[OsimJoint]) -> tuple[tuple[str, ...], tuple[OsimJoint, ...]]:
    """Bodies and their joints, parents first; raises :class:`KinematicsError` unless the joints form a tree."""
    by_child: dict[str, OsimJoint] = {}
    for joint in joints:
        if joint.child.body in by_child:
            raise KinematicsError(f"body {joint.child.body!r} is the child of two joints "
                                  f"({by_child[joint.child.body].name!r} and {joint.name!r}); "
                                  f"closed loops are not supported")
        if joint.child.body == ground:
            raise KinematicsError(f"joint {joint.name!r} has the ground as its child")
        by_child[joint.child.body] = joint
    ordered: list[str] = []
    placed = {ground}
    remaining = dict(by_child)
    while remaining:
        ready = [body for body, joint in remaining.items() if joint.parent.body in placed]
        if not ready:
            body, joint = next(iter(remaining.items()))
            raise KinematicsError(f"joint {joint.name!r}: parent {joint.parent.body!r} of {body!r} "
                                  f"is not connected to the ground")
        for body in ready:
            ordered.append(body)
            placed.add(body)
            del remaining[body]
    return tuple(ordered), tuple(by_child[body] for body in ordered)


__all__ = [
    "JOINT_TYPES", "KinematicsError", "TransformAxis", "OsimFrame", "OsimCoordinate", "OsimJoint", "OsimKinematics",
    "standard_axes", "euler_xyz_matrix", "axis_angle_matrices", "frame_matrix", "default_values", "random_poses",
    "local_transforms", "body_transforms", "order_bodies", "constant",
]
