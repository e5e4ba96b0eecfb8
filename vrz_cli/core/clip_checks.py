"""Pose-plausibility checks of one clip on its own (no source clip), pure numpy: ``vrz validate --motion``.

:mod:`vrz_cli.core.plausibility` compares a retargeted clip with its source
(``retarget --report``). An asset's clip alone can still be held against
what a body does; these checks use that module's measures and limits:

* **twist**: the local twist of every joint with an H-Anim name about its
  bone axis, relative to its rest rotation, against the anatomical limit
  (:data:`~vrz_cli.core.plausibility.TWIST_LIMITS_DEG`);
* **floor**: the skinned mesh's lowest point per foot during the foot's
  contacts, and anything below the floor
  (:func:`~vrz_cli.core.plausibility.measure_floor`; the skinning is
  :func:`skinned_floor_heights`);
* **speed**: the largest per-frame joint speed in leg lengths per second,
  against :data:`SPEED_LIMIT_LEGS_PER_S`;
* **calibration**: a leading calibration frame (:mod:`vrz_cli.core.calibration`).

The comparisons with a source (orientation of pelvis and head, hands and
feet relative to the pelvis, twist over the source's) need the source and
stay with ``retarget --report``.

Skel space, Y up, metres, seconds; quaternions x, y, z, w.
"""

from __future__ import annotations

import numpy as np

from vrz_cli.core.motion import point_speeds
from vrz_cli.core.plausibility import (
    FloorHeights,
    Limits,
    Track,
    _axis_in_joint,
    _bone_child,
    _rest_world,
    floor_heights,
    join_floor_heights,
    twist_angles,
)
from vrz_cli.core import quat
from vrz_cli.core.skeleton import trs_matrices
from vrz_cli.core.skinning import skin_points, skinning_matrices

__all__ = ["SPEED_LIMIT_LEGS_PER_S", "fastest_joint", "skinned_floor_heights", "twists_beyond_limits"]

SPEED_LIMIT_LEGS_PER_S = 25.0
"""The fastest a joint plausibly moves, leg lengths per second (~23 m/s on a 0.9 m leg: a sprinter's swinging
foot or a thrower's hand, not more). The shared CMU, fairmotion and bundled clips peak at 5–12; CMU's
calibration jump at 88–111; CMU 16_23's right arm dropping out of its held T-pose (frames 3 → 4, the end of
its calibration segment) at 52."""


def twists_beyond_limits(track: Track, limits: Limits | None = None) -> tuple[dict, list[str]]:
    """Per joint with an anatomical limit: its largest |local twist| (degrees) about the bone axis, and a
    warning for each joint beyond its limit. The root (the body's heading) is not a twist."""
    limits = limits or Limits()
    skeleton = track.skeleton
    rest_world, positions = _rest_world(skeleton)
    every_joint = set(range(skeleton.joint_count))
    result, warnings = {}, []
    for joint, name in enumerate(track.hanim):
        limit = limits.twist_limits_deg.get(name)
        if limit is None or skeleton.parents[joint] < 0 or name == "humanoid_root":
            continue
        child = _bone_child(skeleton, joint, every_joint)
        axis = None if child is None else _axis_in_joint(skeleton, rest_world, positions, joint, child)
        if axis is None:
            continue
        delta = quat.multiply(quat.conjugate(skeleton.rest_rotations[joint])[None], track.local_rotations[:, joint])
        twist = np.degrees(np.abs(twist_angles(delta, axis)))
        worst = int(np.argmax(twist))
        result[name] = {"max_deg": round(float(twist[worst]), 2), "frame": worst, "anatomical_limit_deg": limit}
        if twist[worst] > limit:
            warnings.append(f"{name}: local twist {twist[worst]:.1f}° at frame {worst} beyond the anatomical {limit:g}°")
    return result, warnings


def fastest_joint(track: Track, leg: float, limit: float = SPEED_LIMIT_LEGS_PER_S) -> tuple[dict, list[str]]:
    """The largest per-frame joint speed (leg lengths per second) of ``track``, and a warning above ``limit``.

    ``leg`` is the leg length in metres (:func:`vrz_cli.core.motion.leg_length`).
    """
    if track.frame_count < 2 or track.skeleton.joint_count == 0 or not leg > 0.0:
        return {}, []
    speeds = point_speeds(track.world_positions, track.frames_per_second) / leg
    frame, joint = np.unravel_index(int(np.argmax(speeds)), speeds.shape)
    name = track.hanim[joint] or track.skeleton.joint_names[joint]
    fastest = float(speeds[frame, joint])
    result = {"max_legs_per_s": round(fastest, 3), "max_mps": round(fastest * leg, 3), "joint": name, "frame": int(frame)}
    warnings = []
    if fastest > limit:
        warnings.append(f"{name} moves at {fastest:.1f} leg lengths/s ({fastest * leg:.1f} m/s) at frame {frame} "
                        f"(limit {limit:g})")
    return result, warnings


def _below(parents: np.ndarray, joint: int, ancestor: int) -> bool:
    """Whether ``joint`` is ``ancestor`` or below it."""
    while joint >= 0:
        if joint == ancestor:
            return True
        joint = parents[joint]
    return False


def skinned_floor_heights(meshes, bind: np.ndarray | None, skeleton, feet: dict, world_rotations: np.ndarray,
                          world_positions: np.ndarray) -> FloorHeights | None:
    """Lowest skinned point per frame, overall and per foot, of ``meshes`` posed by a world pose (F, J, ·).

    ``meshes`` are :class:`~vrz_cli.core.mesh.SkinnedMesh` objects bound to
    the skeleton, ``bind`` their (J, 4, 4) bind transforms, ``feet`` side →
    (hip, knee, ankle) joints. A foot's vertices are those its ankle and the
    ankle's descendants carry with half their weight or more. Frames are
    skinned a slice at a time, which bounds the memory whatever the clip's
    length. None without meshes or bind transforms.
    """
    if not meshes or bind is None:
        return None
    inverse_bind = np.linalg.inv(bind)
    descendants = {side: [joint for joint in range(skeleton.joint_count) if _below(skeleton.parents, joint, chain[2])]
                   for side, chain in feet.items()}
    foot_vertices = [{side: np.flatnonzero(np.where(np.isin(mesh.joint_indices, joints), mesh.joint_weights, 0.0).sum(axis=1) >= 0.5)
                      for side, joints in descendants.items()} for mesh in meshes]
    frames_per_slice = max(1, (1 << 21) // max(1, sum(len(mesh.points) for mesh in meshes)))
    parts = []
    for start in range(0, world_rotations.shape[0], frames_per_slice):
        frames = slice(start, start + frames_per_slice)
        matrices = skinning_matrices(trs_matrices(world_positions[frames], world_rotations[frames]), inverse_bind)
        pieces = [floor_heights(skin_points(mesh.points, mesh.joint_indices, mesh.joint_weights, matrices), vertices)
                  for mesh, vertices in zip(meshes, foot_vertices)]
        sides = {side for piece in pieces for side in piece.feet}
        parts.append(FloorHeights(np.min([piece.lowest for piece in pieces], axis=0),
                                  {side: np.min([piece.feet[side] for piece in pieces if side in piece.feet], axis=0)
                                   for side in sides}))
    return join_floor_heights(parts)
