"""Analytical IK of a 7-DOF limb, and two-bone IK on a posed skeleton chain.

A limb is a 3-DOF shoulder/hip, a 1-DOF elbow/knee hinge and a 3-DOF
wrist/ankle. The hinge angle follows from the law of cosines; the one
undetermined DOF is an explicit **swivel angle**, the rotation of the
elbow/knee about the root→goal axis, measured from the plane that contains
that axis and a pole (reference) direction. Goals out of reach are clamped
onto the reachable shell.

Quaternions x, y, z, w; angles radians; positions in the caller's length
unit and in the caller's world space (skel space for a skeleton). Every
function is batched over the leading axes of its inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.ik._common import DEGENERATE, float_array, frame_quaternion
from vrz_cli.core.vectors import cross, dot, perpendicular, reject, unit
from vrz_cli.errors import BadDataError, UsageError

__all__ = ["LimbSolution", "TwoBoneSolution", "measure_swivel", "solve_limb", "solve_two_bone"]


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
    bone = float_array("bone_axis", bone_axis, 3)
    hinge = float_array("hinge_axis", hinge_axis, 3)
    if bone.shape != (3,) or hinge.shape != (3,):
        raise UsageError(f"bone_axis and hinge_axis must be single 3-vectors, got {bone!r} and {hinge!r}")
    bone, bone_length = unit(bone)
    hinge, hinge_length = unit(hinge)
    if bone_length == 0.0 or hinge_length == 0.0:
        raise UsageError(f"bone_axis and hinge_axis must be non-zero, got {bone_axis!r} and {hinge_axis!r}")
    if abs(float(dot(bone, hinge))) > 1e-9:
        raise UsageError(f"hinge_axis must be perpendicular to bone_axis, got {hinge_axis!r} and {bone_axis!r}")
    return bone, hinge


def _segment_lengths(upper_length, lower_length) -> tuple[np.ndarray, np.ndarray]:
    upper = float_array("upper_length", upper_length)
    lower = float_array("lower_length", lower_length)
    if np.any(upper <= 0.0) or np.any(lower <= 0.0):
        raise BadDataError(f"limb segment lengths must be positive, got {upper!r} and {lower!r}")
    return upper, lower


def _unit_poles(pole_direction) -> np.ndarray:
    pole = float_array("pole_direction", pole_direction, 3)
    pole, length = unit(pole)
    if np.any(length == 0.0):
        raise UsageError(f"pole_direction must be non-zero, got {pole_direction!r}")
    return pole


def _limb_axis(offset: np.ndarray, pole: np.ndarray, size: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit root→goal axis and distance; a goal at the root gets an axis perpendicular to the pole."""
    axis, distance = unit(offset)
    at_root = distance <= DEGENERATE * size
    axis = np.where(at_root[..., None], perpendicular(pole), axis)
    return axis, distance


def _swivel_reference(axis: np.ndarray, pole: np.ndarray) -> np.ndarray:
    """Unit direction of swivel 0: the pole made perpendicular to the axis."""
    reference, length = unit(reject(pole, axis))
    # A pole along the axis defines no plane; any perpendicular does.
    return np.where((length <= 1e-9)[..., None], perpendicular(axis), reference)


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
    bend_direction = cos_swivel * reference + sin_swivel * cross(axis, reference)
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
    root = float_array("root_position", root_position, 3)
    goal = float_array("goal_position", goal_position, 3)
    upper, lower = _segment_lengths(upper_length, lower_length)
    swivel = float_array("swivel_angle", swivel_angle)
    pole = _unit_poles(pole_direction)
    shape = np.broadcast_shapes(root.shape[:-1], goal.shape[:-1], upper.shape, lower.shape, swivel.shape, pole.shape[:-1])
    root, goal = np.broadcast_to(root, (*shape, 3)), np.broadcast_to(goal, (*shape, 3))
    upper, lower = np.broadcast_to(upper, shape), np.broadcast_to(lower, shape)
    swivel, pole = np.broadcast_to(swivel, shape), np.broadcast_to(pole, (*shape, 3))

    middle, end, axis, bend_direction, clamped = _limb_geometry(root, upper, lower, goal, swivel, pole)
    # The hinge is perpendicular to the bend plane, oriented so that a
    # positive angle bends the limb towards bend_direction.
    hinge_world = cross(bend_direction, axis)
    upper_direction = unit(middle - root)[0]
    lower_direction = unit(end - middle)[0]
    # The bend is in [0, π] by construction; abs() removes the sign of a
    # rounding-level sine (−π instead of π for a fully folded limb).
    hinge_angle = np.abs(np.arctan2(
        dot(cross(upper_direction, lower_direction), hinge_world), dot(upper_direction, lower_direction)
    ))
    rest_frame = quat.conjugate(frame_quaternion(bone, hinge))
    upper_rotation = quat.normalize(quat.multiply(frame_quaternion(upper_direction, hinge_world), rest_frame))
    lower_local = quat.from_axis_angle(hinge, hinge_angle)
    lower_rotation = quat.normalize(quat.multiply(upper_rotation, lower_local))
    if goal_rotation is None:
        end_rotation = lower_rotation
    else:
        end_rotation = np.broadcast_to(quat.normalize(float_array("goal_rotation", goal_rotation, 4)), (*shape, 4))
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
    root = float_array("root_position", root_position, 3)
    middle = float_array("middle_position", middle_position, 3)
    end = float_array("end_position", end_position, 3)
    pole = _unit_poles(pole_direction)
    size = np.linalg.norm(middle - root, axis=-1) + np.linalg.norm(end - middle, axis=-1)
    axis, _ = _limb_axis(end - root, pole, size)
    if upper_rotation is None:
        bend = reject(middle - root, axis)
    else:
        hinge = float_array("hinge_axis", hinge_axis, 3)
        hinge_world = quat.rotate(quat.normalize(float_array("upper_rotation", upper_rotation, 4)), unit(hinge)[0])
        # The hinge is perpendicular to the bend plane: bend = axis × hinge.
        bend = cross(axis, hinge_world)
    bend, bend_length = unit(bend)
    reference = _swivel_reference(axis, pole)
    swivel = np.arctan2(dot(axis, cross(reference, bend)), dot(reference, bend))
    return np.where(bend_length > DEGENERATE * np.maximum(size, 1e-300), swivel, 0.0)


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
    hip = float_array("hip_position", hip_position, 3)
    knee = float_array("knee_position", knee_position, 3)
    ankle = float_array("ankle_position", ankle_position, 3)
    goal = float_array("goal_position", goal_position, 3)
    hip_rotation = quat.normalize(float_array("hip_world_rotation", hip_world_rotation, 4))
    knee_rotation = quat.normalize(float_array("knee_world_rotation", knee_world_rotation, 4))
    pole = _unit_poles(pole_direction)
    shape = np.broadcast_shapes(
        hip.shape[:-1], knee.shape[:-1], ankle.shape[:-1], goal.shape[:-1],
        hip_rotation.shape[:-1], knee_rotation.shape[:-1], pole.shape[:-1],
    )
    hip, knee, ankle, goal, pole = (np.broadcast_to(v, (*shape, 3)) for v in (hip, knee, ankle, goal, pole))
    hip_rotation = np.broadcast_to(hip_rotation, (*shape, 4))
    knee_rotation = np.broadcast_to(knee_rotation, (*shape, 4))

    upper_direction, upper = unit(knee - hip)
    lower_direction, lower = unit(ankle - knee)
    if np.any(upper <= 0.0) or np.any(lower <= 0.0):
        raise BadDataError(f"two-bone chain has a zero-length bone: lengths {upper!r} and {lower!r}")
    size = upper + lower
    if hinge_axis is None:
        old_hinge, bent = unit(cross(upper_direction, lower_direction))
        straight = bent <= 1e-9
        straight_hinge = unit(cross(_swivel_reference(upper_direction, pole), upper_direction))[0]
        old_hinge = np.where(straight[..., None], straight_hinge, old_hinge)
    else:
        local_hinge, hinge_length = unit(float_array("hinge_axis", hinge_axis, 3))
        if np.any(hinge_length == 0.0):
            raise UsageError(f"hinge_axis must be non-zero, got {hinge_axis!r}")
        old_hinge = quat.rotate(knee_rotation, local_hinge)

    old_axis, _ = _limb_axis(ankle - hip, pole, size)
    if swivel_angle is None:
        old_bend, bend_length = unit(cross(old_axis, old_hinge))
        reference = _swivel_reference(old_axis, pole)
        swivel = np.arctan2(dot(old_axis, cross(reference, old_bend)), dot(reference, old_bend))
        swivel = np.where(bend_length > 1e-12, swivel, 0.0)
    else:
        swivel = np.broadcast_to(float_array("swivel_angle", swivel_angle), shape)

    middle, end, axis, bend_direction, clamped = _limb_geometry(hip, upper, lower, goal, swivel, pole)
    new_hinge = cross(bend_direction, axis)
    new_upper = unit(middle - hip)[0]
    new_lower = unit(end - middle)[0]

    def carried(old_direction, new_direction):
        # The rotation taking (old bone, old hinge) onto (new bone, new
        # hinge); Gram–Schmidt absorbs a hinge not quite perpendicular to the bone.
        old_frame = frame_quaternion(old_direction, unit(reject(old_hinge, old_direction))[0])
        new_frame = frame_quaternion(new_direction, unit(reject(new_hinge, new_direction))[0])
        return quat.multiply(new_frame, quat.conjugate(old_frame))

    new_hip_rotation = quat.normalize(quat.multiply(carried(upper_direction, new_upper), hip_rotation))
    new_knee_rotation = quat.normalize(quat.multiply(carried(lower_direction, new_lower), knee_rotation))
    if parent_world_rotation is None:
        hip_local = new_hip_rotation
    else:
        parent = quat.normalize(float_array("parent_world_rotation", parent_world_rotation, 4))
        hip_local = quat.normalize(quat.multiply(quat.conjugate(parent), new_hip_rotation))
    knee_local = quat.normalize(quat.multiply(quat.conjugate(new_hip_rotation), new_knee_rotation))
    ankle_local = None
    if goal_rotation is not None:
        wanted = quat.normalize(float_array("goal_rotation", goal_rotation, 4))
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
