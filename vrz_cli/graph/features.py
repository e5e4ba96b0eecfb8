"""Posture features and the posture distance of motion graphs, with the joint weights by role.

Pure numpy; conventions as in :mod:`vrz_cli.graph.clip` (Y up, metres,
seconds, quaternions x, y, z, w). The metric is that of Wang and
Bodenheimer (2003) as VRZula formulates it:

* **Posture distance** (W&B eq. 3.5): ``|P, P'| = λ|v − v'| + Σ_i w_i θ_i``.
  ``v`` is the root velocity (m/s) expressed in the root's heading frame, a
  central difference over one analysis frame; nothing depends on the root's
  horizontal position or heading, so the distance is invariant to both.
  ``θ_i = |log(q'_i⁻¹ q_i)|`` is read as the rotation angle between the
  joint-local rotations, ``2·acos|q_i · q'_i|`` in radians (twice
  :func:`vrz_cli.core.quat.log`'s norm); for the root, ``q`` is its tilt. The
  weights ``w`` sum to 1 (see :func:`default_joint_weights`); ``λ`` is
  ``velocity_weight`` in s/m (default 1).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from vrz_cli.errors import UsageError
from vrz_cli.graph.clip import Clip, JointFrames, heading_and_tilt, rotate_xz

__all__ = [
    "ROLE_WEIGHTS",
    "joint_roles",
    "default_joint_weights",
    "hanim_roles",
    "role_weights_for",
    "hanim_joint_weights",
    "resolve_weights",
    "PostureFeatures",
    "posture_features",
    "table_features",
    "feature_distance",
    "posture_distance",
]

ROLE_WEIGHTS: dict[str, float] = {
    "pelvis": 1.0,
    "hip": 1.0,
    "knee": 0.6,
    "spine": 0.6,
    "shoulder": 0.4,
    "elbow": 0.2,
}
"""Relative posture weights by joint role, before normalisation.

The joint set is that of Lee et al. (2002), whose weights Wang and
Bodenheimer (2003) optimised: pelvis, spine, hips, knees, shoulders, elbows;
neck, head, wrists, ankles, toes and fingers get zero. The numbers are vrz's
defaults ranked lower body first; they are not the published table.
``hip``, ``knee``, ``shoulder`` and ``elbow`` are per side; ``spine`` is
shared out over all spine joints.
"""

SPINE_PREFIXES = ("vl", "vt")
"""H-Anim name prefixes of the spine joints (lumbar and thoracic vertebrae)."""

ROLE_BY_HANIM = {
    "humanoid_root": "pelvis",
    "l_hip": "hip", "r_hip": "hip",
    "l_knee": "knee", "r_knee": "knee",
    "l_shoulder": "shoulder", "r_shoulder": "shoulder",
    "l_elbow": "elbow", "r_elbow": "elbow",
}
"""Posture role of each H-Anim joint that has one (spine joints by :data:`SPINE_PREFIXES`)."""


def joint_roles(clip: Clip) -> dict[str, tuple[int, ...]]:
    """Joints by posture role: pelvis, spine, hip, knee, shoulder, elbow.

    With :attr:`Clip.joint_names` the roles come from their H-Anim names
    (:func:`hanim_roles`). Without names only the pelvis (the root) and the
    legs are known: knee = parent of the ankle, hip = parent of the knee.
    """
    if clip.joint_names:
        from vrz_cli import hanim

        convention, _ = hanim.detect_convention(clip.joint_names)
        if convention is not None:
            return hanim_roles(hanim.map_joint_names(clip.joint_names, convention), clip.root_joint)
    roles: dict[str, list[int]] = {role: [] for role in ROLE_WEIGHTS}
    roles["pelvis"].append(clip.root_joint)
    for ankle in clip.foot_joints:
        if ankle < 0:
            continue
        knee = int(clip.parents[ankle])
        if knee >= 0:
            roles["knee"].append(knee)
            hip = int(clip.parents[knee])
            if hip >= 0 and hip != clip.root_joint:
                roles["hip"].append(hip)
    return {role: tuple(sorted(set(indices))) for role, indices in roles.items()}


def hanim_roles(hanim_names: Sequence[str], root_joint: int) -> dict[str, tuple[int, ...]]:
    """Joints by posture role from per-joint H-Anim names ("" for unmapped joints).

    The pelvis is ``root_joint``; the spine the ``vl*``/``vt*`` vertebrae;
    hips, knees, shoulders and elbows by :data:`ROLE_BY_HANIM`.
    """
    roles: dict[str, list[int]] = {role: [] for role in ROLE_WEIGHTS}
    roles["pelvis"].append(int(root_joint))
    for index, hanim_name in enumerate(hanim_names):
        role = ROLE_BY_HANIM.get(hanim_name)
        if role == "pelvis":
            continue
        if role is not None:
            roles[role].append(index)
        elif hanim_name.startswith(SPINE_PREFIXES):
            roles["spine"].append(index)
    return {role: tuple(sorted(set(indices))) for role, indices in roles.items()}


def role_weights_for(roles: Mapping[str, Sequence[int]], joint_count: int,
                     role_weights: Mapping[str, float] | None = None) -> np.ndarray:
    """(J,) posture weights summing to 1 for joints by role, from :data:`ROLE_WEIGHTS` (or ``role_weights``).

    Per-side roles give each joint the role's weight; ``spine`` is divided
    among the spine joints. The root's entry weighs its tilt.
    """
    table = dict(ROLE_WEIGHTS if role_weights is None else role_weights)
    unknown = sorted(set(table) - set(ROLE_WEIGHTS))
    if unknown:
        raise UsageError(f"unknown joint roles {unknown!r}; roles are {sorted(ROLE_WEIGHTS)!r}")
    weights = np.zeros(joint_count)
    for role, joints in roles.items():
        if not joints:
            continue
        weight = float(table.get(role, 0.0))
        if role == "spine":
            weights[list(joints)] += weight / len(joints)
        else:
            weights[list(joints)] += weight
    return _normalised_weights(weights)


def default_joint_weights(clip: Clip, role_weights: Mapping[str, float] | None = None) -> np.ndarray:
    """(J,) posture weights summing to 1, from :data:`ROLE_WEIGHTS` (or ``role_weights``) by :func:`joint_roles`."""
    return role_weights_for(joint_roles(clip), clip.joint_count, role_weights)


def hanim_joint_weights(hanim_names: Sequence[str], root_joint: int) -> np.ndarray:
    """(J,) posture weights summing to 1 from per-joint H-Anim names (:func:`hanim_roles`, :data:`ROLE_WEIGHTS`)."""
    return role_weights_for(hanim_roles(hanim_names, root_joint), len(hanim_names))


def _normalised_weights(weights: np.ndarray) -> np.ndarray:
    if np.any(~np.isfinite(weights)) or np.any(weights < 0.0):
        raise UsageError(f"joint weights must be finite and non-negative, got {weights.tolist()!r}")
    total = float(weights.sum())
    if total <= 0.0:
        raise UsageError("joint weights are all zero")
    return weights / total


def resolve_weights(clip: Clip, joint_weights) -> np.ndarray:
    if joint_weights is None:
        return default_joint_weights(clip)
    if isinstance(joint_weights, Mapping):
        weights = np.zeros(clip.joint_count)
        for key, weight in joint_weights.items():
            if isinstance(key, str):
                if key not in clip.joint_names:
                    raise UsageError(f"joint_weights names unknown joint {key!r}")
                index = clip.joint_names.index(key)
            else:
                index = int(key)
                if not 0 <= index < clip.joint_count:
                    raise UsageError(f"joint_weights names joint index {key!r} outside 0…{clip.joint_count - 1}")
            weights[index] = float(weight)
        return _normalised_weights(weights)
    weights = np.asarray(joint_weights, dtype=np.float64)
    if weights.shape != (clip.joint_count,):
        raise UsageError(f"joint_weights must have shape ({clip.joint_count},), got {weights.shape!r}")
    return _normalised_weights(weights)


@dataclass(frozen=True, eq=False)
class PostureFeatures:
    """Per-sample posture features for the posture distance.

    ``root_velocities`` (N, 3): root velocity in m/s in the root's heading
    frame. ``rotations`` (N, K, 4): the tilt of the root and the joint-local
    rotations of the K weighted ``joints`` (the root appears as itself),
    each joint's quaternions on one hemisphere. ``weights`` (K,) sum to 1.
    """

    root_velocities: np.ndarray
    rotations: np.ndarray
    weights: np.ndarray
    joints: np.ndarray
    velocity_weight: float


def posture_features(
    clip: Clip,
    times: np.ndarray,
    *,
    joint_weights=None,
    velocity_weight: float = 1.0,
    velocity_step: float = 1.0 / 30.0,
) -> PostureFeatures:
    """Features of ``clip`` at ``times`` seconds (see :class:`PostureFeatures`).

    The root velocity is ``(p(t + δ) − p(t − δ)) / 2δ`` with ``δ =
    velocity_step`` seconds, both samples held inside the clip (one-sided at
    its ends), rotated by ``−heading(t)`` about Y.
    """
    weights = resolve_weights(clip, joint_weights)
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    table = JointFrames.of([clip], list(np.flatnonzero(weights > 0.0)) + [clip.root_joint])
    return table_features(table, np.zeros(times.size, dtype=np.int64), times, weights, clip.root_joint,
                           velocity_step, velocity_weight)


def table_features(table: "JointFrames", clip_index: np.ndarray, times: np.ndarray, weights: np.ndarray, root: int,
                    velocity_step: float, velocity_weight: float) -> PostureFeatures:
    """Posture features at (clip, time) samples of a joint table holding the weighted joints and the root."""
    joints = np.flatnonzero(weights > 0.0)
    columns = table.column(joints)
    root_column = int(table.column([root])[0])
    _, rotations = table.sample(clip_index, times)
    heading, tilt = heading_and_tilt(rotations[:, root_column])
    rotations[:, root_column] = tilt
    durations = (table.counts[clip_index] - 1) / table.rates[clip_index]
    earlier = np.clip(times - velocity_step, 0.0, durations)
    later = np.clip(times + velocity_step, 0.0, durations)
    root_only = slice(root_column, root_column + 1)
    earlier_positions, _ = table.sample(clip_index, earlier, root_only)
    later_positions, _ = table.sample(clip_index, later, root_only)
    span = np.maximum(later - earlier, 1e-12)[:, None]
    world_velocity = (later_positions[:, 0] - earlier_positions[:, 0]) / span
    x, z = rotate_xz(-heading, world_velocity[:, 0], world_velocity[:, 2])
    return PostureFeatures(
        root_velocities=np.stack((x, world_velocity[:, 1], z), axis=-1),
        rotations=rotations[:, columns],
        weights=weights[joints],
        joints=joints,
        velocity_weight=float(velocity_weight),
    )


def feature_distance(features_a: PostureFeatures, index_a, features_b: PostureFeatures, index_b) -> np.ndarray:
    """Direct float64 posture distances between sample pairs (broadcasting index arrays)."""
    velocity_term = np.linalg.norm(features_a.root_velocities[index_a] - features_b.root_velocities[index_b], axis=-1)
    dots = np.abs(np.einsum("...kc,...kc->...k", features_a.rotations[index_a], features_b.rotations[index_b]))
    angles = 2.0 * np.arccos(np.minimum(dots, 1.0))
    return features_a.velocity_weight * velocity_term + angles @ features_a.weights


def posture_distance(
    clip_a: Clip,
    frames_a,
    clip_b: Clip,
    frames_b,
    *,
    joint_weights=None,
    velocity_weight: float = 1.0,
    velocity_step: float = 1.0 / 30.0,
) -> np.ndarray:
    """``|P, P'|`` between frames of two clips (broadcasting frame arrays), float64.

    Frames are native frame numbers (fractions allowed: interpolated). The
    weights come from ``clip_a`` (``joint_weights`` overrides them); both
    clips must share the skeleton. See the module docstring for the formula.
    """
    frames_a = np.asarray(frames_a, dtype=np.float64)
    frames_b = np.asarray(frames_b, dtype=np.float64)
    frames_a, frames_b = np.broadcast_arrays(frames_a, frames_b)
    weights = resolve_weights(clip_a, joint_weights)
    features_a = posture_features(clip_a, frames_a.ravel() / clip_a.frames_per_second, joint_weights=weights,
                                  velocity_weight=velocity_weight, velocity_step=velocity_step)
    features_b = posture_features(clip_b, frames_b.ravel() / clip_b.frames_per_second, joint_weights=weights,
                                  velocity_weight=velocity_weight, velocity_step=velocity_step)
    indices = np.arange(frames_a.size)
    return feature_distance(features_a, indices, features_b, indices).reshape(frames_a.shape)
