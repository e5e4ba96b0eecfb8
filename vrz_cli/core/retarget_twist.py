"""Twist about the bone, for retargeting: each limb joint keeps the source's, pure numpy.

A joint's local rotation relative to its rest, ``δ = L₀⁻¹ · L``, splits
into a swing and a twist about the joint's bone axis (the direction to its
bone child, in the joint's rest frame): ``δ = swing · twist``. The swing
points the bone; the twist turns the limb about itself.

Retargeting hands a target joint the source's *world* rotation change from a
matched rest pose (:mod:`vrz_cli.core.retargeting`). Where the two rests
differ (arms down on the target, CMU's T-pose), the target's rest-relative
swing is a different arc from the source's, and arcs composed along
different paths differ by a twist about the bone (the holonomy of the
sphere: the area of the triangle between the two rest directions and the
posed direction). On an arm swinging 80° from a pose 80° away that is 20–30°
of twist the source never had, a candy wrapper at the elbow or shoulder.

:func:`transfer_twists` keeps every posed bone direction and replaces each
limb joint's twist by the source partner's twist about its own bone axis,
parents first, so that a joint's children keep their world rotations (the
twist a parent gives up is not passed on). Vectorised over frames × the
joints of one tree level. Quaternions x y z w; rotations (F, J, 4).
"""

from __future__ import annotations

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.skeleton import Skeleton, depth_levels, forward_kinematics


def twist_angles(rotations: np.ndarray, axes: np.ndarray) -> np.ndarray:
    """Twist (radians, [−π, π)) of unit quaternions (…, 4) about unit ``axes`` (…, 3) in their own frame.

    The twist of the swing–twist split ``q = swing · twist``, ``twist`` about the axis.
    """
    axes = np.asarray(axes, dtype=np.float64)
    axes = axes / np.linalg.norm(axes, axis=-1, keepdims=True)
    along = np.sum(rotations[..., :3] * axes, axis=-1)
    return quat.wrap_angle(2.0 * np.arctan2(along, rotations[..., 3]))


def with_twist(rotations: np.ndarray, axes: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """``rotations`` (…, 4) with their twist about unit ``axes`` (…, 3) replaced by ``angles`` (…) radians.

    The swing (where the axis points) is kept: ``swing · twist(angle)``.
    """
    axes = np.asarray(axes, dtype=np.float64)
    axes = axes / np.linalg.norm(axes, axis=-1, keepdims=True)
    current = twist_angles(rotations, axes)
    swing = quat.multiply(rotations, quat.from_axis_angle(axes, -current))
    return quat.normalize(quat.multiply(swing, quat.from_axis_angle(axes, np.asarray(angles, dtype=np.float64))))


def _is_descendant(parents: np.ndarray, joint: int, ancestor: int) -> bool:
    joint = parents[joint]
    while joint >= 0:
        if joint == ancestor:
            return True
        joint = parents[joint]
    return False


def bone_child(skeleton: Skeleton, joint: int, mapped, source_parents=None, pairs=None, *, positions=None,
               children=None) -> int | None:
    """The joint the bone of ``joint`` points at: the nearest mapped descendant (whose partner, with
    ``pairs``, descends from the joint's partner in the source), the one most along the incoming bone
    when there are several (the spine, not a clavicle; the middle finger), else the first child with a
    nonzero offset; None for an end joint. ``positions`` (the rest pose's, (J, 3)) and ``children``
    (:meth:`Skeleton.children`) may be passed when the caller has them."""
    positions = skeleton.rest_world_positions() if positions is None else positions
    children = skeleton.children() if children is None else children
    candidates = []
    stack = list(children[joint])
    while stack:
        child = stack.pop()
        if child in mapped and np.linalg.norm(positions[child] - positions[joint]) > 1e-6:
            if pairs is None or _is_descendant(source_parents, pairs[child], pairs[joint]):
                candidates.append(child)
            continue
        stack.extend(children[child])
    if not candidates:
        offsets = [child for child in children[joint] if np.linalg.norm(skeleton.rest_translations[child]) > 1e-6]
        return offsets[0] if offsets else None
    if len(candidates) == 1:
        return candidates[0]
    parent = skeleton.parents[joint]
    incoming = positions[joint] - positions[parent] if parent >= 0 else np.array([0.0, 1.0, 0.0])
    incoming = incoming / max(np.linalg.norm(incoming), 1e-12)
    return max(candidates, key=lambda c: float(np.dot(positions[c] - positions[joint], incoming)
                                               / np.linalg.norm(positions[c] - positions[joint])))


def _rest_world(skeleton: Skeleton) -> tuple[np.ndarray, np.ndarray]:
    rotations, positions = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    return rotations[0], positions[0]


def axis_in_joint(rest_world: np.ndarray, positions: np.ndarray, joint: int, child: int) -> np.ndarray | None:
    """Unit bone direction from ``joint`` to ``child`` in the joint's rest frame; None for a zero-length bone.
    ``rest_world`` (J, 4) and ``positions`` (J, 3) are the rest pose's world rotations and positions."""
    bone = positions[child] - positions[joint]
    if np.linalg.norm(bone) < 1e-6:
        return None
    return quat.rotate(quat.conjugate(rest_world[joint]), bone / np.linalg.norm(bone))


def bone_axes(source: Skeleton, target: Skeleton, pairs: dict[int, int], target_hanim=None) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Target joint → (its unit bone axis in its rest frame, the partner's in the source joint's rest frame).

    The bone runs to :func:`bone_child` (mapped joints, partners in the same
    chain in both skeletons). Where the source has no bone to the same child
    (an end joint), the target's bone direction at rest stands in, in the
    source joint's rest frame. Roots and ``humanoid_root`` are left out: their
    rotation is the body's heading, not a twist; joints without a bone too.
    """
    names = tuple(target_hanim) if target_hanim is not None else ("",) * target.joint_count
    target_rest_world, target_positions = _rest_world(target)
    source_rest_world, source_positions = _rest_world(source)
    mapped = set(pairs)
    children = target.children()
    axes = {}
    for joint in sorted(mapped):
        if target.parents[joint] < 0 or names[joint] == "humanoid_root":
            continue
        child = bone_child(target, joint, mapped, source.parents, pairs, positions=target_positions, children=children)
        if child is None:
            continue
        axis = axis_in_joint(target_rest_world, target_positions, joint, child)
        if axis is None:
            continue
        partner = pairs[joint]
        source_axis = axis_in_joint(source_rest_world, source_positions, partner, pairs[child]) if child in pairs else None
        if source_axis is None:
            source_axis = quat.rotate(quat.conjugate(source_rest_world[partner]), quat.rotate(target_rest_world[joint], axis))
        axes[joint] = (axis, source_axis)
    return axes


def transfer_twists(target: Skeleton, target_local: np.ndarray, source: Skeleton, source_local: np.ndarray,
                    pairs: dict[int, int], joints, axes: dict[int, tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """Target local rotations (F, Jt, 4) whose ``joints`` twist about their bones as their source partners do.

    ``target_local`` (F, Jt, 4) and ``source_local`` (F, Js, 4) are joint-local
    rotations at the same frames; ``axes`` come from :func:`bone_axes`. Each
    of ``joints`` keeps its swing relative to its rest and takes the source
    partner's rest-relative twist about the partner's bone. Parents first:
    every other mapped joint takes the local rotation that keeps the world
    rotation it had, so bone directions (and joint positions) are unchanged
    and only the rotations about the bones move; joints without a partner
    keep their local rotation (they follow their parent, as in the transfer).
    """
    joints = set(int(joint) for joint in joints if joint in axes)
    if not joints:
        return target_local
    frame_count = target_local.shape[0]
    zero = np.zeros((frame_count, target.joint_count, 3))
    wanted_world, _ = forward_kinematics(target.parents, target_local, zero)
    result = target_local.copy()
    world = np.empty_like(wanted_world)
    # Only joints at or below a twisted joint change.
    affected = np.zeros(target.joint_count, dtype=bool)
    for joint in range(target.joint_count):
        parent = target.parents[joint]
        affected[joint] = joint in joints or (parent >= 0 and affected[parent])
    for level in depth_levels(target.parents):
        unchanged = level[~affected[level]]
        world[:, unchanged] = wanted_world[:, unchanged]
        level = level[affected[level]]
        if level.size == 0:
            continue
        parents = target.parents[level]
        # An affected joint below a root always has a parent here; roots are never twisted (bone_axes).
        parent_world = world[:, parents]
        keeps_world = np.array([joint in pairs for joint in level])
        local = np.where(keeps_world[None, :, None], quat.multiply(quat.conjugate(parent_world), wanted_world[:, level]),
                         target_local[:, level])
        twisted = np.array([joint in joints for joint in level])
        if np.any(twisted):
            chosen = level[twisted]
            rest = target.rest_rotations[chosen]
            delta = quat.multiply(quat.conjugate(rest)[None], local[:, twisted])
            target_axes = np.array([axes[joint][0] for joint in chosen])
            source_axes = np.array([axes[joint][1] for joint in chosen])
            partners = np.array([pairs[joint] for joint in chosen], dtype=np.int64)
            source_delta = quat.multiply(quat.conjugate(source.rest_rotations[partners])[None], source_local[:, partners])
            angles = twist_angles(source_delta, np.broadcast_to(source_axes, source_delta.shape[:-1] + (3,)))
            delta = with_twist(delta, np.broadcast_to(target_axes, delta.shape[:-1] + (3,)), angles)
            local[:, twisted] = quat.multiply(rest[None], delta)
        result[:, level] = local
        world[:, level] = quat.multiply(parent_world, local)
    return quat.make_continuous(result)
