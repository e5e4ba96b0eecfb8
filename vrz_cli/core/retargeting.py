"""Motion retargeting between skeletons, pure numpy (VRZula's method plus footskate cleanup).

Inputs are :class:`~vrz_cli.core.skeleton.Skeleton` rest poses and joint-local
animation arrays: translations (F, J, 3) in metres, rotations (F, J, 4,
x y z w), skel space Y up. Nothing here knows about USD.

The method:

1. **Rest-pose alignment.** For every mapped target joint an alignment
   rotation ``C`` turns the source's rest bone directions (to the mapped
   children) onto the target's: with two or more non-collinear child bones,
   the best-fit rotation of all of them (Kabsch); with one, the swing about
   ``n_s × n_t`` followed by a twist about ``n_t``. The twist is the projection
   of ``log(q_t · (swing · q_s)⁻¹)`` onto ``n_t`` when the source's rest
   rotations define frames (characters); BVH rests are all identity and define
   no twist, so the heuristic there keeps the child's plane (the plane of this
   bone and the next mapped bone maps onto the target's), or no twist when
   both bones are collinear.
2. **Transfer.** A mapped target joint takes the source's world rotation
   change from its aligned rest: ``W_t = W_s · W_s0⁻¹ · C⁻¹ · W_t0``. Joints
   without a partner keep their rest rotation; chains of different length map
   by their mapped ends, the local rotations absorb the difference.
3. **Root.** The root translation is scaled by the leg-length ratio (thigh +
   shank, target / source), measured from the ground plane.
4. **Footskate cleanup.** Foot contacts are detected from ankle height and
   speed, thresholds scaled by leg length; during a contact the ankle is
   pinned at its mean position (blended in and out over a few frames) with the
   analytical two-bone IK of :mod:`vrz_cli.core.ik`, which keeps each frame's knee
   swivel, and the foot keeps its world orientation.

There is no spacetime optimisation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import ik
from vrz_cli.core import motion
from vrz_cli.core import quat
from vrz_cli.errors import BadDataError
from vrz_cli.core.skeleton import Skeleton, depth_levels, forward_kinematics, partial_forward_kinematics

FOOT_CHAINS = {"left": ("l_hip", "l_knee", "l_talocrural"), "right": ("r_hip", "r_knee", "r_talocrural")}
_BLEND_FRAMES_SECONDS = 0.06


@dataclass(frozen=True)
class Correspondence:
    """Target joint index → source joint index pairs, plus what could not be paired."""

    pairs: dict[int, int]
    unmapped_target: tuple[str, ...]
    unmapped_source: tuple[str, ...]
    ambiguous: tuple[str, ...] = ()


def correspond(source_names, source_hanim, target_names, target_hanim, explicit: dict[str, str] | None = None) -> Correspondence:
    """Pair joints by shared H-Anim names, or by ``explicit`` target → source joint names."""
    source_index = {name: index for index, name in enumerate(source_names)}
    pairs: dict[int, int] = {}
    ambiguous: list[str] = []
    if explicit:
        target_index = {name: index for index, name in enumerate(target_names)}
        for target_name, source_name in explicit.items():
            pairs[target_index[target_name]] = source_index[source_name]
    else:
        by_hanim: dict[str, list[int]] = {}
        for index, name in enumerate(source_hanim):
            if name:
                by_hanim.setdefault(name, []).append(index)
        for index, name in enumerate(target_hanim):
            candidates = by_hanim.get(name, []) if name else []
            if len(candidates) == 1:
                pairs[index] = candidates[0]
            elif len(candidates) > 1:
                ambiguous.append(target_names[index])
    used = set(pairs.values())
    return Correspondence(
        pairs=pairs,
        unmapped_target=tuple(name for index, name in enumerate(target_names) if index not in pairs),
        unmapped_source=tuple(name for index, name in enumerate(source_names) if index not in used),
        ambiguous=tuple(ambiguous),
    )


def _is_ancestor(parents: np.ndarray, ancestor: int, joint: int) -> bool:
    while joint >= 0:
        if joint == ancestor:
            return True
        joint = parents[joint]
    return False


def _nearest_mapped_ancestor(parents: np.ndarray, joint: int, mapped: set[int]) -> int:
    joint = parents[joint]
    while joint >= 0 and joint not in mapped:
        joint = parents[joint]
    return joint


def _kabsch(source_directions: np.ndarray, target_directions: np.ndarray) -> np.ndarray:
    """The rotation (x y z w) best turning unit ``source_directions`` onto ``target_directions``."""
    covariance = target_directions.T @ source_directions
    u, _, vt = np.linalg.svd(covariance)
    correction = np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt)) or 1.0])
    return quat.from_matrix(u @ correction @ vt)


def _twist_about(axis: np.ndarray, angle: float) -> np.ndarray:
    return quat.from_axis_angle(axis / np.linalg.norm(axis), angle)


def _plane_twist(axis: np.ndarray, swung_normal: np.ndarray, target_normal: np.ndarray) -> float:
    """Angle about ``axis`` that turns ``swung_normal`` onto ``target_normal`` (both projected)."""
    axis = axis / np.linalg.norm(axis)
    a = swung_normal - axis * np.dot(swung_normal, axis)
    b = target_normal - axis * np.dot(target_normal, axis)
    if np.linalg.norm(a) < 1e-9 or np.linalg.norm(b) < 1e-9:
        return 0.0
    return float(np.arctan2(np.dot(axis, np.cross(a, b)), np.dot(a, b)))


def alignment_rotations(source: Skeleton, target: Skeleton, pairs: dict[int, int]) -> dict[int, np.ndarray]:
    """Alignment rotation ``C`` (x y z w, world) of every mapped target joint; see the module docstring."""
    source_world_rotations, source_positions = forward_kinematics(source.parents, source.rest_rotations[None], source.rest_translations[None])
    target_world_rotations, target_positions = forward_kinematics(target.parents, target.rest_rotations[None], target.rest_translations[None])
    source_world_rotations, source_positions = source_world_rotations[0], source_positions[0]
    target_world_rotations, target_positions = target_world_rotations[0], target_positions[0]
    source_defines_twist = not np.allclose(np.abs(source.rest_rotations[:, 3]), 1.0, atol=1e-9)
    mapped = set(pairs)
    children: dict[int, list[int]] = {joint: [] for joint in mapped}
    for joint in mapped:
        ancestor = _nearest_mapped_ancestor(target.parents, joint, mapped)
        if ancestor >= 0 and _is_ancestor(source.parents, pairs[ancestor], pairs[joint]):
            children[ancestor].append(joint)
    alignments: dict[int, np.ndarray] = {}
    for joint in sorted(mapped, key=lambda j: (len(_chain(target.parents, j)), j)):
        partner = pairs[joint]
        source_bones, target_bones = [], []
        for child in children[joint]:
            source_bone = source_positions[pairs[child]] - source_positions[partner]
            target_bone = target_positions[child] - target_positions[joint]
            if np.linalg.norm(source_bone) > 1e-9 and np.linalg.norm(target_bone) > 1e-9:
                source_bones.append(source_bone / np.linalg.norm(source_bone))
                target_bones.append(target_bone / np.linalg.norm(target_bone))
        if len(source_bones) >= 2 and np.linalg.matrix_rank(np.array(source_bones), tol=1e-6) >= 2:
            alignments[joint] = _kabsch(np.array(source_bones), np.array(target_bones))
            continue
        if not source_bones:
            ancestor = _nearest_mapped_ancestor(target.parents, joint, mapped)
            alignments[joint] = alignments.get(ancestor, quat.IDENTITY.copy())
            continue
        n_s, n_t = source_bones[0], target_bones[0]
        swing = quat.between_vectors(n_s, n_t)
        twist = 0.0
        if source_defines_twist:
            residual = quat.multiply(target_world_rotations[joint], quat.conjugate(quat.multiply(swing, source_world_rotations[partner])))
            twist = 2.0 * float(np.dot(quat.log(residual), n_t))
        else:
            child = children[joint][0]
            grandchildren = children.get(child, [])
            if grandchildren:
                next_source = source_positions[pairs[grandchildren[0]]] - source_positions[pairs[child]]
                next_target = target_positions[grandchildren[0]] - target_positions[child]
                twist = _plane_twist(n_t, quat.rotate(swing, np.cross(n_s, next_source)), np.cross(n_t, next_target))
        alignments[joint] = quat.multiply(_twist_about(n_t, twist), swing)
    return alignments


def _chain(parents: np.ndarray, joint: int) -> list[int]:
    chain = []
    while joint >= 0:
        chain.append(joint)
        joint = parents[joint]
    return chain


def leg_length(skeleton: Skeleton, hanim_names) -> float:
    """Mean thigh + shank length (metres) of the skeleton's H-Anim legs, from the rest pose."""
    positions = skeleton.rest_world_positions()
    lookup = {name: index for index, name in enumerate(hanim_names) if name}
    legs = []
    for hip, knee, ankle in FOOT_CHAINS.values():
        if hip in lookup and knee in lookup and ankle in lookup:
            a, b, c = positions[lookup[hip]], positions[lookup[knee]], positions[lookup[ankle]]
            legs.append((b - a, c - b))
    if not legs:
        raise BadDataError("skeleton has no H-Anim legs (l_hip/l_knee/l_talocrural) to measure leg length")
    return motion.leg_length(legs)


def foot_joints(hanim_names) -> dict[str, tuple[int, int, int]]:
    lookup = {name: index for index, name in enumerate(hanim_names) if name}
    return {side: tuple(lookup[name] for name in chain) for side, chain in FOOT_CHAINS.items() if all(name in lookup for name in chain)}


CONTACT_HEIGHT_FACTOR = 0.12
"""An ankle is in contact within this many leg lengths of its ground level (:func:`vrz_cli.core.motion.foot_contacts`).

Looser than the motion graphs' 0.06 (:mod:`vrz_cli.graph.contacts`): the
footskate cleanup pins every frame an ankle is near the floor, and only the
ankle is tested (no toe), whose height varies more from heel strike to push-off.
"""

CONTACT_SPEED_FACTOR = 0.6
"""An ankle in contact moves no faster than this many leg lengths per second."""


def detect_contacts(ankle_positions: np.ndarray, frames_per_second: float, leg: float) -> np.ndarray:
    """(F,) booleans: the ankle (F, 3), metres, is in contact (:func:`vrz_cli.core.motion.foot_contacts` at the retargeting's thresholds)."""
    return motion.foot_contacts(ankle_positions, frames_per_second, leg, height_factor=CONTACT_HEIGHT_FACTOR,
                                speed_factor=CONTACT_SPEED_FACTOR)


def contact_slip(ankle_positions: np.ndarray, contacts: np.ndarray, frames_per_second: float) -> float:
    """Mean horizontal ankle speed (m/s) over consecutive contact frames; 0 without contacts."""
    both = contacts[1:] & contacts[:-1]
    if not np.any(both):
        return 0.0
    steps = np.diff(ankle_positions[:, [0, 2]], axis=0)[both]
    return float(np.mean(np.linalg.norm(steps, axis=1)) * frames_per_second)


def transfer(source: Skeleton, source_translations: np.ndarray, source_rotations: np.ndarray, target: Skeleton,
             correspondence: Correspondence, *, source_root: int, target_root: int, leg_ratio: float,
             source_ground: float, target_ground: float, source_pose=None) -> tuple[np.ndarray, np.ndarray]:
    """Steps 1–3 of the module docstring: target local translations and rotations (F, Jt, ·).

    ``source_pose`` is the source's ``forward_kinematics`` result when the caller has it already.
    """
    pairs = correspondence.pairs
    frame_count = source_rotations.shape[0]
    if source_pose is None:
        source_pose = forward_kinematics(source.parents, source_rotations, source_translations)
    source_world, source_positions = source_pose
    source_rest_world, _ = forward_kinematics(source.parents, source.rest_rotations[None], source.rest_translations[None])
    target_rest_world, target_rest_positions = forward_kinematics(target.parents, target.rest_rotations[None], target.rest_translations[None])
    alignments = alignment_rotations(source, target, pairs)
    mapped_target = np.array(sorted(pairs), dtype=np.int64)
    mapped_source = np.array([pairs[joint] for joint in mapped_target], dtype=np.int64)
    offsets = quat.multiply(
        quat.multiply(quat.conjugate(source_rest_world[0, mapped_source]), quat.conjugate(np.array([alignments[j] for j in mapped_target]))),
        target_rest_world[0, mapped_target],
    )
    mapped_world = quat.multiply(source_world[:, mapped_source], offsets[None])
    target_world = np.empty((frame_count, target.joint_count, 4))
    # Joints outside every path from a root to a mapped joint (fingers and face
    # joints without partners) keep their rest rotation and need no world pose.
    target_local = np.broadcast_to(target.rest_rotations, (frame_count, target.joint_count, 4)).copy()
    is_mapped = np.zeros(target.joint_count, dtype=bool)
    is_mapped[mapped_target] = True
    on_mapped_path = np.zeros(target.joint_count, dtype=bool)
    for joint in mapped_target:
        while joint >= 0 and not on_mapped_path[joint]:
            on_mapped_path[joint] = True
            joint = target.parents[joint]
    target_world[:, mapped_target] = mapped_world
    for level in depth_levels(target.parents):
        level = level[on_mapped_path[level]]
        if level.size == 0:
            continue
        parents = target.parents[level]
        has_parent = parents >= 0
        parent_world = np.where(has_parent[None, :, None], target_world[:, np.maximum(parents, 0)], quat.IDENTITY)
        mapped_here = is_mapped[level]
        rest_local = np.broadcast_to(target.rest_rotations[level], (frame_count, len(level), 4))
        local = np.where(mapped_here[None, :, None], quat.multiply(quat.conjugate(parent_world), target_world[:, level]), rest_local)
        target_local[:, level] = local
        target_world[:, level] = np.where(mapped_here[None, :, None], target_world[:, level], quat.multiply(parent_world, rest_local))
    translations = np.broadcast_to(target.rest_translations, (frame_count, target.joint_count, 3)).copy()
    root_world = source_positions[:, source_root]
    scaled = np.empty_like(root_world)
    scaled[:, [0, 2]] = leg_ratio * root_world[:, [0, 2]]
    scaled[:, 1] = target_ground + leg_ratio * (root_world[:, 1] - source_ground)
    root_parent = target.parents[target_root]
    if root_parent < 0:
        translations[:, target_root] = scaled
    else:
        # The mapped root sits below unmapped joints (an armature): express its
        # world position in the parent's frame, which keeps its rest pose.
        _, parent_positions = partial_forward_kinematics(target.parents, target_local, translations, [root_parent])
        translations[:, target_root] = quat.rotate(quat.conjugate(target_world[:, root_parent]), scaled - parent_positions[:, root_parent])
    target_local[:, on_mapped_path] = quat.make_continuous(target_local[:, on_mapped_path])
    return translations, target_local


def cleanup_footskate(target: Skeleton, translations: np.ndarray, rotations: np.ndarray, feet: dict[str, tuple[int, int, int]],
                      frames_per_second: float, leg: float, ground: float, *, pole=(0.0, 0.0, 1.0),
                      pose=None) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Pin the ankles during detected contacts with two-bone IK; returns new rotations and the contacts.

    ``pose`` is ``forward_kinematics`` of the input when the caller has it already.
    """
    rotations = rotations.copy()
    world_rotations, world_positions = pose if pose is not None else forward_kinematics(target.parents, rotations, translations)
    contacts: dict[str, np.ndarray] = {}
    blend = max(1, int(round(_BLEND_FRAMES_SECONDS * frames_per_second)))
    frame_count = rotations.shape[0]
    for side, (hip, knee, ankle) in feet.items():
        ankle_positions = world_positions[:, ankle]
        flags = detect_contacts(ankle_positions, frames_per_second, leg)
        contacts[side] = flags
        if not np.any(flags):
            continue
        goals = ankle_positions.copy()
        weights = np.zeros(frame_count)
        edges = np.flatnonzero(np.diff(np.concatenate(([0], flags.astype(np.int8), [0]))))
        for start, stop in zip(edges[0::2], edges[1::2]):
            pinned = ankle_positions[start:stop].mean(axis=0)
            lower, upper = max(0, start - blend), min(frame_count, stop + blend)
            frames = np.arange(lower, upper)
            ramp = np.clip(np.minimum(frames - (start - blend), (stop - 1 + blend) - frames) / blend, 0.0, 1.0)
            ramp = ramp * ramp * (3.0 - 2.0 * ramp)
            stronger = ramp > weights[frames]
            weights[frames[stronger]] = ramp[stronger]
            goals[frames[stronger]] = pinned
        active = np.flatnonzero(weights > 0)
        goal = ankle_positions[active] + weights[active, None] * (goals[active] - ankle_positions[active])
        parent = target.parents[hip]
        parent_world = world_rotations[active, parent] if parent >= 0 else None
        solution = ik.solve_two_bone(
            world_positions[active, hip], world_positions[active, knee], ankle_positions[active],
            world_rotations[active, hip], world_rotations[active, knee], goal,
            pole_direction=np.broadcast_to(np.asarray(pole, dtype=np.float64), goal.shape),
            goal_rotation=world_rotations[active, ankle], parent_world_rotation=parent_world,
        )
        rotations[active, hip] = solution.hip_local_rotation
        rotations[active, knee] = solution.knee_local_rotation
        if solution.ankle_local_rotation is not None:
            rotations[active, ankle] = solution.ankle_local_rotation
    return quat.make_continuous(rotations), contacts
