"""Inverse kinematics, pure numpy: analytical limbs, Jacobian solvers and CCD.

Three families of solvers live here:

* **Analytical limbs** (:func:`solve_limb`, :func:`measure_swivel`,
  :func:`solve_two_bone`) for a 7-DOF arm or leg: a 3-DOF shoulder/hip, a
  1-DOF elbow/knee hinge and a 3-DOF wrist/ankle. The hinge angle follows
  from the law of cosines; the one undetermined DOF is an explicit **swivel
  angle**, the rotation of the elbow/knee about the root→goal axis, measured
  from the plane that contains that axis and a pole (reference) direction.
  Goals out of reach are clamped onto the reachable shell.
* **Jacobian solvers** (:func:`solve_jacobian`) for serial chains: Jacobian
  transpose, pseudo-inverse and damped least squares (via the SVD), with an
  optional null-space secondary task, position and orientation goals and
  per-DOF joint limits.
* **Quaternion CCD** (:func:`solve_ccd`) with orientation goals: each joint
  swings the end effector onto the goal direction, then twists about that
  direction to reduce the orientation error.

Conventions (those of :mod:`vrz_cli.core.quat`): quaternions are **x, y, z, w (w
last)**, rotations act on column vectors, angles are radians. Lengths are in
whatever unit the caller uses (metres in vrz); tolerances are relative to a
chain's reach, so nothing depends on the unit. "World" means the space the
caller's positions are given in (skel space for a :class:`Skeleton`).

Every solver is vectorised over a batch of goals: positions (..., 3) and
rotations (..., 4) of any leading shape (typically (F,) frames) are solved in
one call; Python loops run only over joints and iterations, never frames.

Quaternion helpers that :mod:`vrz_cli.core.quat` lacks and that live here
privately: products with elemental axis rotations (closed form, one per DOF
in FK), deterministic perpendicular vectors, rotations from orthonormal
frames and the twist angle about an axis. ``_cross``/``_rotate`` repeat
``np.cross``/``quat.rotate`` without ``np.cross``'s axis handling, which
dominates the solvers' small per-joint arrays.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.core.skeleton import Skeleton, forward_kinematics

logger = logging.getLogger(__name__)

__all__ = [
    "JACOBIAN_METHODS",
    "Chain",
    "ChainPose",
    "IKResult",
    "LimbSolution",
    "TwoBoneSolution",
    "chain_local_rotations",
    "forward",
    "limb_chain",
    "measure_swivel",
    "solve_ccd",
    "solve_jacobian",
    "solve_limb",
    "solve_two_bone",
]

_AXIS_INDEX = {"X": 0, "Y": 1, "Z": 2}
_UNIT_AXES = np.eye(3)
# Directions shorter than this (relative to the limb or chain size) are
# treated as zero: the geometry they define is undetermined.
_DEGENERATE = 1e-12
# A solver step whose largest DOF change is below this (radians) has stalled.
_STALLED_STEP = 1e-10
# A goal whose error has not dropped below this factor of its last
# reference for _RESTART_PATIENCE iterations counts as stuck.
_PROGRESS = 0.99
_RESTART_PATIENCE = 20
# Size of the deterministic perturbation that moves a stalled chain off a
# singular pose (radians per DOF).
_KICK_ANGLE = 0.1
JACOBIAN_METHODS = ("dls", "pinv", "transpose")
# Levenberg–Marquardt adaptation of the damping: the factor (times
# ``damping``) shrinks after a step that lowered the error and grows after
# one that raised it, within these bounds.
_DAMPING_DOWN = 0.5
_DAMPING_UP = 4.0
_MIN_DAMPING_FACTOR = 1e-4
_MAX_DAMPING_FACTOR = 1e4
# Largest dimensionless error the transpose method aims at in one step.
_TRANSPOSE_ERROR_CLAMP = 0.5


# ---------------------------------------------------------------------------
# Small vector and quaternion helpers


def _float_array(name: str, value, last: int | None = None) -> np.ndarray:
    """``value`` as float64, with a last axis of size ``last``; finite values only."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be numeric, got {value!r}") from None
    if last is not None and (array.ndim == 0 or array.shape[-1] != last):
        raise UsageError(f"{name} must have a last axis of size {last}, got shape {array.shape!r}")
    if not np.all(np.isfinite(array)):
        raise BadDataError(f"{name} holds non-finite values: {array!r}")
    return array


def _unit(vectors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors and lengths; zero vectors stay zero."""
    length = np.linalg.norm(vectors, axis=-1)
    safe = np.where(length > 0.0, length, 1.0)
    return vectors / safe[..., None], length


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis; ``np.cross``'s axis handling dominates small solver arrays."""
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx), axis=-1)


def _rotate(q: np.ndarray, vectors: np.ndarray) -> np.ndarray:
    """:func:`quat.rotate` with the cheaper cross product (same formula)."""
    xyz = q[..., :3]
    twice_cross = 2.0 * _cross(xyz, vectors)
    return vectors + q[..., 3:4] * twice_cross + _cross(xyz, twice_cross)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.sum(a * b, axis=-1)


def _reject(vectors: np.ndarray, unit_axis: np.ndarray) -> np.ndarray:
    """The part of ``vectors`` perpendicular to ``unit_axis``."""
    return vectors - _dot(vectors, unit_axis)[..., None] * unit_axis


def _perpendicular(unit_vectors: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to each unit vector, chosen deterministically."""
    helper = np.where(np.abs(unit_vectors[..., 0:1]) < 0.9, _UNIT_AXES[0], _UNIT_AXES[1])
    return _unit(_cross(unit_vectors, helper))[0]


def _frame_quaternion(primary: np.ndarray, secondary: np.ndarray) -> np.ndarray:
    """Rotation taking X to ``primary`` and Y to ``secondary`` (orthonormal pair)."""
    matrix = np.stack((primary, secondary, _cross(primary, secondary)), axis=-1)
    return quat.from_matrix(matrix)


def _multiply_axis(q: np.ndarray, axis_index: int, angle: np.ndarray) -> np.ndarray:
    """``q · R_axis(angle)`` for coordinate axis 0 (X), 1 (Y) or 2 (Z), in closed form.

    The elemental rotation has two non-zero components, so this is a third
    of the work of a general Hamilton product; FK does one per DOF.
    """
    half = 0.5 * np.asarray(angle, dtype=np.float64)
    sine, cosine = np.sin(half), np.cos(half)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    if axis_index == 0:
        parts = (x * cosine + w * sine, y * cosine + z * sine, z * cosine - y * sine, w * cosine - x * sine)
    elif axis_index == 1:
        parts = (x * cosine - z * sine, y * cosine + w * sine, z * cosine + x * sine, w * cosine - y * sine)
    else:
        parts = (x * cosine + y * sine, y * cosine - x * sine, z * cosine + w * sine, w * cosine - z * sine)
    return np.stack(parts, axis=-1)


def _compose_axes(q: np.ndarray, axes: str, angles: np.ndarray) -> np.ndarray:
    """``q · R_a(θ₁) · R_b(θ₂) · …`` for a joint's axis string and angles (…, k)."""
    for column, name in enumerate(axes):
        q = _multiply_axis(q, _AXIS_INDEX[name], angles[..., column])
    return q


def _twist_angle(q: np.ndarray, unit_axis: np.ndarray) -> np.ndarray:
    """Angle in [-π, π) of the twist of ``q`` about ``unit_axis`` (swing–twist split)."""
    return _wrap(2.0 * np.arctan2(_dot(q[..., :3], unit_axis), q[..., 3]))


def _wrap(angles: np.ndarray) -> np.ndarray:
    """Angles wrapped into [-π, π)."""
    return (angles + np.pi) % (2.0 * np.pi) - np.pi


def _rotation_vector(q: np.ndarray) -> np.ndarray:
    """Axis × angle (radians) of unit quaternions, the shorter way round."""
    return 2.0 * quat.log(q)


# ---------------------------------------------------------------------------
# Analytical limb


@dataclass(frozen=True, eq=False)
class LimbSolution:
    """A solved 7-DOF limb (3-DOF root joint, 1-DOF hinge, 3-DOF end joint).

    All arrays share the leading (batch) shape of the inputs, written (…).

    * ``hinge_angle`` (…): elbow/knee angle in radians, 0 for a straight limb,
      positive bending about the hinge axis, in [0, π].
    * ``upper_rotation`` (…, 4): **world** rotation of the upper segment
      (upper arm/thigh). It maps the limb's rest frame to world: the upper
      bone points along ``rotate(upper_rotation, bone_axis)`` and the hinge
      axis is ``rotate(upper_rotation, hinge_axis)``.
    * ``lower_local_rotation`` (…, 4): the hinge rotation
      ``from_axis_angle(hinge_axis, hinge_angle)``, local to the upper segment.
    * ``lower_rotation`` (…, 4): world rotation of the lower segment,
      ``upper_rotation · lower_local_rotation``.
    * ``end_rotation`` (…, 4): world rotation of the end segment (hand/foot):
      the goal rotation, or ``lower_rotation`` when none was given.
    * ``end_local_rotation`` (…, 4): the end joint's 3-DOF rotation local to
      the lower segment, ``lower_rotation⁻¹ · end_rotation``.
    * ``middle_position``, ``end_position`` (…, 3): world positions of the
      elbow/knee and of the reached wrist/ankle.
    * ``reach_error`` (…): distance from ``end_position`` to the goal, 0 for
      reachable goals, the clamped distance otherwise.
    * ``clamped`` (…) bool: the goal was outside the reachable shell.

    Quaternions are x, y, z, w and unit length.
    """

    hinge_angle: np.ndarray
    upper_rotation: np.ndarray
    lower_local_rotation: np.ndarray
    lower_rotation: np.ndarray
    end_rotation: np.ndarray
    end_local_rotation: np.ndarray
    middle_position: np.ndarray
    end_position: np.ndarray
    reach_error: np.ndarray
    clamped: np.ndarray


def _limb_axes(bone_axis, hinge_axis) -> tuple[np.ndarray, np.ndarray]:
    bone = _float_array("bone_axis", bone_axis, 3)
    hinge = _float_array("hinge_axis", hinge_axis, 3)
    if bone.shape != (3,) or hinge.shape != (3,):
        raise UsageError(f"bone_axis and hinge_axis must be single 3-vectors, got {bone!r} and {hinge!r}")
    bone, bone_length = _unit(bone)
    hinge, hinge_length = _unit(hinge)
    if bone_length == 0.0 or hinge_length == 0.0:
        raise UsageError(f"bone_axis and hinge_axis must be non-zero, got {bone_axis!r} and {hinge_axis!r}")
    if abs(float(_dot(bone, hinge))) > 1e-9:
        raise UsageError(f"hinge_axis must be perpendicular to bone_axis, got {hinge_axis!r} and {bone_axis!r}")
    return bone, hinge


def _segment_lengths(upper_length, lower_length) -> tuple[np.ndarray, np.ndarray]:
    upper = _float_array("upper_length", upper_length)
    lower = _float_array("lower_length", lower_length)
    if np.any(upper <= 0.0) or np.any(lower <= 0.0):
        raise BadDataError(f"limb segment lengths must be positive, got {upper!r} and {lower!r}")
    return upper, lower


def _unit_poles(pole_direction) -> np.ndarray:
    pole = _float_array("pole_direction", pole_direction, 3)
    pole, length = _unit(pole)
    if np.any(length == 0.0):
        raise UsageError(f"pole_direction must be non-zero, got {pole_direction!r}")
    return pole


def _limb_axis(offset: np.ndarray, pole: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit root→goal axis and distance; a goal at the root gets an axis perpendicular to the pole."""
    axis, distance = _unit(offset)
    at_root = distance <= _DEGENERATE * size
    axis = np.where(at_root[..., None], _perpendicular(pole), axis)
    return axis, distance


def _swivel_reference(axis: np.ndarray, pole: np.ndarray) -> np.ndarray:
    """Unit direction of swivel 0: the pole made perpendicular to the axis."""
    reference, length = _unit(_reject(pole, axis))
    # A pole along the axis defines no plane; any perpendicular does.
    return np.where((length <= 1e-9)[..., None], _perpendicular(axis), reference)


def _limb_geometry(root, upper, lower, goal, swivel, pole):
    """Middle and end positions of a limb reaching for ``goal`` with a given swivel.

    Returns ``(middle, end, axis, bend_direction, clamped)`` where
    ``bend_direction`` is the unit direction, perpendicular to the root→goal
    axis, in which the middle joint sticks out.
    """
    longest = upper + lower
    shortest = np.abs(upper - lower)
    axis, distance = _limb_axis(goal - root, pole, longest)
    clamped = (distance > longest) | (distance < shortest)
    reached = np.clip(distance, shortest, longest)
    # Distance of the middle joint along the axis and from it (law of
    # cosines as a, r = √(u² − a²)); the product form keeps r accurate when
    # the limb is nearly straight.
    safe_reached = np.where(reached > 0.0, reached, 1.0)
    along = np.where(reached > 0.0, (upper * upper - lower * lower + reached * reached) / (2.0 * safe_reached), 0.0)
    radius = np.sqrt(np.clip((upper - along) * (upper + along), 0.0, None))
    reference = _swivel_reference(axis, pole)
    cos_swivel = np.cos(swivel)[..., None]
    sin_swivel = np.sin(swivel)[..., None]
    bend_direction = cos_swivel * reference + sin_swivel * _cross(axis, reference)
    middle = root + along[..., None] * axis + radius[..., None] * bend_direction
    end = root + reached[..., None] * axis
    return middle, end, axis, bend_direction, clamped


def solve_limb(
    root_position,
    upper_length,
    lower_length,
    goal_position,
    goal_rotation=None,
    *,
    swivel_angle=0.0,
    pole_direction,
    bone_axis=(0.0, -1.0, 0.0),
    hinge_axis=(1.0, 0.0, 0.0),
) -> LimbSolution:
    """Analytical IK of a 7-DOF limb (Lee & Shin style), batched.

    The limb is a root joint (shoulder/hip, 3 DOF) at ``root_position``, an
    upper segment of ``upper_length``, a hinge (elbow/knee, 1 DOF), a lower
    segment of ``lower_length`` and an end joint (wrist/ankle, 3 DOF) that
    should reach ``goal_position`` with world rotation ``goal_rotation``
    (x, y, z, w; optional).

    The limb's **rest frame**: straight, both bones along ``bone_axis``,
    bending about ``hinge_axis`` (perpendicular to it). The defaults, bones
    along −Y and hinge +X, are an H-Anim leg (+Y up, facing +Z): a positive
    knee angle swings the shin backwards. An H-Anim arm hanging down bends
    its elbow forwards, so it uses ``hinge_axis=(-1, 0, 0)``.

    **Swivel**: the elbow/knee lies on a circle about the root→goal axis.
    ``swivel_angle`` (radians) picks the point: 0 puts it in the half-plane
    containing the axis and ``pole_direction`` (world; the elbow points
    towards the pole), positive angles rotate it right-handedly about the
    root→goal axis. A pole along that axis falls back to a fixed
    perpendicular direction.

    **Reachability**: a goal farther than ``upper + lower`` is pulled onto
    that sphere along the root→goal axis, one closer than ``|upper − lower|``
    pushed out onto that sphere; ``clamped`` and ``reach_error`` report it. A
    goal exactly at the root uses an axis perpendicular to the pole.

    Inputs broadcast: positions (…, 3) (e.g. (F, 3) for F frames), lengths and
    swivel angles (…) or scalars, rotations (…, 4), pole (…, 3) or (3,).
    See :class:`LimbSolution` for the outputs and their spaces.
    """
    bone, hinge = _limb_axes(bone_axis, hinge_axis)
    root = _float_array("root_position", root_position, 3)
    goal = _float_array("goal_position", goal_position, 3)
    upper, lower = _segment_lengths(upper_length, lower_length)
    swivel = _float_array("swivel_angle", swivel_angle)
    pole = _unit_poles(pole_direction)
    shape = np.broadcast_shapes(root.shape[:-1], goal.shape[:-1], upper.shape, lower.shape, swivel.shape, pole.shape[:-1])
    root, goal = np.broadcast_to(root, (*shape, 3)), np.broadcast_to(goal, (*shape, 3))
    upper, lower = np.broadcast_to(upper, shape), np.broadcast_to(lower, shape)
    swivel, pole = np.broadcast_to(swivel, shape), np.broadcast_to(pole, (*shape, 3))

    middle, end, axis, bend_direction, clamped = _limb_geometry(root, upper, lower, goal, swivel, pole)
    # The hinge is perpendicular to the bend plane, oriented so that a
    # positive angle bends the limb towards bend_direction.
    hinge_world = _cross(bend_direction, axis)
    upper_direction = _unit(middle - root)[0]
    lower_direction = _unit(end - middle)[0]
    # The bend is in [0, π] by construction; abs() removes the sign of a
    # rounding-level sine (−π instead of π for a fully folded limb).
    hinge_angle = np.abs(np.arctan2(
        _dot(_cross(upper_direction, lower_direction), hinge_world), _dot(upper_direction, lower_direction)
    ))
    rest_frame = quat.conjugate(_frame_quaternion(bone, hinge))
    upper_rotation = quat.normalize(quat.multiply(_frame_quaternion(upper_direction, hinge_world), rest_frame))
    lower_local = quat.from_axis_angle(hinge, hinge_angle)
    lower_rotation = quat.normalize(quat.multiply(upper_rotation, lower_local))
    if goal_rotation is None:
        end_rotation = lower_rotation
    else:
        end_rotation = np.broadcast_to(quat.normalize(_float_array("goal_rotation", goal_rotation, 4)), (*shape, 4))
    end_local = quat.normalize(quat.multiply(quat.conjugate(lower_rotation), end_rotation))
    return LimbSolution(
        hinge_angle=hinge_angle,
        upper_rotation=upper_rotation,
        lower_local_rotation=lower_local,
        lower_rotation=lower_rotation,
        end_rotation=np.array(end_rotation),
        end_local_rotation=end_local,
        middle_position=middle,
        end_position=end,
        reach_error=np.linalg.norm(goal - end, axis=-1),
        clamped=clamped,
    )


def measure_swivel(
    root_position,
    middle_position,
    end_position,
    *,
    pole_direction,
    upper_rotation=None,
    hinge_axis=(1.0, 0.0, 0.0),
) -> np.ndarray:
    """Swivel angle (radians, (-π, π]) of a limb pose, as :func:`solve_limb` defines it.

    ``root_position``, ``middle_position``, ``end_position`` (…, 3) are world
    positions of shoulder/hip, elbow/knee and wrist/ankle; ``pole_direction``
    (…, 3) is the world reference direction. Feeding the result back into
    :func:`solve_limb` reproduces the pose, so a per-frame caller can keep the
    swivel continuous (e.g. ``np.unwrap`` over frames) while moving goals.

    A straight limb has no bend plane. Give the upper segment's world
    rotation ``upper_rotation`` (…, 4) and the rest-frame ``hinge_axis`` to
    measure the swivel from the hinge instead of from the positions; that
    works for straight limbs too. Without it, straight limbs measure 0.
    """
    root = _float_array("root_position", root_position, 3)
    middle = _float_array("middle_position", middle_position, 3)
    end = _float_array("end_position", end_position, 3)
    pole = _unit_poles(pole_direction)
    size = np.linalg.norm(middle - root, axis=-1) + np.linalg.norm(end - middle, axis=-1)
    axis, _ = _limb_axis(end - root, pole, size)
    if upper_rotation is None:
        bend = _reject(middle - root, axis)
    else:
        hinge = _float_array("hinge_axis", hinge_axis, 3)
        hinge_world = quat.rotate(quat.normalize(_float_array("upper_rotation", upper_rotation, 4)), _unit(hinge)[0])
        # The hinge is perpendicular to the bend plane: bend = axis × hinge.
        bend = _cross(axis, hinge_world)
    bend, bend_length = _unit(bend)
    reference = _swivel_reference(axis, pole)
    swivel = np.arctan2(_dot(axis, _cross(reference, bend)), _dot(reference, bend))
    return np.where(bend_length > _DEGENERATE * np.maximum(size, 1e-300), swivel, 0.0)


@dataclass(frozen=True, eq=False)
class TwoBoneSolution:
    """Result of :func:`solve_two_bone`; arrays have the inputs' leading shape (…).

    * ``hip_local_rotation`` (…, 4): the hip's new rotation **local to its
      parent** (``parent_world_rotation⁻¹ · hip_world_rotation``; world when no
      parent rotation was given).
    * ``knee_local_rotation`` (…, 4): the knee's new rotation **local to the
      hip** (``hip_world_rotation⁻¹ · knee_world_rotation``). It differs from
      the old one by a rotation about the hinge axis only.
    * ``ankle_local_rotation`` (…, 4) or None: with a goal rotation, the
      ankle's rotation local to the knee that gives the ankle that world
      rotation; None otherwise (the ankle's local rotation is then unchanged).
    * ``hip_world_rotation``, ``knee_world_rotation`` (…, 4): new world rotations.
    * ``knee_position``, ``ankle_position`` (…, 3): new world positions.
    * ``swivel_angle`` (…): the swivel used (radians, measured as in
      :func:`measure_swivel` with the same pole).
    * ``reach_error`` (…), ``clamped`` (…) bool: as in :class:`LimbSolution`.
    """

    hip_local_rotation: np.ndarray
    knee_local_rotation: np.ndarray
    ankle_local_rotation: np.ndarray | None
    hip_world_rotation: np.ndarray
    knee_world_rotation: np.ndarray
    knee_position: np.ndarray
    ankle_position: np.ndarray
    swivel_angle: np.ndarray
    reach_error: np.ndarray
    clamped: np.ndarray


def solve_two_bone(
    hip_position,
    knee_position,
    ankle_position,
    hip_world_rotation,
    knee_world_rotation,
    goal_position,
    swivel_angle=None,
    *,
    pole_direction,
    goal_rotation=None,
    parent_world_rotation=None,
    hinge_axis=None,
) -> TwoBoneSolution:
    """Two-bone IK on a posed skeleton chain: new local rotations of hip and knee.

    Works on any root/hinge/end triple (hip/knee/ankle, shoulder/elbow/wrist)
    without the skeleton's hierarchy: all inputs are **world** (skel-space)
    quantities per frame. Positions (…, 3), rotations (…, 4, x y z w),
    ``swivel_angle`` (…) radians; typically (…) is (F,) frames.

    The bone lengths are those of the given pose. The hip rotates so that the
    knee reaches its new position, with the bend plane carried along; the
    knee rotates about its hinge only. Writing ``hip_local_rotation`` and
    ``knee_local_rotation`` into the skeleton's joint-local rotations (the
    translations unchanged) puts the ankle at the goal, or on the reachable
    shell if the goal is out of reach.

    ``swivel_angle`` None keeps each frame's current swivel (measured about
    the current hip→ankle axis relative to ``pole_direction``) and applies it
    about the new hip→goal axis; otherwise it is the swivel of
    :func:`solve_limb` relative to ``pole_direction`` (world).

    The hinge axis in world is taken from the bend plane of the given pose
    (``knee − hip`` × ``ankle − knee``). Give ``hinge_axis``, a 3-vector in the
    knee's joint-local frame, to use the true hinge instead; that is also what
    makes a straight input pose well defined. A straight pose without
    ``hinge_axis`` bends towards the pole.

    ``parent_world_rotation`` (…, 4) is the world rotation of the hip's parent
    (identity if None); ``goal_rotation`` (…, 4) a world rotation for the
    ankle. See :class:`TwoBoneSolution` for what is returned.
    """
    hip = _float_array("hip_position", hip_position, 3)
    knee = _float_array("knee_position", knee_position, 3)
    ankle = _float_array("ankle_position", ankle_position, 3)
    goal = _float_array("goal_position", goal_position, 3)
    hip_rotation = quat.normalize(_float_array("hip_world_rotation", hip_world_rotation, 4))
    knee_rotation = quat.normalize(_float_array("knee_world_rotation", knee_world_rotation, 4))
    pole = _unit_poles(pole_direction)
    shape = np.broadcast_shapes(
        hip.shape[:-1], knee.shape[:-1], ankle.shape[:-1], goal.shape[:-1],
        hip_rotation.shape[:-1], knee_rotation.shape[:-1], pole.shape[:-1],
    )
    hip, knee, ankle, goal, pole = (np.broadcast_to(v, (*shape, 3)) for v in (hip, knee, ankle, goal, pole))
    hip_rotation = np.broadcast_to(hip_rotation, (*shape, 4))
    knee_rotation = np.broadcast_to(knee_rotation, (*shape, 4))

    upper_direction, upper = _unit(knee - hip)
    lower_direction, lower = _unit(ankle - knee)
    if np.any(upper <= 0.0) or np.any(lower <= 0.0):
        raise BadDataError(f"two-bone chain has a zero-length bone: lengths {upper!r} and {lower!r}")
    size = upper + lower
    if hinge_axis is None:
        old_hinge, bent = _unit(_cross(upper_direction, lower_direction))
        straight = bent <= 1e-9
        straight_hinge = _unit(_cross(_swivel_reference(upper_direction, pole), upper_direction))[0]
        old_hinge = np.where(straight[..., None], straight_hinge, old_hinge)
    else:
        local_hinge, hinge_length = _unit(_float_array("hinge_axis", hinge_axis, 3))
        if np.any(hinge_length == 0.0):
            raise UsageError(f"hinge_axis must be non-zero, got {hinge_axis!r}")
        old_hinge = quat.rotate(knee_rotation, local_hinge)

    old_axis, _ = _limb_axis(ankle - hip, pole, size)
    if swivel_angle is None:
        old_bend, bend_length = _unit(_cross(old_axis, old_hinge))
        reference = _swivel_reference(old_axis, pole)
        swivel = np.arctan2(_dot(old_axis, _cross(reference, old_bend)), _dot(reference, old_bend))
        swivel = np.where(bend_length > 1e-12, swivel, 0.0)
    else:
        swivel = np.broadcast_to(_float_array("swivel_angle", swivel_angle), shape)

    middle, end, axis, bend_direction, clamped = _limb_geometry(hip, upper, lower, goal, swivel, pole)
    new_hinge = _cross(bend_direction, axis)
    new_upper = _unit(middle - hip)[0]
    new_lower = _unit(end - middle)[0]

    def carried(old_direction, new_direction):
        # The rotation taking (old bone, old hinge) onto (new bone, new
        # hinge); Gram–Schmidt absorbs a hinge not quite perpendicular to the bone.
        old_frame = _frame_quaternion(old_direction, _unit(_reject(old_hinge, old_direction))[0])
        new_frame = _frame_quaternion(new_direction, _unit(_reject(new_hinge, new_direction))[0])
        return quat.multiply(new_frame, quat.conjugate(old_frame))

    new_hip_rotation = quat.normalize(quat.multiply(carried(upper_direction, new_upper), hip_rotation))
    new_knee_rotation = quat.normalize(quat.multiply(carried(lower_direction, new_lower), knee_rotation))
    if parent_world_rotation is None:
        hip_local = new_hip_rotation
    else:
        parent = quat.normalize(_float_array("parent_world_rotation", parent_world_rotation, 4))
        hip_local = quat.normalize(quat.multiply(quat.conjugate(parent), new_hip_rotation))
    knee_local = quat.normalize(quat.multiply(quat.conjugate(new_hip_rotation), new_knee_rotation))
    ankle_local = None
    if goal_rotation is not None:
        wanted = quat.normalize(_float_array("goal_rotation", goal_rotation, 4))
        ankle_local = quat.normalize(quat.multiply(quat.conjugate(new_knee_rotation), wanted))
    return TwoBoneSolution(
        hip_local_rotation=np.broadcast_to(hip_local, (*shape, 4)).copy(),
        knee_local_rotation=knee_local,
        ankle_local_rotation=None if ankle_local is None else np.broadcast_to(ankle_local, (*shape, 4)).copy(),
        hip_world_rotation=new_hip_rotation,
        knee_world_rotation=new_knee_rotation,
        knee_position=middle,
        ankle_position=end,
        swivel_angle=np.array(swivel, dtype=np.float64),
        reach_error=np.linalg.norm(goal - end, axis=-1),
        clamped=clamped,
    )


# ---------------------------------------------------------------------------
# Chains


@dataclass(frozen=True, eq=False)
class Chain:
    """A serial kinematic chain of rotational joints.

    Joint ``j`` hangs off joint ``j − 1`` (joint 0 off the chain's base frame)
    at the joint-local translation ``offsets[j]`` (J, 3), expressed in the
    parent joint's frame (for joint 0: in the base frame, placed in world by
    ``base_position`` (3,) and ``base_rotation`` (4,)). ``end_offset`` (3,) is
    the end effector in the last joint's frame.

    **Degrees of freedom.** ``joint_axes[j]`` names joint ``j``'s rotational
    DOFs as joint-local coordinate axes applied in order, e.g. ``"XYZ"`` (a
    ball joint), ``"X"`` (a hinge), ``"XZ"`` or ``""`` (fixed). A joint's
    local rotation is ``rest_rotations[j] · R_a(θ₁) · R_b(θ₂) · …`` — with
    three axes that is ``rest · quat.from_euler(θ, joint_axes[j])``, the
    intrinsic (BVH) Euler convention. DOFs are numbered joint by joint in
    that order; ``D = sum(len(axes))``. ``lower_limits``/``upper_limits``
    (D,) radians bound each DOF (±inf by default).

    The chain's **reach**, ``sum |offsets[1:]| + |end_offset|``, is the
    largest distance from joint 0 to the end effector; solver tolerances are
    relative to it.
    """

    offsets: np.ndarray
    joint_axes: tuple[str, ...]
    end_offset: np.ndarray | None = None
    lower_limits: np.ndarray | None = None
    upper_limits: np.ndarray | None = None
    rest_rotations: np.ndarray | None = None
    base_position: np.ndarray | None = None
    base_rotation: np.ndarray | None = None
    dof_joints: np.ndarray = field(init=False, repr=False)
    dof_axis_indices: np.ndarray = field(init=False, repr=False)
    reach: float = field(init=False)

    def __post_init__(self) -> None:
        offsets = _float_array("offsets", self.offsets, 3)
        if offsets.ndim != 2 or offsets.shape[0] == 0:
            raise UsageError(f"offsets must be (J, 3) with J >= 1, got shape {offsets.shape!r}")
        joint_count = offsets.shape[0]
        if isinstance(self.joint_axes, str) or len(self.joint_axes) != joint_count:
            raise UsageError(f"joint_axes needs one axis string per joint ({joint_count}), got {self.joint_axes!r}")
        axes = tuple(str(names).upper() for names in self.joint_axes)
        for names in axes:
            if any(name not in _AXIS_INDEX for name in names) or len(set(names)) != len(names):
                raise UsageError(f"joint axes must be distinct letters of 'XYZ', got {names!r}")
        dof_joints = np.array([j for j, names in enumerate(axes) for _ in names], dtype=np.int64)
        dof_axis_indices = np.array([_AXIS_INDEX[name] for names in axes for name in names], dtype=np.int64)
        dof_count = len(dof_joints)
        if dof_count == 0:
            raise UsageError(f"a chain needs at least one rotational DOF, got joint_axes {self.joint_axes!r}")
        end_offset = np.zeros(3) if self.end_offset is None else _float_array("end_offset", self.end_offset, 3)
        if end_offset.shape != (3,):
            raise UsageError(f"end_offset must be a 3-vector, got {self.end_offset!r}")

        def limits(name, value, default):
            if value is None:
                return np.full(dof_count, default)
            try:
                array = np.asarray(value, dtype=np.float64)
            except (TypeError, ValueError):
                raise UsageError(f"{name} must be numeric, got {value!r}") from None
            if array.shape != (dof_count,) or np.any(np.isnan(array)):
                raise UsageError(f"{name} must be ({dof_count},) radians without NaN, got {value!r}")
            return array

        lower = limits("lower_limits", self.lower_limits, -np.inf)
        upper = limits("upper_limits", self.upper_limits, np.inf)
        if np.any(lower > upper):
            raise UsageError(f"lower_limits must not exceed upper_limits, got {lower!r} and {upper!r}")
        if self.rest_rotations is None:
            rest = quat.identity((joint_count,))
        else:
            rest = quat.normalize(_float_array("rest_rotations", self.rest_rotations, 4))
            if rest.shape != (joint_count, 4):
                raise UsageError(f"rest_rotations must be ({joint_count}, 4), got shape {rest.shape!r}")
        base_position = np.zeros(3) if self.base_position is None else _float_array("base_position", self.base_position, 3)
        base_rotation = quat.IDENTITY.copy() if self.base_rotation is None else quat.normalize(
            _float_array("base_rotation", self.base_rotation, 4))
        if base_position.shape != (3,) or base_rotation.shape != (4,):
            raise UsageError(f"base_position must be (3,) and base_rotation (4,), got {self.base_position!r}, {self.base_rotation!r}")
        reach = float(np.linalg.norm(offsets[1:], axis=-1).sum() + np.linalg.norm(end_offset))
        if reach <= 0.0:
            raise BadDataError(f"chain has zero reach: offsets {offsets!r}, end_offset {end_offset!r}")
        for name, value in (
            ("offsets", offsets), ("joint_axes", axes), ("end_offset", end_offset), ("lower_limits", lower),
            ("upper_limits", upper), ("rest_rotations", rest), ("base_position", base_position),
            ("base_rotation", base_rotation), ("dof_joints", dof_joints), ("dof_axis_indices", dof_axis_indices),
            ("reach", reach),
        ):
            if isinstance(value, np.ndarray):
                value = value.copy()
                value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def joint_count(self) -> int:
        return int(self.offsets.shape[0])

    @property
    def dof_count(self) -> int:
        return int(self.dof_joints.shape[0])

    def joint_dofs(self, joint: int) -> np.ndarray:
        """DOF indices of ``joint``, in application order."""
        return np.flatnonzero(self.dof_joints == joint)

    def rest_angles(self) -> np.ndarray:
        """(D,) the rest pose (all angles 0) clamped into the limits."""
        return np.clip(np.zeros(self.dof_count), self.lower_limits, self.upper_limits)

    @classmethod
    def from_skeleton(
        cls,
        skeleton: Skeleton,
        joints: Sequence[int | str],
        joint_axes: Sequence[str],
        *,
        end_offset=None,
        lower_limits=None,
        upper_limits=None,
    ) -> "Chain":
        """The chain along ``joints`` (indices or names, root side first) of ``skeleton``.

        Each joint must be the parent of the next. Offsets and rest rotations
        are the skeleton's joint-local rest transforms, so angles are
        rotations on top of the rest pose and :func:`chain_local_rotations`
        gives joint-local rotations to write back. The base frame is the rest
        skel-space frame of the first joint's parent (skel space for a root).
        ``end_offset`` is in the last joint's frame (default: at the joint).
        """
        indices = []
        for joint in joints:
            if isinstance(joint, str):
                if joint not in skeleton.joint_names:
                    raise UsageError(f"no joint named {joint!r} in the skeleton")
                indices.append(skeleton.joint_names.index(joint))
            else:
                index = int(joint)
                if not 0 <= index < skeleton.joint_count:
                    raise UsageError(f"joint index {joint!r} out of range 0..{skeleton.joint_count - 1}")
                indices.append(index)
        if not indices:
            raise UsageError("a chain needs at least one joint")
        for parent, child in zip(indices, indices[1:]):
            if skeleton.parents[child] != parent:
                raise UsageError(
                    f"joint {skeleton.joint_names[child]!r} is not a child of {skeleton.joint_names[parent]!r}"
                )
        base_parent = int(skeleton.parents[indices[0]])
        if base_parent < 0:
            base_position, base_rotation = np.zeros(3), quat.IDENTITY.copy()
        else:
            world_rotations, world_positions = forward_kinematics(
                skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None]
            )
            base_position, base_rotation = world_positions[0, base_parent], world_rotations[0, base_parent]
        return cls(
            offsets=skeleton.rest_translations[indices],
            joint_axes=tuple(joint_axes),
            end_offset=end_offset,
            lower_limits=lower_limits,
            upper_limits=upper_limits,
            rest_rotations=skeleton.rest_rotations[indices],
            base_position=base_position,
            base_rotation=base_rotation,
        )


def limb_chain(
    upper_length: float,
    lower_length: float,
    end_length: float = 0.0,
    *,
    hinge_limits: tuple[float, float] = (0.0, 2.8),
    ball_limits: tuple[float, float] = (-0.5 * math.pi, 0.5 * math.pi),
) -> Chain:
    """A 7-DOF limb chain in the rest frame of :func:`solve_limb`'s defaults.

    Root joint "XYZ" at the base origin, upper bone of ``upper_length`` along
    −Y, hinge "X" (positive angles bend like an H-Anim knee), lower bone of
    ``lower_length`` along −Y, end joint "XYZ", end effector ``end_length``
    further along −Y (0: at the end joint). Ball-joint DOFs share
    ``ball_limits``, the hinge has ``hinge_limits`` (radians).
    """
    lower = np.array([ball_limits[0]] * 3 + [hinge_limits[0]] + [ball_limits[0]] * 3, dtype=np.float64)
    upper = np.array([ball_limits[1]] * 3 + [hinge_limits[1]] + [ball_limits[1]] * 3, dtype=np.float64)
    return Chain(
        offsets=np.array([[0.0, 0.0, 0.0], [0.0, -float(upper_length), 0.0], [0.0, -float(lower_length), 0.0]]),
        joint_axes=("XYZ", "X", "XYZ"),
        end_offset=np.array([0.0, -float(end_length), 0.0]),
        lower_limits=lower,
        upper_limits=upper,
    )


@dataclass(frozen=True, eq=False)
class ChainPose:
    """Forward kinematics of a chain: world positions (…, J, 3) and rotations (…, J, 4) of
    every joint, and the end effector's ``end_position`` (…, 3) and ``end_rotation`` (…, 4)."""

    positions: np.ndarray
    rotations: np.ndarray
    end_position: np.ndarray
    end_rotation: np.ndarray


@dataclass(frozen=True)
class _Kinematics:
    positions: np.ndarray
    rotations: np.ndarray
    dof_axes: np.ndarray
    end_position: np.ndarray
    end_rotation: np.ndarray


def _kinematics(chain: Chain, angles: np.ndarray) -> _Kinematics:
    """FK of (N, D) angles, with each DOF's world rotation axis (N, D, 3) for the Jacobian."""
    count = angles.shape[0]
    positions = np.empty((count, chain.joint_count, 3))
    rotations = np.empty((count, chain.joint_count, 4))
    dof_axes = np.empty((count, chain.dof_count, 3))
    parent_rotation = np.broadcast_to(chain.base_rotation, (count, 4))
    parent_position = np.broadcast_to(chain.base_position, (count, 3))
    rest_is_identity = np.all(chain.rest_rotations == quat.IDENTITY, axis=-1)
    for joint in range(chain.joint_count):
        position = parent_position + _rotate(parent_rotation, chain.offsets[joint])
        running = parent_rotation if rest_is_identity[joint] else quat.multiply(parent_rotation, chain.rest_rotations[joint])
        for dof in chain.joint_dofs(joint):
            axis_index = int(chain.dof_axis_indices[dof])
            dof_axes[:, dof] = _rotate(running, _UNIT_AXES[axis_index])
            running = _multiply_axis(running, axis_index, angles[:, dof])
        positions[:, joint] = position
        rotations[:, joint] = running
        parent_rotation, parent_position = running, position
    end_position = parent_position + _rotate(parent_rotation, chain.end_offset)
    return _Kinematics(positions, rotations, dof_axes, end_position, np.array(parent_rotation))


def _angle_batch(chain: Chain, angles, name: str = "angles") -> np.ndarray:
    return _float_array(name, angles, chain.dof_count)


def forward(chain: Chain, angles) -> ChainPose:
    """World positions and rotations of a chain's joints for DOF ``angles`` (…, D) radians.

    World is the space of the chain's base frame (skel space for a chain made
    by :meth:`Chain.from_skeleton`). Quaternions x, y, z, w.
    """
    angles = _angle_batch(chain, angles)
    shape = angles.shape[:-1]
    state = _kinematics(chain, angles.reshape(-1, chain.dof_count))
    joints = chain.joint_count
    return ChainPose(
        positions=state.positions.reshape(*shape, joints, 3),
        rotations=state.rotations.reshape(*shape, joints, 4),
        end_position=state.end_position.reshape(*shape, 3),
        end_rotation=state.end_rotation.reshape(*shape, 4),
    )


def chain_local_rotations(chain: Chain, angles) -> np.ndarray:
    """(…, J, 4) joint-local rotations ``rest · R_a(θ₁) · …`` for DOF ``angles`` (…, D) radians."""
    angles = _angle_batch(chain, angles)
    result = np.empty((*angles.shape[:-1], chain.joint_count, 4))
    for joint, names in enumerate(chain.joint_axes):
        dofs = chain.joint_dofs(joint)
        result[..., joint, :] = quat.multiply(chain.rest_rotations[joint], quat.from_euler(angles[..., dofs], names))
    return result


# ---------------------------------------------------------------------------
# Iterative solvers: shared set-up, errors and bookkeeping


@dataclass(frozen=True, eq=False)
class IKResult:
    """Result of an iterative solve; arrays have the goals' leading shape (…).

    * ``angles`` (…, D): DOF angles in radians (within the chain's limits).
    * ``local_rotations`` (…, J, 4): the matching joint-local rotations (x, y, z, w).
    * ``end_position`` (…, 3), ``end_rotation`` (…, 4): the end effector in world.
    * ``position_error`` (…): distance from the end effector to the goal, in
      the chain's length unit.
    * ``orientation_error`` (…): angle in radians between the end effector's
      and the goal's rotation (0 without an orientation goal).
    * ``iterations`` (…) int: iterations used (0 if the start already met the
      tolerance; the maximum when it did not converge).
    * ``converged`` (…) bool: ``position_error <= tolerance × reach`` and, with
      an orientation goal, ``orientation_error <= tolerance``.

    An unconverged goal returns the best pose seen (smallest weighted error).
    """

    angles: np.ndarray
    local_rotations: np.ndarray
    end_position: np.ndarray
    end_rotation: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray


def _check_number(name: str, value, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) or not math.isfinite(value):
        raise UsageError(f"{name} must be a finite number, got {value!r}")
    if value < 0 or (positive and value == 0):
        raise UsageError(f"{name} must be {'positive' if positive else 'non-negative'}, got {value!r}")
    return float(value)


def _check_count(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise UsageError(f"{name} must be a non-negative integer, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class _Problem:
    shape: tuple[int, ...]
    goal_position: np.ndarray
    goal_rotation: np.ndarray | None
    initial_angles: np.ndarray


def _problem(chain: Chain, goal_position, goal_rotation, initial_angles, tolerance, max_iterations) -> _Problem:
    goal = _float_array("goal_position", goal_position, 3)
    shapes = [goal.shape[:-1]]
    rotation = None
    if goal_rotation is not None:
        rotation = quat.normalize(_float_array("goal_rotation", goal_rotation, 4))
        shapes.append(rotation.shape[:-1])
    angles = None
    if initial_angles is not None:
        angles = _angle_batch(chain, initial_angles, "initial_angles")
        shapes.append(angles.shape[:-1])
    try:
        shape = np.broadcast_shapes(*shapes)
    except ValueError:
        raise UsageError(f"goal and initial-angle batch shapes do not broadcast: {shapes!r}") from None
    _check_number("tolerance", tolerance, positive=True)
    _check_count("max_iterations", max_iterations)
    count = int(np.prod(shape, dtype=np.int64))
    goal = np.broadcast_to(goal, (*shape, 3)).reshape(count, 3)
    if rotation is not None:
        rotation = np.broadcast_to(rotation, (*shape, 4)).reshape(count, 4)
    if angles is None:
        angles = np.broadcast_to(chain.rest_angles(), (count, chain.dof_count))
    else:
        angles = np.broadcast_to(angles, (*shape, chain.dof_count)).reshape(count, chain.dof_count)
    angles = np.clip(angles, chain.lower_limits, chain.upper_limits)
    return _Problem(tuple(shape), goal, rotation, np.array(angles))


def _pose_errors(chain, state, goal_position, goal_rotation, orientation_weight):
    """Dimensionless 3- or 6-D error (position / reach, weighted rotation vector) and both norms."""
    position_delta = goal_position - state.end_position
    position_error = np.linalg.norm(position_delta, axis=-1)
    if goal_rotation is None:
        return position_delta / chain.reach, position_error, np.zeros_like(position_error)
    rotation_delta = _rotation_vector(quat.multiply(goal_rotation, quat.conjugate(state.end_rotation)))
    error = np.concatenate((position_delta / chain.reach, orientation_weight * rotation_delta), axis=-1)
    return error, position_error, np.linalg.norm(rotation_delta, axis=-1)


def _converged(chain, position_error, orientation_error, tolerance) -> np.ndarray:
    return (position_error <= tolerance * chain.reach) & (orientation_error <= tolerance)


def _kick(chain: Chain, angles: np.ndarray) -> np.ndarray:
    """A deterministic nudge off a singular pose: each DOF moves towards the middle of its range.

    DOFs without finite limits alternate in sign so the chain bends rather
    than rotating rigidly.
    """
    lower, upper = chain.lower_limits, chain.upper_limits
    finite = np.isfinite(lower) & np.isfinite(upper)
    middle = np.where(finite, 0.5 * (np.where(finite, lower, 0.0) + np.where(finite, upper, 0.0)), 0.0)
    pattern = np.where(np.arange(chain.dof_count) % 2 == 0, 1.0, -1.0)
    direction = np.sign(middle - angles)
    direction = np.where(finite & (direction != 0.0), direction, pattern)
    size = np.minimum(_KICK_ANGLE, 0.25 * (upper - lower))
    return direction * size


def _restart_angles(chain: Chain, restart: int) -> np.ndarray:
    """The ``restart``-th restart pose (D,): uniform in the limits (±π where unlimited), fixed seed.

    The pose depends on the restart number only, not on the goal or the
    batch, so a goal's result does not depend on what it was batched with.
    """
    generator = np.random.default_rng(restart)
    lower = np.where(np.isfinite(chain.lower_limits), chain.lower_limits, -np.pi)
    upper = np.where(np.isfinite(chain.upper_limits), chain.upper_limits, np.pi)
    return lower + generator.random(chain.dof_count) * (upper - lower)


class _Tracker:
    """Per-goal bookkeeping: active set, iterations, best pose, convergence, restarts."""

    def __init__(self, chain: Chain, problem: _Problem, restarts: int):
        count = problem.initial_angles.shape[0]
        self.chain = chain
        self.angles = problem.initial_angles.copy()
        self.best_angles = self.angles.copy()
        self.best_cost = np.full(count, np.inf)
        self.iterations = np.zeros(count, dtype=np.int64)
        self.converged = np.zeros(count, dtype=bool)
        self.active = np.arange(count)
        self.restarts = restarts
        self.restarts_used = np.zeros(count, dtype=np.int64)
        self.progress_cost = np.full(count, np.inf)
        self.stale = np.zeros(count, dtype=np.int64)
        self._restart_poses: dict[int, np.ndarray] = {}

    def update(self, error, position_error, orientation_error, tolerance) -> np.ndarray:
        """Record the active goals' errors; drop the converged ones. Returns the still-active mask."""
        active = self.active
        cost = np.sum(error * error, axis=-1)
        better = cost < self.best_cost[active]
        self.best_cost[active[better]] = cost[better]
        self.best_angles[active[better]] = self.angles[active[better]]
        progressed = cost < _PROGRESS * self.progress_cost[active]
        self.progress_cost[active[progressed]] = cost[progressed]
        self.stale[active] = np.where(progressed, 0, self.stale[active] + 1)
        done = _converged(self.chain, position_error, orientation_error, tolerance)
        self.converged[active[done]] = True
        self.best_angles[active[done]] = self.angles[active[done]]
        self.active = active[~done]
        return ~done

    def advance(self, active: np.ndarray, new_angles: np.ndarray) -> np.ndarray:
        """Store the next angles of ``active`` goals; goals stuck for too long restart.

        Returns the indices of the goals that restarted.
        """
        self.iterations[active] += 1
        stuck = (self.stale[active] >= _RESTART_PATIENCE) & (self.restarts_used[active] < self.restarts)
        if np.any(stuck):
            for restart in np.unique(self.restarts_used[active[stuck]]):
                chosen = stuck & (self.restarts_used[active] == restart)
                if int(restart) not in self._restart_poses:
                    self._restart_poses[int(restart)] = _restart_angles(self.chain, int(restart))
                new_angles[chosen] = self._restart_poses[int(restart)]
            goals = active[stuck]
            self.restarts_used[goals] += 1
            self.stale[goals] = 0
            self.progress_cost[goals] = np.inf
        self.angles[active] = new_angles
        return active[stuck]

    def result(self, problem: _Problem, orientation_weight: float) -> IKResult:
        chain = self.chain
        state = _kinematics(chain, self.best_angles)
        _, position_error, orientation_error = _pose_errors(
            chain, state, problem.goal_position, problem.goal_rotation, orientation_weight
        )
        shape = problem.shape
        return IKResult(
            angles=self.best_angles.reshape(*shape, chain.dof_count),
            local_rotations=chain_local_rotations(chain, self.best_angles).reshape(*shape, chain.joint_count, 4),
            end_position=state.end_position.reshape(*shape, 3),
            end_rotation=state.end_rotation.reshape(*shape, 4),
            position_error=position_error.reshape(shape),
            orientation_error=orientation_error.reshape(shape),
            iterations=self.iterations.reshape(shape),
            converged=self.converged.reshape(shape),
        )


# ---------------------------------------------------------------------------
# Jacobian solvers


def _jacobian(chain: Chain, state: _Kinematics, with_orientation: bool, orientation_weight: float) -> np.ndarray:
    """(N, 3 or 6, D) geometric Jacobian, position rows divided by the reach."""
    lever = state.end_position[:, None, :] - state.positions[:, chain.dof_joints]
    linear = _cross(state.dof_axes, lever) / chain.reach
    if not with_orientation:
        return np.swapaxes(linear, 1, 2)
    return np.swapaxes(np.concatenate((linear, orientation_weight * state.dof_axes), axis=-1), 1, 2)


# Singular values below this fraction of the largest count as zero (pinv,
# null-space projector). The SVD comes from J Jᵀ, whose eigenvalues are σ²,
# so σ is resolved down to about √ε σ_max; this stays well above that.
_RANK_TOLERANCE = 1e-7


def _jacobian_step(method, jacobian, error, damping, gain, null_space_step):
    """One Δθ (N, D) of the given method; ``null_space_step`` (N, D) or None is projected.

    ``damping`` is λ (N,) for "dls". The SVD J = U Σ Vᵀ is taken from the
    eigen-decomposition J Jᵀ = U Σ² Uᵀ of the small (3×3 or 6×6) Gram matrix,
    with vᵢ = Jᵀ uᵢ / σᵢ, so no (D × D) matrix is formed.
    """
    jacobian_t = np.swapaxes(jacobian, 1, 2)
    if method == "transpose":
        gradient = np.einsum("ndm,nm->nd", jacobian_t, error)
        if gain is not None:
            return gain * gradient
        # Buss's step length: the α minimising |e − α J Jᵀ e| to first order.
        predicted = np.einsum("nmd,nd->nm", jacobian, gradient)
        denominator = np.sum(predicted * predicted, axis=-1)
        safe = np.where(denominator > 0.0, denominator, 1.0)
        alpha = np.where(denominator > 0.0, np.sum(error * predicted, axis=-1) / safe, 0.0)
        return alpha[:, None] * gradient
    squared, left = np.linalg.eigh(jacobian @ jacobian_t)
    squared = np.clip(squared, 0.0, None)
    significant = squared > (_RANK_TOLERANCE ** 2) * np.maximum(squared[:, -1:], 1e-300)
    projected = np.einsum("nmk,nm->nk", left, error)
    if method == "pinv":
        factors = np.where(significant, 1.0 / np.where(significant, squared, 1.0), 0.0)
    else:
        # Σ σᵢ/(σᵢ² + λ²) (uᵢᵀe) vᵢ = Σ (uᵢᵀe)/(σᵢ² + λ²) Jᵀuᵢ
        factors = 1.0 / (squared + (damping * damping)[:, None])
    step = np.einsum("ndm,nm->nd", jacobian_t, np.einsum("nmk,nk->nm", left, factors * projected))
    if null_space_step is not None:
        # (I − J⁺J) z: remove z's part in the row space of J, Σ vᵢ vᵢᵀ z.
        inverse = np.where(significant, 1.0 / np.where(significant, squared, 1.0), 0.0)
        row_part = np.einsum("nmk,nk->nm", left, inverse * np.einsum("nmk,nm->nk", left, np.einsum("nmd,nd->nm", jacobian, null_space_step)))
        step = step + null_space_step - np.einsum("ndm,nm->nd", jacobian_t, row_part)
    return step


def _limit_step(step: np.ndarray, max_step: float) -> np.ndarray:
    largest = np.max(np.abs(step), axis=-1, initial=0.0)
    scale = np.where(largest > max_step, max_step / np.where(largest > 0.0, largest, 1.0), 1.0)
    return step * scale[:, None]


def solve_jacobian(
    chain: Chain,
    goal_position,
    goal_rotation=None,
    *,
    method: str = "dls",
    initial_angles=None,
    damping: float = 0.1,
    adaptive_damping: bool = True,
    gain: float | None = None,
    orientation_weight: float = 1.0,
    null_space_target=None,
    null_space_gain: float = 0.1,
    max_step: float = 0.5,
    tolerance: float = 1e-4,
    max_iterations: int = 200,
    restarts: int = 0,
) -> IKResult:
    """Iterative Jacobian IK of a serial chain, batched over goals.

    ``goal_position`` (…, 3) world; ``goal_rotation`` (…, 4, x y z w) world,
    optional, for the end effector's rotation. Each iteration linearises the
    end effector's pose in the DOF angles (geometric Jacobian, columns
    ``aᵢ × (p_end − pᵢ)`` and ``aᵢ`` for world DOF axis ``aᵢ`` at pivot ``pᵢ``)
    and steps the angles by Δθ:

    * ``"transpose"``: Δθ = α Jᵀ e with the gain α = ``gain``, or Buss's
      optimal α = ⟨e, J Jᵀ e⟩ / |J Jᵀ e|² when ``gain`` is None; e is
      clamped to length 0.5 first (Buss's target clamping);
    * ``"pinv"``: Δθ = J⁺ e = Σ (uᵢᵀ e)/σᵢ vᵢ (σᵢ below 10⁻⁷ σ_max dropped);
    * ``"dls"``: Δθ = Σ σᵢ/(σᵢ² + λ²) (uᵢᵀ e) vᵢ, equal to
      Jᵀ (J Jᵀ + λ² I)⁻¹ e. λ = ``damping``; with ``adaptive_damping``
      (default) λ starts at ``damping`` and adapts per goal as in
      Levenberg–Marquardt: halved after a step that lowered the error,
      quadrupled (and the step taken back) after one that raised it. Near a
      reachable goal the steps become nearly undamped and converge fast; an
      unreachable goal gets damped gradient steps that stretch the chain
      towards it without oscillating.

    The SVD J = U Σ Vᵀ comes from the eigen-decomposition of J Jᵀ (3×3 or
    6×6). The error e stacks the position error divided by the chain's reach
    and, with a rotation goal, ``orientation_weight`` × the rotation vector
    (axis × angle, radians) of ``q_goal · q_end⁻¹`` from the quaternion
    logarithm; J is scaled the same way, so ``damping`` is dimensionless.

    ``null_space_target`` (D,) or (…, D) radians adds the secondary task
    (I − J⁺J) z with z = ``null_space_gain`` (target − θ), e.g. a
    comfortable pose to stay near; only for "pinv" and "dls". It acts while
    the solver iterates (until the goal is met). With it, adaptive damping
    keeps every step (a null-space motion raises the error at second order
    on purpose) and scales z down while the damping is raised.

    **Joint limits** are limit-aware: DOFs sitting at a limit that the step
    would push further out are dropped from the Jacobian and the step is
    recomputed; the result is then clamped per DOF, so every returned angle
    lies within the limits. Steps are scaled so that no DOF moves more than
    ``max_step`` radians. A stalled solve (zero step, e.g. a straight chain
    whose goal lies along it) is nudged off the singular pose
    deterministically. With ``restarts`` > 0, a goal whose error has not
    dropped by 1 % in 20 iterations (a local minimum, typically against
    joint limits) restarts from a fixed pseudo-random pose within the
    limits, up to ``restarts`` times; iterations count across restarts.

    Starts from ``initial_angles`` (D,)/(…, D) or the rest pose; stops per goal
    when the position error is at most ``tolerance`` × reach and the
    orientation error at most ``tolerance`` radians, or after
    ``max_iterations``. Returns an :class:`IKResult`; same inputs give
    bit-identical results.
    """
    if method not in JACOBIAN_METHODS:
        raise UsageError(f"method must be one of {JACOBIAN_METHODS!r}, got {method!r}")
    damping = _check_number("damping", damping, positive=True)
    orientation_weight = _check_number("orientation_weight", orientation_weight, positive=True)
    null_space_gain = _check_number("null_space_gain", null_space_gain)
    max_step = _check_number("max_step", max_step, positive=True)
    restarts = _check_count("restarts", restarts)
    if gain is not None:
        gain = _check_number("gain", gain, positive=True)
    if null_space_target is not None and method == "transpose":
        raise UsageError(f"null_space_target needs method 'pinv' or 'dls', got {method!r}")
    problem = _problem(chain, goal_position, goal_rotation, initial_angles, tolerance, max_iterations)
    count = problem.initial_angles.shape[0]
    target = None
    if null_space_target is not None:
        target = _angle_batch(chain, null_space_target, "null_space_target")
        try:
            target = np.broadcast_to(target, (*problem.shape, chain.dof_count)).reshape(count, chain.dof_count)
        except ValueError:
            raise UsageError(f"null_space_target of shape {target.shape!r} does not match the goals {problem.shape!r}") from None
    with_orientation = problem.goal_rotation is not None
    lower, upper = chain.lower_limits, chain.upper_limits
    tracker = _Tracker(chain, problem, restarts)
    error_size = 6 if with_orientation else 3
    damping_factor = np.ones(count)
    previous_cost = np.full(count, np.inf)
    previous_angles = np.zeros((count, chain.dof_count))
    previous_error = np.zeros((count, error_size))
    previous_jacobian = np.zeros((count, error_size, chain.dof_count))
    for iteration in range(max_iterations + 1):
        active = tracker.active
        if active.size == 0:
            break
        angles = tracker.angles[active]
        goal_rotation_active = None if problem.goal_rotation is None else problem.goal_rotation[active]
        state = _kinematics(chain, angles)
        error, position_error, orientation_error = _pose_errors(
            chain, state, problem.goal_position[active], goal_rotation_active, orientation_weight
        )
        keep = tracker.update(error, position_error, orientation_error, tolerance)
        if iteration == max_iterations or not np.any(keep):
            break
        active, angles, error = active[keep], angles[keep], error[keep]
        jacobian = _jacobian(chain, state, with_orientation, orientation_weight)[keep]
        damping_per_goal = None
        if method == "dls":
            if adaptive_damping:
                # Levenberg–Marquardt: a step that raised the error is taken
                # back and retried with more damping; a good one lowers it.
                cost = np.sum(error * error, axis=-1)
                worse = cost > previous_cost[active]
                if target is None:
                    retry = active[worse]
                    angles, error, jacobian = angles.copy(), error.copy(), jacobian.copy()
                    angles[worse], error[worse] = previous_angles[retry], previous_error[retry]
                    jacobian[worse] = previous_jacobian[retry]
                    accepted = active[~worse]
                    previous_angles[accepted], previous_error[accepted] = angles[~worse], error[~worse]
                    previous_jacobian[accepted] = jacobian[~worse]
                    previous_cost[accepted] = cost[~worse]
                else:
                    # A null-space motion raises the error at second order
                    # on purpose; taking it back would freeze it, so steps
                    # are kept and only the damping adapts.
                    previous_cost[active] = cost
                factor = np.where(worse, np.minimum(damping_factor[active] * _DAMPING_UP, _MAX_DAMPING_FACTOR),
                                  np.maximum(damping_factor[active] * _DAMPING_DOWN, _MIN_DAMPING_FACTOR))
                damping_factor[active] = factor
                damping_per_goal = damping * factor
            else:
                damping_per_goal = np.full(len(active), damping)
        null_step = None
        if target is not None:
            null_step = null_space_gain * (target[active] - angles)
            if damping_per_goal is not None and adaptive_damping:
                # The secondary motion is only first-order free; when steps
                # keep failing it shrinks with the growing damping.
                null_step *= np.minimum(1.0, 1.0 / damping_factor[active])[:, None]
        if method == "transpose":
            # Buss's target clamping: aim at most a fixed distance along the
            # error, so a far or unreachable goal does not make the
            # gradient step overshoot and oscillate.
            size = np.sqrt(np.sum(error * error, axis=-1))
            error = error * np.minimum(1.0, _TRANSPOSE_ERROR_CLAMP / np.maximum(size, 1e-300))[:, None]
        step = _jacobian_step(method, jacobian, error, damping_per_goal, gain, null_step)
        free = np.ones(angles.shape, dtype=bool)
        redo = np.arange(len(active))
        for _ in range(3):
            # DOFs at a limit that the step pushes outwards leave the
            # Jacobian; only the goals where that happens are recomputed.
            outwards = ((angles[redo] <= lower) & (step[redo] < 0.0)) | ((angles[redo] >= upper) & (step[redo] > 0.0))
            blocked = free[redo] & outwards
            hit = np.any(blocked, axis=-1)
            if not np.any(hit):
                break
            redo = redo[hit]
            free[redo] &= ~blocked[hit]
            mask = free[redo]
            step[redo] = _jacobian_step(
                method, jacobian[redo] * mask[:, None, :], error[redo],
                None if damping_per_goal is None else damping_per_goal[redo], gain,
                None if null_step is None else null_step[redo] * mask,
            )
        step = _limit_step(step * free, max_step)
        stalled = np.max(np.abs(step), axis=-1, initial=0.0) < _STALLED_STEP
        if np.any(stalled):
            step[stalled] = _kick(chain, angles[stalled])
            # A nudge or a restart may raise the error; it is not a step to take back.
            previous_cost[active[stalled]] = np.inf
        restarted = tracker.advance(active, np.clip(angles + step, lower, upper))
        previous_cost[restarted] = np.inf
        damping_factor[restarted] = 1.0
    result = tracker.result(problem, orientation_weight)
    logger.debug("solve_jacobian %s: %d of %d goals converged", method, int(result.converged.sum()), count)
    return result


# ---------------------------------------------------------------------------
# Quaternion CCD


def _joint_angles_from_rotation(rotation: np.ndarray, axes: str) -> np.ndarray:
    """DOF angles (N, k) whose product ``R_a(θ₁) R_b(θ₂) …`` best matches unit quaternions (N, 4).

    Three axes: exact Euler decomposition (middle angle in [-π/2, π/2]). Two
    axes: the Euler decomposition with the missing axis last, which is then
    dropped. One axis: the twist about it.
    """
    if len(axes) == 3:
        return quat.to_euler(rotation, axes)
    if len(axes) == 2:
        missing = next(name for name in "XYZ" if name not in axes)
        return quat.to_euler(rotation, axes + missing)[:, :2]
    return _twist_angle(rotation, _UNIT_AXES[_AXIS_INDEX[axes]])[:, None]


def _reach_hinge_angles(axis, pivot, anchor, end_position, goal_position, current, lower, upper, degenerate):
    """Hinge angles (N,) setting ``|end − anchor|`` to ``|goal − anchor|``, and where that is defined (N,) bool.

    Turning the hinge (unit world ``axis`` at ``pivot``) by t moves the end
    effector to ``pivot + R(t) v``, so ``|end − anchor|²`` is
    ``|a|² + |v|² + 2 (A + B cos t + C sin t)`` with ``a = pivot − anchor``.
    Of the two solutions the one within the limits that fits best, then the
    smaller turn, wins; an unattainable distance gets the closest one.
    """
    lever = end_position - pivot
    offset = pivot - anchor
    along = _dot(lever, axis)[:, None] * axis
    radial = lever - along
    constant = _dot(offset, along)
    cosine = _dot(offset, radial)
    sine = _dot(offset, _cross(axis, radial))
    wanted = 0.5 * (_dot(goal_position - anchor, goal_position - anchor) - _dot(offset, offset) - _dot(lever, lever))
    amplitude = np.hypot(cosine, sine)
    settable = amplitude > degenerate * degenerate
    safe_amplitude = np.where(settable, amplitude, 1.0)
    phase = np.arctan2(sine, cosine)
    spread = np.arccos(np.clip((wanted - constant) / safe_amplitude, -1.0, 1.0))
    best = None
    for candidate in (current + _wrap(phase + spread), current + _wrap(phase - spread)):
        candidate = np.clip(candidate, lower, upper)
        turn = candidate - current
        misfit = np.abs(constant + cosine * np.cos(turn) + sine * np.sin(turn) - wanted)
        if best is None:
            best = (candidate, misfit, np.abs(turn))
            continue
        better = (misfit < best[1] - 1e-15) | ((np.abs(misfit - best[1]) <= 1e-15) & (np.abs(turn) < best[2]))
        best = (np.where(better, candidate, best[0]), np.where(better, misfit, best[1]), np.where(better, np.abs(turn), best[2]))
    return best[0], settable


def solve_ccd(
    chain: Chain,
    goal_position,
    goal_rotation=None,
    *,
    initial_angles=None,
    wrist_orients: bool = True,
    hinge_sets_reach: bool = True,
    tolerance: float = 1e-4,
    max_iterations: int = 200,
    restarts: int = 0,
) -> IKResult:
    """Quaternion cyclic coordinate descent with position and orientation goals, batched.

    Each iteration visits the joints from the end effector to the root. At
    joint j (world position pⱼ), with n_c = p_end − pⱼ and n_d = p_goal − pⱼ:

    1. swing: rotate by the shortest arc taking n_c onto n_d (axis n_c × n_d,
       angle between them);
    2. twist (with ``goal_rotation``): rotate about the joint→end axis (n_c
       carried by the swing) by the projection onto it of the rotation vector
       of q_d · q_c⁻¹ (2 log, radians), q_d the goal rotation and q_c the end
       effector's rotation after the swing. The twist leaves the end
       effector where the swing put it.

    Swing and twist alone cannot remove an orientation error about the axis
    perpendicular to both twist axes once the position is reached, so with
    ``wrist_orients`` (default) the joint nearest the end effector that has
    three DOFs (the wrist/ankle) instead turns the end effector fully onto
    the goal rotation; the joints above it then place it. A joint whose end
    effector sits on it (n_c = 0) does the same.

    The joint's new local rotation is projected onto its DOFs (Euler angles
    in its axis order, middle angle in [-π/2, π/2]; see :class:`Chain`) and
    clamped to the limits. A 1-DOF hinge takes the angle that best aligns
    n_c with n_d in the plane perpendicular to its axis. With
    ``hinge_sets_reach`` (default), a hinge hanging off a 3-DOF joint (an
    elbow or knee below its shoulder or hip) instead takes the angle, within
    its limits, that makes the distance from that joint to the end effector
    equal to its distance to the goal (the law-of-cosines step of the
    analytical limb); the ball joint then aims. Plain direction alignment
    often locks a one-sided elbow at its limit. Goals (…, 3)/(…, 4)
    in world, quaternions x, y, z, w; tolerance, stall handling, restarts and
    result as for :func:`solve_jacobian`.
    """
    restarts = _check_count("restarts", restarts)
    problem = _problem(chain, goal_position, goal_rotation, initial_angles, tolerance, max_iterations)
    lower, upper = chain.lower_limits, chain.upper_limits
    tracker = _Tracker(chain, problem, restarts)
    joint_dofs = [chain.joint_dofs(joint) for joint in range(chain.joint_count)]
    ball_joints = [joint for joint, names in enumerate(chain.joint_axes) if len(names) == 3]
    orienting_joint = ball_joints[-1] if (wrist_orients and ball_joints and problem.goal_rotation is not None) else -1
    reach_hinges = {
        joint for joint, names in enumerate(chain.joint_axes)
        if hinge_sets_reach and len(names) == 1 and joint > 0 and len(chain.joint_axes[joint - 1]) == 3
    }
    degenerate = _DEGENERATE * chain.reach
    for iteration in range(max_iterations + 1):
        active = tracker.active
        if active.size == 0:
            break
        angles = tracker.angles[active]
        goal_rotation = None if problem.goal_rotation is None else problem.goal_rotation[active]
        state = _kinematics(chain, angles)
        error, position_error, orientation_error = _pose_errors(
            chain, state, problem.goal_position[active], goal_rotation, 1.0
        )
        keep = tracker.update(error, position_error, orientation_error, tolerance)
        if iteration == max_iterations or not np.any(keep):
            break
        active, angles = active[keep], angles[keep].copy()
        goal_position = problem.goal_position[active]
        goal_rotation = None if goal_rotation is None else goal_rotation[keep]
        positions, rotations = state.positions[keep], state.rotations[keep]
        end_position, end_rotation = state.end_position[keep], state.end_rotation[keep]
        # Each joint's DOF frame (parent world rotation · rest), all joints at once.
        parents = np.concatenate((np.broadcast_to(chain.base_rotation, (len(active), 1, 4)), rotations[:, :-1]), axis=1)
        frames = quat.multiply(parents, chain.rest_rotations)
        start_angles = angles.copy()
        # Joints above j do not move while j is adjusted, so their frames
        # from this iteration's FK stay valid; the end effector is carried
        # along rigidly by each joint's realised rotation.
        for joint in reversed(range(chain.joint_count)):
            dofs = joint_dofs[joint]
            if dofs.size == 0:
                continue
            axes = chain.joint_axes[joint]
            pivot = positions[:, joint]
            frame = frames[:, joint]
            old_world = rotations[:, joint]
            current_arm = end_position - pivot
            wanted_arm = goal_position - pivot
            current_length = np.linalg.norm(current_arm, axis=-1)
            if len(axes) == 1:
                axis = _rotate(frame, _UNIT_AXES[_AXIS_INDEX[axes]])
                current_flat = _reject(current_arm, axis)
                wanted_flat = _reject(wanted_arm, axis)
                turn = np.arctan2(_dot(axis, _cross(current_flat, wanted_flat)), _dot(current_flat, wanted_flat))
                flat_length = np.minimum(np.linalg.norm(current_flat, axis=-1), np.linalg.norm(wanted_flat, axis=-1))
                flat = flat_length <= degenerate
                if goal_rotation is None:
                    turn = np.where(flat, 0.0, turn)
                else:
                    spin = _dot(_rotation_vector(quat.multiply(goal_rotation, quat.conjugate(end_rotation))), axis)
                    turn = np.where(current_length <= degenerate, spin, np.where(flat, 0.0, turn))
                new_angles = angles[:, dofs] + turn[:, None]
                if joint in reach_hinges:
                    reach_angles, settable = _reach_hinge_angles(
                        axis, pivot, positions[:, joint - 1], end_position, goal_position, angles[:, dofs[0]],
                        float(lower[dofs[0]]), float(upper[dofs[0]]), degenerate,
                    )
                    new_angles = np.where(settable[:, None], reach_angles[:, None], new_angles)
            else:
                if joint == orienting_joint:
                    delta = quat.multiply(goal_rotation, quat.conjugate(end_rotation))
                else:
                    swing = quat.between_vectors(current_arm, wanted_arm)
                    short = (current_length <= degenerate) | (np.linalg.norm(wanted_arm, axis=-1) <= degenerate)
                    delta = np.where(short[:, None], quat.IDENTITY, swing)
                    if goal_rotation is not None:
                        swung = quat.multiply(delta, end_rotation)
                        rotation_error = _rotation_vector(quat.multiply(goal_rotation, quat.conjugate(swung)))
                        twist_axis = _unit(_rotate(delta, current_arm))[0]
                        twist = quat.from_axis_angle(twist_axis, _dot(rotation_error, twist_axis))
                        delta = quat.multiply(twist, delta)
                        on_joint = current_length <= degenerate
                        if np.any(on_joint):
                            delta[on_joint] = quat.multiply(goal_rotation[on_joint], quat.conjugate(end_rotation[on_joint]))
                wanted_local = quat.multiply(quat.conjugate(frame), quat.multiply(delta, old_world))
                decomposed = _joint_angles_from_rotation(quat.normalize(wanted_local), axes)
                # Each DOF is 2π-periodic: take the representative nearest the current angle.
                new_angles = angles[:, dofs] + _wrap(decomposed - angles[:, dofs])
            new_angles = np.clip(new_angles, lower[dofs], upper[dofs])
            angles[:, dofs] = new_angles
            new_world = quat.normalize(_compose_axes(frame, axes, new_angles))
            realised = quat.multiply(new_world, quat.conjugate(old_world))
            end_position = pivot + _rotate(realised, end_position - pivot)
            end_rotation = quat.normalize(quat.multiply(realised, end_rotation))
        stalled = np.max(np.abs(angles - start_angles), axis=-1, initial=0.0) < _STALLED_STEP
        if np.any(stalled):
            angles[stalled] = np.clip(angles[stalled] + _kick(chain, angles[stalled]), lower, upper)
        tracker.advance(active, angles)
    result = tracker.result(problem, 1.0)
    logger.debug("solve_ccd: %d of %d goals converged", int(result.converged.sum()), result.converged.size)
    return result
