"""Soles for retargeting: the points of a foot that meet the floor, pure numpy.

A retarget that places the ankle leaves the foot's mesh wherever the ankle's
height puts it: a heel strike or a toe-off tips the foot, and the heel or
the toes go up to 4 cm into the floor while the ankle stands where it
should. The footskate cleanup (:func:`vrz_cli.core.retargeting.cleanup_footskate`)
places the **sole** instead: the lowest of a set of points carried by the
foot, taken from the target's skinned mesh (or, without a mesh, points on
the floor below the foot joints at rest).

A :class:`Sole` holds each point's joint influences and its position in each
influencing joint's bind frame, so that posing it is linear blend skinning
of those few points (:func:`sole_points`) for any pose. Positions in metres,
skel space, Y up; quaternions x y z w.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import ik
from vrz_cli.core import motion
from vrz_cli.core import quat
from vrz_cli.core.skeleton import Skeleton, forward_kinematics, partial_forward_kinematics

SOLE_POINTS = 384
"""At most this many points per foot (a spread subset of the mesh's lowest foot vertices)."""


@dataclass(frozen=True, eq=False)
class Sole:
    """Points of one foot: joint indices and weights (P, K) and each point in each
    influence's bind frame (P, K, 3), metres; ``rest_lowest`` the lowest point's
    height in the skeleton's rest pose (skel-space Y)."""

    joints: np.ndarray
    weights: np.ndarray
    offsets: np.ndarray
    rest_lowest: float

    @property
    def count(self) -> int:
        return int(self.joints.shape[0])


def descendants(parents: np.ndarray, joint: int) -> np.ndarray:
    """``joint`` and every joint below it (indices, ascending)."""
    below = np.zeros(len(parents), dtype=bool)
    for index in range(len(parents)):
        walk = index
        while walk >= 0 and not below[index]:
            below[index] = walk == joint
            walk = parents[walk]
    return np.flatnonzero(below)


def foot_weights(joint_indices: np.ndarray, joint_weights: np.ndarray, foot: np.ndarray) -> np.ndarray:
    """(V,) each vertex's total skinning weight on the joints ``foot`` (ankle and below)."""
    return np.where(np.isin(joint_indices, foot), joint_weights, 0.0).sum(axis=1)


def _spread(points: np.ndarray, limit: int) -> np.ndarray:
    """Indices of at most ``limit`` of ``points`` (N, 3) that cover them: the lowest of each cell of a grid sized to fit."""
    if len(points) <= limit:
        return np.arange(len(points))
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.maximum(high - low, 1e-6)
    # Cells of ~equal count: the grid's cell size from the box's volume over the limit.
    cell = float(np.cbrt(np.prod(span) / limit))
    # Lowest first, so that each cell keeps its lowest point.
    order = np.argsort(points[:, 1], kind="stable")
    while True:
        keys = np.floor((points[order] - low) / cell).astype(np.int64)
        _, first = np.unique(keys, axis=0, return_index=True)
        if len(first) <= limit:
            return np.sort(order[first])
        cell *= 1.25


def sole_from_mesh(meshes, inverse_bind: np.ndarray, rest_world: np.ndarray, foot: np.ndarray, *,
                   height: float, limit: int = SOLE_POINTS) -> Sole | None:
    """The :class:`Sole` of one foot from skinned meshes, or None when no vertex follows the foot.

    ``meshes`` are (points (V, 3) bind pose, skel space; joint indices and
    weights (V, K)) triples; ``inverse_bind`` (J, 4, 4) the joints' inverse
    bind matrices; ``rest_world`` (J, 4, 4) the joints' skel-space transforms
    in the rest pose; ``foot`` the ankle and the joints below it. A vertex
    belongs to the foot when half its weight or more is on ``foot`` (as the
    floor check of :mod:`vrz_cli.core.plausibility` counts it); of those, the
    ones within ``height`` metres of the foot's lowest point at rest are kept,
    a spread subset of at most ``limit``.
    """
    chosen_joints, chosen_weights, chosen_offsets, chosen_heights = [], [], [], []
    for points, joint_indices, joint_weights in meshes:
        points = np.asarray(points, dtype=np.float64)
        joint_indices = np.asarray(joint_indices, dtype=np.int64).reshape(len(points), -1)
        joint_weights = np.asarray(joint_weights, dtype=np.float64).reshape(len(points), -1)
        keep = np.flatnonzero(foot_weights(joint_indices, joint_weights, foot) >= 0.5)
        if keep.size == 0:
            continue
        indices, weights = joint_indices[keep], joint_weights[keep]
        homogeneous = np.concatenate((points[keep], np.ones((keep.size, 1))), axis=1)
        # Each point in each influence's bind frame, then posed by the rest pose (skinned rest).
        offsets = np.einsum("pkij,pj->pki", inverse_bind[indices], homogeneous)[..., :3]
        rest = np.einsum("pk,pki->pi", weights, np.einsum("pkij,pkj->pki", rest_world[indices][..., :3, :3], offsets)
                         + rest_world[indices][..., :3, 3])
        chosen_joints.append(indices)
        chosen_weights.append(weights)
        chosen_offsets.append(offsets)
        chosen_heights.append(rest)
    if not chosen_joints:
        return None
    width = max(item.shape[1] for item in chosen_joints)

    def padded(items, fill):
        return np.concatenate([np.pad(item, [(0, 0), (0, width - item.shape[1])] + [(0, 0)] * (item.ndim - 2),
                                      constant_values=fill) for item in items])

    joints, weights, offsets = padded(chosen_joints, 0), padded(chosen_weights, 0.0), padded(chosen_offsets, 0.0)
    rest = np.concatenate(chosen_heights)
    lowest = float(rest[:, 1].min())
    near = np.flatnonzero(rest[:, 1] <= lowest + height)
    near = near[_spread(rest[near], limit)]
    return Sole(joints[near], weights[near], offsets[near], lowest)


def sole_from_skeleton(skeleton: Skeleton, foot: np.ndarray, floor: float) -> Sole:
    """Without a mesh: one point on the floor (height ``floor``, metres) below each of the ``foot`` joints at
    rest, carried by that joint (an ankle, a ball of the foot)."""
    rotations, positions = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    rotations, positions = rotations[0], positions[0]
    points = positions[foot].copy()
    points[:, 1] = floor
    offsets = quat.rotate(quat.conjugate(rotations[foot]), points - positions[foot])
    return Sole(np.asarray(foot, dtype=np.int64)[:, None], np.ones((len(foot), 1)), offsets[:, None], float(floor))


def sole_points(sole: Sole, world_rotations: np.ndarray, world_positions: np.ndarray) -> np.ndarray:
    """(F, P, 3) the sole's points posed by joint world rotations (F, J, 4) and positions (F, J, 3)."""
    rotations = world_rotations[:, sole.joints]
    placed = world_positions[:, sole.joints] + quat.rotate(rotations, np.broadcast_to(sole.offsets, rotations.shape[:-1] + (3,)))
    return np.einsum("pk,fpki->fpi", sole.weights, placed)


def lowest_heights(sole: Sole, world_rotations: np.ndarray, world_positions: np.ndarray) -> np.ndarray:
    """(F,) the height (skel-space Y, metres) of the sole's lowest point per frame."""
    return sole_points(sole, world_rotations, world_positions)[..., 1].min(axis=1)


SOLE_HEIGHT_FACTOR = 0.1
"""Sole points are the foot's vertices up to this many leg lengths above its lowest point at rest (the
heel's back and the toes' tips come down when the foot tips)."""


def foot_soles(skeleton: Skeleton, feet: dict[str, tuple[int, int, int]], meshes, bind: np.ndarray | None,
               leg: float) -> tuple[dict[str, Sole], float]:
    """Per foot side the :class:`Sole`, and the floor's height (metres, skel-space Y): where the rest pose stands.

    ``feet`` maps a side to its (hip, knee, ankle) joints; ``meshes`` are
    skinned meshes (objects with ``points``, ``joint_indices`` and
    ``joint_weights``, bind pose, skel space) and ``bind`` their (J, 4, 4)
    skel-space bind transforms. A foot is its ankle and every joint below it.
    The floor is the lowest sole point at rest, as the floor check of
    :mod:`vrz_cli.core.plausibility` measures it. Without meshes or bind
    transforms, or where no vertex follows a foot, the soles are points below
    the foot joints at the height of the lowest of them.
    """
    rest_rotations, rest_positions = forward_kinematics(skeleton.parents, skeleton.rest_rotations[None], skeleton.rest_translations[None])
    rest_world = np.broadcast_to(np.eye(4), (skeleton.joint_count, 4, 4)).copy()
    rest_world[:, :3, :3] = quat.to_matrix(rest_rotations[0])
    rest_world[:, :3, 3] = rest_positions[0]
    foot_joints = {side: descendants(skeleton.parents, chain[2]) for side, chain in feet.items()}
    soles: dict[str, Sole] = {}
    if meshes and bind is not None:
        inverse_bind = np.linalg.inv(bind)
        triples = [(mesh.points, mesh.joint_indices, mesh.joint_weights) for mesh in meshes]
        for side, joints in foot_joints.items():
            sole = sole_from_mesh(triples, inverse_bind, rest_world, joints, height=SOLE_HEIGHT_FACTOR * leg)
            if sole is not None:
                soles[side] = sole
    if soles:
        floor = min(sole.rest_lowest for sole in soles.values())
    else:
        floor = float(min((rest_positions[0, joints, 1].min() for joints in foot_joints.values()), default=0.0))
    for side, joints in foot_joints.items():
        if side not in soles:
            soles[side] = sole_from_skeleton(skeleton, joints, floor)
    return soles, floor


CONTACT_HEIGHT_FACTOR = 0.12
"""An ankle is in contact within this many leg lengths of its ground level (:func:`vrz_cli.core.motion.foot_contacts`).

Looser than the motion graphs' 0.06 (:mod:`vrz_cli.graph.contacts`): only the
ankle is tested (no toe), whose height varies more from heel strike to
push-off. Used where no sole is known (the source's contacts, targets
without feet to place).
"""

CONTACT_SPEED_FACTOR = 0.6
"""An ankle in contact moves no faster than this many leg lengths per second."""

SOLE_CONTACT_HEIGHT_FACTOR = 0.065
"""A foot is in contact while its sole's lowest point is within this many leg lengths of the floor
(5.5 cm on an adult, 3.5 cm on Cesium Man), and its ankle no faster than :data:`CONTACT_SPEED_FACTOR`:
tighter than the ankle's 0.12, and measured from the floor, not from the foot's own lowest height."""

_BLEND_FRAMES_SECONDS = 0.06


def detect_contacts(ankle_positions: np.ndarray, frames_per_second: float, leg: float) -> np.ndarray:
    """(F,) booleans: the ankle (F, 3), metres, is in contact (:func:`vrz_cli.core.motion.foot_contacts` at the retargeting's thresholds)."""
    return motion.foot_contacts(ankle_positions, frames_per_second, leg, height_factor=CONTACT_HEIGHT_FACTOR,
                                speed_factor=CONTACT_SPEED_FACTOR)


def sole_contacts(ankle_positions: np.ndarray, sole_heights: np.ndarray, frames_per_second: float, leg: float) -> np.ndarray:
    """(F,) booleans: the foot is planted: its sole's lowest point (heights (F,) above the floor, metres)
    within :data:`SOLE_CONTACT_HEIGHT_FACTOR` leg lengths of the floor, the ankle (F, 3) slow.

    The floor is known, so a foot that never comes down (the free leg of a hop)
    has no contacts, where a percentile of its own height would find some.
    """
    points = np.array(ankle_positions, dtype=np.float64, copy=True)
    points[:, 1] = sole_heights
    return motion.foot_contacts(points, frames_per_second, leg, height_factor=SOLE_CONTACT_HEIGHT_FACTOR,
                                speed_factor=CONTACT_SPEED_FACTOR, speeds=_arrival_or_departure_speeds(ankle_positions, frames_per_second),
                                ground=0.0)


def _arrival_or_departure_speeds(positions: np.ndarray, frames_per_second: float) -> np.ndarray:
    """(F,) the slower of a point's speeds (m/s) into and out of each frame.

    A run's stance lasts a few frames at 24 frames/s; a central difference
    there spans the landing or the push-off and is fast at every frame but
    one. The frame a foot lands on, or leaves from, is slow on one side.
    """
    steps = np.linalg.norm(np.diff(np.asarray(positions, dtype=np.float64), axis=0), axis=-1) * frames_per_second
    if steps.size == 0:
        return np.zeros(len(positions))
    into = np.concatenate((steps[:1], steps))
    out = np.concatenate((steps, steps[-1:]))
    return np.minimum(into, out)


def contact_slip(ankle_positions: np.ndarray, contacts: np.ndarray, frames_per_second: float) -> float:
    """Mean horizontal ankle speed (m/s) over consecutive contact frames; 0 without contacts."""
    both = contacts[1:] & contacts[:-1]
    if not np.any(both):
        return 0.0
    steps = np.diff(ankle_positions[:, [0, 2]], axis=0)[both]
    return float(np.mean(np.linalg.norm(steps, axis=1)) * frames_per_second)


def _pin_weights(flags: np.ndarray, ankle_positions: np.ndarray, blend: int) -> tuple[np.ndarray, np.ndarray]:
    """(F,) pin weights (1 during a contact, smooth ramps of ``blend`` frames either side) and (F, 3) the
    pinned ankle positions (each contact's mean; the ankle itself where no contact pins it)."""
    frame_count = len(flags)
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
    return weights, goals


REACH_FRACTION = 0.995
"""A planted leg stretches to at most this fraction of its length; the pelvis comes down for the rest."""

_DROP_WINDOW_SECONDS = 0.1


def _pelvis_drop(hips: np.ndarray, goals: np.ndarray, reach: np.ndarray, needed: np.ndarray, frames_per_second: float) -> np.ndarray:
    """(F,) how far (metres, ≥ 0) the pelvis comes down so that each leg reaches its goal.

    ``hips`` and ``goals`` (S, F, 3) per leg, ``reach`` (S,) the longest leg
    stretch, ``needed`` (S, F) bools: the frames a leg must reach. The drop is
    the largest over the legs, then held over ±:data:`_DROP_WINDOW_SECONDS`
    and smoothed over the same window, so the pelvis sinks and rises over a
    few frames rather than jumping.
    """
    offset = goals - hips
    across = np.hypot(offset[..., 0], offset[..., 2])
    below = np.sqrt(np.clip(reach[:, None] ** 2 - across ** 2, 0.0, None))
    drop = np.where(needed, np.clip(-offset[..., 1] - below, 0.0, None), 0.0).max(axis=0)
    if not np.any(drop > 0):
        return drop
    window = max(1, int(round(_DROP_WINDOW_SECONDS * frames_per_second)))
    padded = np.pad(drop, window, mode="edge")
    held = np.lib.stride_tricks.sliding_window_view(padded, 2 * window + 1).max(axis=1)
    kernel = 1.0 - np.abs(np.arange(-window, window + 1)) / (window + 1)
    kernel /= kernel.sum()
    return np.convolve(np.pad(held, window, mode="edge"), kernel, mode="valid")


def cleanup_footskate(target: Skeleton, translations: np.ndarray, rotations: np.ndarray, feet: dict[str, tuple[int, int, int]],
                      frames_per_second: float, leg: float, ground: float, *, pole=(0.0, 0.0, 1.0),
                      pose=None, soles: dict[str, Sole] | None = None, floor: float | None = None,
                      root: int | None = None) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """Pin the feet during detected contacts with two-bone IK; returns new translations, rotations and the contacts.

    ``pose`` is ``forward_kinematics`` of the input when the caller has it already.

    With ``soles`` (per foot side, :func:`foot_soles`) and ``floor`` (the
    floor's height, metres, skel-space Y) the sole is placed, not the ankle: a
    foot is in contact while its sole's lowest point is near the floor
    (:func:`sole_contacts`); during a contact the ankle is pinned at its mean
    floor position and raised or lowered so that the lowest sole point touches
    the floor at every frame (heel strike and toe-off tip the foot), and at no
    frame does the sole go below the floor. Where a planted leg cannot reach
    that far down, the ``root`` joint (the pelvis, whose translation is the
    only one changed) comes down, smoothly (:func:`_pelvis_drop`). Without a
    sole a contact is found from the ankle alone (:func:`detect_contacts`) and
    the ankle is pinned at its mean position. The foot keeps its world
    rotation throughout, and the IK keeps each frame's knee swivel.
    """
    rotations = rotations.copy()
    translations = translations.copy()
    world_rotations, world_positions = pose if pose is not None else forward_kinematics(target.parents, rotations, translations)
    contacts: dict[str, np.ndarray] = {}
    blend = max(1, int(round(_BLEND_FRAMES_SECONDS * frames_per_second)))
    plans = {}
    for side, (hip, knee, ankle) in feet.items():
        ankle_positions = world_positions[:, ankle]
        sole = soles.get(side) if soles and floor is not None else None
        heights = None
        if sole is None:
            flags = detect_contacts(ankle_positions, frames_per_second, leg)
        else:
            # The given pose may hold the legs only (toes and shin-weighted joints NaN).
            sole_pose = partial_forward_kinematics(target.parents, rotations, translations, np.unique(sole.joints).tolist())
            heights = lowest_heights(sole, *sole_pose) - floor
            flags = sole_contacts(ankle_positions, heights, frames_per_second, leg)
        contacts[side] = flags
        weights, pinned = _pin_weights(flags, ankle_positions, blend)
        plans[side] = (sole, heights, weights, pinned)

    if root is not None and soles and floor is not None:
        sides = [side for side in feet if plans[side][0] is not None]
        hips = np.array([world_positions[:, feet[side][0]] for side in sides])
        goals = []
        for side in sides:
            _, heights, weights, pinned = plans[side]
            ankle_positions = world_positions[:, feet[side][2]]
            goal = ankle_positions + weights[:, None] * (pinned - ankle_positions)
            goal[:, 1] = ankle_positions[:, 1] - weights * heights
            goals.append(goal)
        goals = np.array(goals)
        reach = np.array([REACH_FRACTION * (np.linalg.norm(target.rest_translations[feet[side][1]])
                                            + np.linalg.norm(target.rest_translations[feet[side][2]])) for side in sides])
        drop = _pelvis_drop(hips, goals, reach, np.array([plans[side][2] > 0 for side in sides]), frames_per_second)
        if np.any(drop > 0):
            parent = target.parents[root]
            down = np.zeros((len(drop), 3))
            down[:, 1] = -drop
            if parent >= 0:
                down = quat.rotate(quat.conjugate(world_rotations[:, parent]), down)
            translations[:, root] += down
            world_rotations, world_positions = forward_kinematics(target.parents, rotations, translations)
            for side in sides:
                sole, heights, weights, pinned = plans[side]
                plans[side] = (sole, heights - drop, weights, pinned)

    for side, (hip, knee, ankle) in feet.items():
        sole, heights, weights, pinned = plans[side]
        ankle_positions = world_positions[:, ankle]
        goal = ankle_positions + weights[:, None] * (pinned - ankle_positions)
        if sole is None:
            active = np.flatnonzero(weights > 0)
        else:
            # Down onto the floor during contacts (blended in and out), and never into it.
            lift = np.maximum(-weights * heights, -heights)
            goal[:, 1] = ankle_positions[:, 1] + lift
            active = np.flatnonzero((weights > 0) | (heights < 0))
        if active.size == 0:
            continue
        parent = target.parents[hip]
        parent_world = world_rotations[active, parent] if parent >= 0 else None

        def solve(goals):
            return ik.solve_two_bone(
                world_positions[active, hip], world_positions[active, knee], ankle_positions[active],
                world_rotations[active, hip], world_rotations[active, knee], goals,
                pole_direction=np.broadcast_to(np.asarray(pole, dtype=np.float64), goals.shape),
                goal_rotation=world_rotations[active, ankle], parent_world_rotation=parent_world,
            )

        solution = solve(goal[active])
        if sole is not None:
            # Sole points weighted partly to the shin move with the knee, not rigidly with the foot:
            # measure once more and correct the height by what is left.
            trial = rotations[active].copy()
            trial[:, hip], trial[:, knee], trial[:, ankle] = (solution.hip_local_rotation, solution.knee_local_rotation,
                                                              solution.ankle_local_rotation)
            trial_pose = partial_forward_kinematics(target.parents, trial, translations[active], np.unique(sole.joints).tolist())
            reached = lowest_heights(sole, *trial_pose) - floor
            corrected = goal[active].copy()
            corrected[:, 1] += heights[active] + lift[active] - reached
            solution = solve(corrected)
        rotations[active, hip] = solution.hip_local_rotation
        rotations[active, knee] = solution.knee_local_rotation
        if solution.ankle_local_rotation is not None:
            rotations[active, ankle] = solution.ankle_local_rotation
    return translations, quat.make_continuous(rotations), contacts
