"""Filling untracked legs of a tracked pose with analytical two-bone IK: pelvis height, feet on the floor.

Orientation sensors on the upper body say nothing about the legs. Each leg
(hip, knee, ankle) is solved by :func:`vrz_cli.core.ik.limb.solve_two_bone`
so that the ankle stands under its hip (the hip's dresspose offset from the
root, turned with the pelvis's heading, its rotation about +Y), at its
dresspose height above the floor (the dresspose's lowest joint, put at
y = 0), the foot flat and turned with the heading, the knee bending forward.
The root stands at ``pelvis_height`` of the leg length above the ankles, so
the knees are slightly bent and a tilting pelvis keeps the feet in reach.

Y up; positions in the skeleton's units; quaternions x, y, z, w.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.core.ik.limb import solve_two_bone
from vrz_cli.core.skeleton import forward_kinematics

__all__ = ["Leg", "fill_legs", "heading_rotations"]

_UP = np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True)
class Leg:
    """Joint indices of one leg: hip, knee, ankle."""

    hip: int
    knee: int
    ankle: int


def heading_rotations(world_rotations: np.ndarray, dress_world: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """(F, 4) rotations about +Y by the heading change of a joint since the dresspose.

    The heading is that of ``forward`` (the body's dresspose forward direction)
    carried by the joint's rotation since the dresspose, projected on the floor.
    """
    change = quat.multiply(world_rotations, quat.conjugate(dress_world))
    carried = quat.rotate(change, np.broadcast_to(forward, world_rotations.shape[:-1] + (3,)))
    angle_now = np.arctan2(carried[..., 0], carried[..., 2])
    angle_dress = np.arctan2(forward[0], forward[2])
    return quat.from_axis_angle(_UP, angle_now - angle_dress)


def fill_legs(parents, rest_translations, rest_rotations, local_rotations, legs, root: int, *,
              pelvis_height: float = 0.97) -> tuple[np.ndarray, np.ndarray]:
    """Legs of (F, J, 4) local rotations solved in place of the dresspose; returns (rotations, translations).

    ``legs``: :class:`Leg` tuples; ``root`` the root joint, whose height is
    set from ``pelvis_height`` (a fraction of the leg length). Returns new (F, J, 4) local rotations and (F, J,
    3) local translations.
    """
    parents = np.asarray(parents, dtype=np.int64)
    rest_translations = np.asarray(rest_translations, dtype=np.float64)
    rest_rotations = quat.normalize(np.asarray(rest_rotations, dtype=np.float64))
    rotations = np.array(local_rotations, dtype=np.float64, copy=True)
    frames = rotations.shape[0]
    translations = np.broadcast_to(rest_translations, (frames, *rest_translations.shape)).copy()
    if not legs:
        return rotations, translations
    dress_world, dress_positions = forward_kinematics(parents, rest_rotations[None], rest_translations[None])
    dress_world, dress_positions = dress_world[0], dress_positions[0]
    # The floor is the dresspose's lowest joint; the feet stand under the hips (a dresspose may splay the
    # legs, as the CMU rest pose does), the ankles at their dresspose height above the floor.
    floor = float(dress_positions[:, 1].min())
    ankle_height = float(np.mean([dress_positions[leg.ankle, 1] for leg in legs])) - floor
    leg_length = float(np.mean([np.linalg.norm(dress_positions[leg.knee] - dress_positions[leg.hip])
                                + np.linalg.norm(dress_positions[leg.ankle] - dress_positions[leg.knee]) for leg in legs]))
    hip_drop = float(np.mean([dress_positions[root, 1] - dress_positions[leg.hip, 1] for leg in legs]))
    translations[:, root, 1] = ankle_height + pelvis_height * leg_length + hip_drop
    if len(legs) >= 2:
        lateral = dress_positions[legs[0].hip] - dress_positions[legs[1].hip]
    else:
        lateral = np.array([1.0, 0.0, 0.0])
    forward = np.cross(lateral, _UP)
    forward[1] = 0.0
    norm = np.linalg.norm(forward)
    forward = forward / norm if norm > 1e-9 else np.array([0.0, 0.0, 1.0])
    world, positions = forward_kinematics(parents, rotations, translations)
    heading = heading_rotations(world[:, root], dress_world[root], forward)
    pole = quat.rotate(heading, np.broadcast_to(forward, (frames, 3)))
    root_xz = positions[:, root] * np.array([1.0, 0.0, 1.0])
    for leg in legs:
        offset = (dress_positions[leg.hip] - dress_positions[root]) * np.array([1.0, 0.0, 1.0])
        goal = root_xz + quat.rotate(heading, np.broadcast_to(offset, (frames, 3)))
        goal[:, 1] = ankle_height
        foot = quat.multiply(heading, dress_world[leg.ankle])
        parent = parents[leg.hip]
        # The knee's hinge is the body's lateral axis, given explicitly: a dresspose leg that is almost
        # straight (or splayed) would otherwise define a hinge in the frontal plane.
        hinge = quat.rotate(quat.conjugate(dress_world[leg.knee]), lateral / max(np.linalg.norm(lateral), 1e-12))
        solution = solve_two_bone(
            positions[:, leg.hip], positions[:, leg.knee], positions[:, leg.ankle],
            world[:, leg.hip], world[:, leg.knee], goal, pole_direction=pole, goal_rotation=foot,
            parent_world_rotation=world[:, parent] if parent >= 0 else None, hinge_axis=hinge,
        )
        rotations[:, leg.hip] = solution.hip_local_rotation
        rotations[:, leg.knee] = solution.knee_local_rotation
        rotations[:, leg.ankle] = solution.ankle_local_rotation
    return rotations, translations
