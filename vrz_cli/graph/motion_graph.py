"""Motion graphs: posture distance, transition cost, footskate-clean transitions, construction.

Pure numpy, usable without USD. The method is that of Kovar, Gleicher and
Pighin (2002) with the metrics of Wang and Bodenheimer (2003) as VRZula
formulates them; search and synthesis live in :mod:`vrz_cli.graph.search`.

Conventions, as everywhere in vrz:

* Quaternions are **x, y, z, w (w last)** and act on column vectors; angles
  are radians (:mod:`vrz_cli.core.quat`).
* **Y is up.** The humanoid faces +Z with its left side at +X (H-Anim), so a
  positive heading (a rotation about +Y) turns it to its left. The *heading*
  of a pose is the twist of the root's world rotation about Y, its *tilt* the
  remaining rotation (``root = yaw(heading) · tilt``).
* Positions are **metres**; :func:`clip_from_bvh` converts file units.
* **Time** is seconds; a *frame* is a 0-based sample of one clip at its own
  ``frames_per_second``. Motion graph nodes are (clip, frame) pairs.

Reading of the formulas:

* **Posture distance** (W&B eq. 3.5): ``|P, P'| = λ|v − v'| + Σ_i w_i θ_i``.
  ``v`` is the root velocity (m/s) expressed in the root's heading frame, a
  central difference over one analysis frame; nothing depends on the root's
  horizontal position or heading, so the distance is invariant to both.
  ``θ_i = |log(q'_i⁻¹ q_i)|`` is read as the rotation angle between the
  joint-local rotations, ``2·acos|q_i · q'_i|`` in radians (twice
  :func:`vrz_cli.core.quat.log`'s norm); for the root, ``q`` is its tilt. The
  weights ``w`` sum to 1 (see :func:`default_joint_weights`); ``λ`` is
  ``velocity_weight`` in s/m (default 1).
* **Transition cost** (eq. 3.6): ``Θ(t1, t2) = Σ_i u_i |P1(t1 + s_i), P2(t2 − Δt + s_i)|``
  over ``s = (0, Δt/2, Δt)`` with ``u = (2/5, 1/5, 2/5)``: the blend runs over
  ``[t1, t1 + Δt]`` of the source clip and ``[t2 − Δt, t2]`` of the target,
  so a transition edge goes from node (clip 1, t1) to node (clip 2, t2) and
  lasts ``Δt`` seconds. Θ is evaluated on an *analysis grid*: every clip
  resampled near 30 Hz, at the rate that puts ``Δt/2`` on a whole number of
  samples, so the three samples of Θ fall on grid frames.
* **Blend** (eq. 3.4 and the blend weight ``α(s) = −2(s/Δt)³ + 3(s/Δt)²``):
  root position interpolated linearly, every rotation by slerp, the target
  clip first moved by a rigid 2D transform about Y: the heading aligns the
  roots where the blend starts, the translation puts the target's planted
  foot (where its pin ends) on the source's at t1. The root is then shifted
  horizontally by ``Δφ(s)`` so the planted contact point (ankle or toe) stays
  exactly where it was while it is planted in both clips; after lift-off the
  shift fades out with the same smoothstep. Positions are continuous at
  both ends; the velocity changes at a pinned end by the contact point's own
  residual speed in the data (the pin removes it), which the frame choice
  keeps small.
* **Footskate-clean frames.** A transition needs the same single foot
  planted (:func:`foot_contacts`) at t1 in the source and at the blend
  start in the target; each candidate moves by up to ±ε at both ends to the
  clean pair of least ``Θ + slide_weight · residual foot speed`` with Θ
  below the threshold, or is rejected.
* **Construction** (:func:`build_motion_graph`): strategies S0/SR/SC/SD
  propose transitions, proximal duplicates are merged, the graph is cut to
  its largest strongly connected component. S0 scans all sample pairs in
  blocks of float32 (never a dense N×N matrix), with the velocity term as a
  lower bound that skips joint terms where Θ cannot get below θ.
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError, UsageError
from vrz_cli.core.skeleton import forward_kinematics

logger = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_BLEND_WINDOW",
    "DEFAULT_THRESHOLD",
    "SAMPLE_WEIGHTS",
    "ROLE_WEIGHTS",
    "STRATEGIES",
    "DIRECTION_CLASSES",
    "Clip",
    "clip_from_bvh",
    "moved_clip",
    "sample_clip",
    "smoothstep",
    "heading_and_tilt",
    "root_frames",
    "joint_roles",
    "default_joint_weights",
    "PostureFeatures",
    "posture_features",
    "posture_distance",
    "AnalysisGrid",
    "transition_costs",
    "transition_cost_matrix",
    "foot_contacts",
    "leg_length",
    "Edge",
    "PruneReport",
    "MotionGraph",
    "build_motion_graph",
    "TransitionMotion",
    "blend_transition",
    "transition_motion",
    "strongly_connected_components",
    "compose_rigid",
    "invert_rigid",
]

DEFAULT_BLEND_WINDOW = 0.3
"""Blend window Δt in seconds."""

DEFAULT_THRESHOLD = 0.45
"""Default θ_max for Θ (radians plus s/m·m/s, see the module docstring); tuned on CMU walks."""

SAMPLE_WEIGHTS = (0.4, 0.2, 0.4)
"""Weights u of the three samples (0, Δt/2, Δt) of the transition cost."""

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

STRATEGIES = ("S0", "SR", "SC", "SD")
DIRECTION_CLASSES = ("sharp_left", "left", "straight", "right", "sharp_right")

_SPINE_PREFIXES = ("vl", "vt")
_ROLE_BY_HANIM = {
    "humanoid_root": "pelvis",
    "l_hip": "hip", "r_hip": "hip",
    "l_knee": "knee", "r_knee": "knee",
    "l_shoulder": "shoulder", "r_shoulder": "shoulder",
    "l_elbow": "elbow", "r_elbow": "elbow",
}


# ---------------------------------------------------------------------------
# Clips


def _frozen_array(values, dtype, shape_text: str, expected_ndim: int, name: str) -> np.ndarray:
    array = np.array(values, dtype=dtype, copy=True)
    if array.ndim != expected_ndim:
        raise BadDataError(f"clip {name!r}: {shape_text} expected, got shape {array.shape!r}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Clip:
    """One motion clip of a motion graph.

    ``parents`` (J,) lists each joint's parent (-1 for the root), parents
    first. ``local_translations`` (F, J, 3) in metres and ``local_rotations``
    (F, J, 4, x y z w) are joint-local, the root's relative to the world (Y
    up). ``frames_per_second`` is the clip's sample rate; frame ``f`` is at
    ``f / frames_per_second`` seconds. ``foot_joints`` are the (left, right)
    ankle joints (a motion graph needs them; (-1, -1) means unknown),
    ``toe_joints`` optional (left, right) toe joints that count as contact
    points too. ``label`` is the style the clip's edges carry
    (``"walk"``, ``"run"``; empty for none); ``joint_names`` are optional and
    give :func:`default_joint_weights` the joint roles. Arrays are copied and
    made read-only.
    """

    name: str
    parents: np.ndarray
    local_translations: np.ndarray
    local_rotations: np.ndarray
    frames_per_second: float
    root_joint: int = 0
    foot_joints: tuple[int, int] = (-1, -1)
    toe_joints: tuple[int, int] | None = None
    label: str = ""
    joint_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        name = str(self.name)
        object.__setattr__(self, "name", name)
        parents = _frozen_array(self.parents, np.int64, "parents of shape (J,)", 1, name)
        joint_count = len(parents)
        if joint_count == 0:
            raise BadDataError(f"clip {name!r} has no joints")
        if np.any(parents >= np.arange(joint_count)) or np.any(parents < -1):
            raise BadDataError(f"clip {name!r}: joints must be ordered parents first, got parents {parents.tolist()!r}")
        translations = _frozen_array(self.local_translations, np.float64, "local_translations (F, J, 3)", 3, name)
        rotations = _frozen_array(self.local_rotations, np.float64, "local_rotations (F, J, 4)", 3, name)
        if translations.shape[1:] != (joint_count, 3):
            raise BadDataError(f"clip {name!r}: local_translations has shape {translations.shape!r}, expected (F, {joint_count}, 3)")
        if rotations.shape != (translations.shape[0], joint_count, 4):
            raise BadDataError(
                f"clip {name!r}: local_rotations has shape {rotations.shape!r}, expected ({translations.shape[0]}, {joint_count}, 4)"
            )
        if translations.shape[0] < 2:
            raise BadDataError(f"clip {name!r} has {translations.shape[0]!r} frames; a motion graph needs at least 2")
        if not (np.all(np.isfinite(translations)) and np.all(np.isfinite(rotations))):
            raise BadDataError(f"clip {name!r} has non-finite translations or rotations")
        norms = np.linalg.norm(rotations, axis=-1)
        if np.any(np.abs(norms - 1.0) > 1e-3):
            raise BadDataError(f"clip {name!r}: rotations are not unit quaternions (norm {float(norms.flat[np.argmax(np.abs(norms - 1.0))])!r})")
        try:
            rate = float(self.frames_per_second)
        except (TypeError, ValueError):
            raise BadDataError(f"clip {name!r}: frames_per_second must be a number, got {self.frames_per_second!r}") from None
        if not (rate > 0.0 and math.isfinite(rate)):
            raise BadDataError(f"clip {name!r}: frames_per_second must be positive, got {self.frames_per_second!r}")
        object.__setattr__(self, "frames_per_second", rate)
        object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "local_translations", translations)
        object.__setattr__(self, "local_rotations", rotations)
        root = int(self.root_joint)
        if not 0 <= root < joint_count or parents[root] != -1:
            raise BadDataError(f"clip {name!r}: root_joint {self.root_joint!r} is not a root joint")
        object.__setattr__(self, "root_joint", root)
        # (-1, -1) leaves the feet unknown: enough for posture distances, not for a graph.
        if tuple(self.foot_joints) != (-1, -1):
            object.__setattr__(self, "foot_joints", self._joint_pair(self.foot_joints, "foot_joints"))
        else:
            object.__setattr__(self, "foot_joints", (-1, -1))
        if self.toe_joints is not None:
            object.__setattr__(self, "toe_joints", self._joint_pair(self.toe_joints, "toe_joints"))
        names = tuple(str(joint) for joint in self.joint_names)
        if names and len(names) != joint_count:
            raise BadDataError(f"clip {name!r}: {len(names)} joint names for {joint_count} joints")
        object.__setattr__(self, "joint_names", names)
        object.__setattr__(self, "label", str(self.label))

    def _joint_pair(self, pair, what: str) -> tuple[int, int]:
        try:
            left, right = (int(index) for index in pair)
        except (TypeError, ValueError):
            raise BadDataError(f"clip {self.name!r}: {what} must be (left, right) joint indices, got {pair!r}") from None
        joint_count = len(self.parents)
        if not (0 <= left < joint_count and 0 <= right < joint_count) or left == right:
            raise BadDataError(f"clip {self.name!r}: {what} {pair!r} are not two joints of 0…{joint_count - 1}")
        return left, right

    @property
    def frame_count(self) -> int:
        return int(self.local_translations.shape[0])

    @property
    def joint_count(self) -> int:
        return int(self.parents.shape[0])

    @property
    def duration(self) -> float:
        """Seconds from the first to the last frame."""
        return (self.frame_count - 1) / self.frames_per_second

    def contact_joints(self) -> tuple[tuple[int, ...], tuple[int, ...]]:
        """The contact points of the (left, right) foot: ankle, then toe if given."""
        if self.toe_joints is None:
            return (self.foot_joints[0],), (self.foot_joints[1],)
        return (self.foot_joints[0], self.toe_joints[0]), (self.foot_joints[1], self.toe_joints[1])


def clip_from_bvh(
    path: str | os.PathLike,
    *,
    name: str | None = None,
    label: str = "",
    meters_per_unit: float | None = None,
    drop_first_frame: bool = True,
) -> Clip:
    """A :class:`Clip` from a BVH file, in metres, with ankles and toes found by H-Anim name.

    ``meters_per_unit`` defaults to the unit detected from the skeleton's
    height (CMU files: 0.056444). ``drop_first_frame`` skips frame 1, the
    T-pose calibration frame of CMU files. Feet are the joints that map to
    H-Anim ``l_talocrural``/``r_talocrural`` (toes ``*_metatarsophalangeal``).
    """
    from vrz_cli.io import bvh as bvh_codec
    from vrz_cli.hanim import names as hanim
    from vrz_cli.core.units import detect_unit

    parsed = bvh_codec.read_bvh(path)
    where = os.fspath(path)
    if meters_per_unit is None:
        rest_rotations = quat.identity((1, parsed.joint_count))
        _, rest_positions = forward_kinematics(parsed.parents, rest_rotations, parsed.offsets[None])
        extent = np.ptp(rest_positions[0], axis=0)
        _, meters_per_unit = detect_unit(float(extent[1]) if extent[1] > 0 else float(np.linalg.norm(extent)))
    local_translations, local_rotations = bvh_codec.local_transforms(parsed, scale=meters_per_unit)
    if drop_first_frame and parsed.frame_count > 2:
        local_translations, local_rotations = local_translations[1:], local_rotations[1:]
    convention, _ = hanim.detect_convention(parsed.joint_names)
    if convention is None:
        raise BadDataError(f"cannot tell the feet of {where!r}: no known joint-name convention", where=where)
    hanim_names = hanim.map_joint_names(parsed.joint_names, convention)

    def find(hanim_name: str) -> int:
        return hanim_names.index(hanim_name) if hanim_name in hanim_names else -1

    feet = (find("l_talocrural"), find("r_talocrural"))
    if min(feet) < 0:
        raise BadDataError(f"cannot find both ankles in {where!r}", where=where)
    toes = (find("l_metatarsophalangeal"), find("r_metatarsophalangeal"))
    roots = np.flatnonzero(parsed.parents < 0)
    return Clip(
        name=name if name is not None else os.path.splitext(os.path.basename(where))[0],
        parents=parsed.parents,
        local_translations=local_translations,
        local_rotations=local_rotations,
        frames_per_second=parsed.frames_per_second,
        root_joint=int(roots[0]),
        foot_joints=feet,
        toe_joints=toes if min(toes) >= 0 else None,
        label=label,
        joint_names=tuple(parsed.joint_names),
    )


def _yaw(heading: np.ndarray) -> np.ndarray:
    """Quaternions (…, 4) rotating by ``heading`` radians about +Y."""
    half = 0.5 * np.asarray(heading, dtype=np.float64)
    result = np.zeros((*half.shape, 4))
    result[..., 1] = np.sin(half)
    result[..., 3] = np.cos(half)
    return result


def _rotate_xz(heading: np.ndarray, x: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Horizontal components of ``R_y(heading) · (x, ·, z)``."""
    cosine, sine = np.cos(heading), np.sin(heading)
    return cosine * x + sine * z, -sine * x + cosine * z


def compose_rigid(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Compose rigid 2D transforms about Y, each (…, 3) = (heading rad, x m, z m).

    The result applies ``second`` first, then ``first``: heading adds, and the
    translation is ``first.xz + R_y(first.heading) · second.xz``.
    """
    first = np.asarray(first, dtype=np.float64)
    second = np.asarray(second, dtype=np.float64)
    x, z = _rotate_xz(first[..., 0], second[..., 1], second[..., 2])
    return np.stack((first[..., 0] + second[..., 0], first[..., 1] + x, first[..., 2] + z), axis=-1)


def invert_rigid(transform: np.ndarray) -> np.ndarray:
    """Inverse of rigid 2D transforms (…, 3) = (heading, x, z) about Y."""
    transform = np.asarray(transform, dtype=np.float64)
    x, z = _rotate_xz(-transform[..., 0], transform[..., 1], transform[..., 2])
    return np.stack((-transform[..., 0], -x, -z), axis=-1)


def _apply_rigid_to_root(transform: np.ndarray, translations: np.ndarray, rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Move root translations (…, 3) and rotations (…, 4) by rigid 2D transforms (…, 3)."""
    transform = np.asarray(transform, dtype=np.float64)
    x, z = _rotate_xz(transform[..., 0], translations[..., 0], translations[..., 2])
    moved = np.stack((x + transform[..., 1], translations[..., 1], z + transform[..., 2]), axis=-1)
    return moved, quat.multiply(_yaw(transform[..., 0]), rotations)


def moved_clip(clip: Clip, heading: float, offset_xz: tuple[float, float] = (0.0, 0.0), *, name: str | None = None) -> Clip:
    """A copy of ``clip`` turned by ``heading`` radians about +Y, then shifted by ``offset_xz`` metres."""
    transform = np.array([heading, offset_xz[0], offset_xz[1]], dtype=np.float64)
    translations = np.array(clip.local_translations)
    rotations = np.array(clip.local_rotations)
    root = clip.root_joint
    translations[:, root], rotations[:, root] = _apply_rigid_to_root(transform, translations[:, root], rotations[:, root])
    return Clip(
        name=clip.name if name is None else name,
        parents=clip.parents,
        local_translations=translations,
        local_rotations=rotations,
        frames_per_second=clip.frames_per_second,
        root_joint=root,
        foot_joints=clip.foot_joints,
        toe_joints=clip.toe_joints,
        label=clip.label,
        joint_names=clip.joint_names,
    )


def smoothstep(fraction: np.ndarray) -> np.ndarray:
    """Blend weight ``α = −2x³ + 3x²`` for ``x`` in [0, 1] (clamped): 0 → 0, 1 → 1, zero slope at both."""
    x = np.clip(np.asarray(fraction, dtype=np.float64), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def sample_clip(clip: Clip, times: np.ndarray, joints: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Joint-local ``(translations (T, K, 3), rotations (T, K, 4))`` at ``times`` seconds.

    Translations are interpolated linearly, rotations by slerp between the
    neighbouring frames. Times before 0 or after :attr:`Clip.duration` hold
    the first or last pose: the clip is extended by its end poses. ``joints``
    selects a subset (default all, K = J).
    """
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    frame_count = clip.frame_count
    position = np.clip(times * clip.frames_per_second, 0.0, frame_count - 1.0)
    lower = np.minimum(np.floor(position).astype(np.int64), frame_count - 2)
    fraction = position - lower
    translations = clip.local_translations if joints is None else clip.local_translations[:, joints]
    rotations = clip.local_rotations if joints is None else clip.local_rotations[:, joints]
    weight = fraction[:, None, None]
    sampled_translations = translations[lower] * (1.0 - weight) + translations[lower + 1] * weight
    sampled_rotations = quat.slerp(rotations[lower], rotations[lower + 1], fraction[:, None])
    return sampled_translations, sampled_rotations


def heading_and_tilt(rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split world rotations (…, 4) into heading (…,) radians about +Y and tilt (…, 4).

    ``rotation = yaw(heading) · tilt`` (swing-twist about Y); heading is in
    (−π, π]. A rotation of the whole pose about Y changes the heading only.
    """
    rotations = np.asarray(rotations, dtype=np.float64)
    heading = 2.0 * np.arctan2(rotations[..., 1], rotations[..., 3])
    heading = np.where(heading > np.pi, heading - 2.0 * np.pi, np.where(heading <= -np.pi, heading + 2.0 * np.pi, heading))
    tilt = quat.multiply(_yaw(-heading), rotations)
    return heading, tilt


def root_frames(clip: Clip, frames: np.ndarray | None = None) -> np.ndarray:
    """The root's rigid 2D frame (…, 3) = (heading rad, x m, z m) at native frames (default all)."""
    indices = np.arange(clip.frame_count) if frames is None else np.asarray(frames, dtype=np.int64)
    root = clip.root_joint
    heading, _ = heading_and_tilt(clip.local_rotations[indices, root])
    translation = clip.local_translations[indices, root]
    return np.stack((heading, translation[..., 0], translation[..., 2]), axis=-1)


# ---------------------------------------------------------------------------
# Joint roles and weights


def joint_roles(clip: Clip) -> dict[str, tuple[int, ...]]:
    """Joints by posture role: pelvis, spine, hip, knee, shoulder, elbow.

    With :attr:`Clip.joint_names` the roles come from their H-Anim names
    (spine: the ``vl*``/``vt*`` vertebrae). Without names only the pelvis
    (the root) and the legs are known: knee = parent of the ankle, hip =
    parent of the knee.
    """
    roles: dict[str, list[int]] = {role: [] for role in ROLE_WEIGHTS}
    roles["pelvis"].append(clip.root_joint)
    mapped = False
    if clip.joint_names:
        from vrz_cli.hanim import names as hanim

        convention, _ = hanim.detect_convention(clip.joint_names)
        if convention is not None:
            mapped = True
            for index, hanim_name in enumerate(hanim.map_joint_names(clip.joint_names, convention)):
                role = _ROLE_BY_HANIM.get(hanim_name)
                if role == "pelvis":
                    continue
                if role is not None:
                    roles[role].append(index)
                elif hanim_name.startswith(_SPINE_PREFIXES):
                    roles["spine"].append(index)
    if not mapped:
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


def default_joint_weights(clip: Clip, role_weights: Mapping[str, float] | None = None) -> np.ndarray:
    """(J,) posture weights summing to 1, from :data:`ROLE_WEIGHTS` (or ``role_weights``) by joint role.

    Per-side roles give each joint the role's weight; ``spine`` is divided
    among the spine joints. The root's entry weighs its tilt.
    """
    table = dict(ROLE_WEIGHTS if role_weights is None else role_weights)
    unknown = sorted(set(table) - set(ROLE_WEIGHTS))
    if unknown:
        raise UsageError(f"unknown joint roles {unknown!r}; roles are {sorted(ROLE_WEIGHTS)!r}")
    weights = np.zeros(clip.joint_count)
    for role, joints in joint_roles(clip).items():
        if not joints:
            continue
        weight = float(table.get(role, 0.0))
        if role == "spine":
            weights[list(joints)] += weight / len(joints)
        else:
            weights[list(joints)] += weight
    return _normalised_weights(weights)


def _normalised_weights(weights: np.ndarray) -> np.ndarray:
    if np.any(~np.isfinite(weights)) or np.any(weights < 0.0):
        raise UsageError(f"joint weights must be finite and non-negative, got {weights.tolist()!r}")
    total = float(weights.sum())
    if total <= 0.0:
        raise UsageError("joint weights are all zero")
    return weights / total


def _resolve_weights(clip: Clip, joint_weights) -> np.ndarray:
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


# ---------------------------------------------------------------------------
# Posture features and distances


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


def _velocity_step(analysis_rate: float) -> float:
    return 1.0 / analysis_rate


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
    weights = _resolve_weights(clip, joint_weights)
    times = np.asarray(times, dtype=np.float64).reshape(-1)
    table = _JointFrames.of([clip], list(np.flatnonzero(weights > 0.0)) + [clip.root_joint])
    return _table_features(table, np.zeros(times.size, dtype=np.int64), times, weights, clip.root_joint,
                           velocity_step, velocity_weight)


def _table_features(table: "_JointFrames", clip_index: np.ndarray, times: np.ndarray, weights: np.ndarray, root: int,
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
    x, z = _rotate_xz(-heading, world_velocity[:, 0], world_velocity[:, 2])
    return PostureFeatures(
        root_velocities=np.stack((x, world_velocity[:, 1], z), axis=-1),
        rotations=rotations[:, columns],
        weights=weights[joints],
        joints=joints,
        velocity_weight=float(velocity_weight),
    )


def _feature_distance(features_a: PostureFeatures, index_a, features_b: PostureFeatures, index_b) -> np.ndarray:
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
    weights = _resolve_weights(clip_a, joint_weights)
    features_a = posture_features(clip_a, frames_a.ravel() / clip_a.frames_per_second, joint_weights=weights,
                                  velocity_weight=velocity_weight, velocity_step=velocity_step)
    features_b = posture_features(clip_b, frames_b.ravel() / clip_b.frames_per_second, joint_weights=weights,
                                  velocity_weight=velocity_weight, velocity_step=velocity_step)
    indices = np.arange(frames_a.size)
    return _feature_distance(features_a, indices, features_b, indices).reshape(frames_a.shape)


# ---------------------------------------------------------------------------
# Skeleton checks and foot contacts


def _check_same_skeleton(clips: Sequence[Clip]) -> None:
    first = clips[0]
    bones = np.mean(first.local_translations, axis=0)
    size = max(float(np.linalg.norm(bones, axis=-1).sum()), 1e-9)
    non_root = first.parents >= 0
    for clip in clips[1:]:
        if clip.parents.shape != first.parents.shape or np.any(clip.parents != first.parents):
            raise BadDataError(
                f"clips have different skeletons: {clip.name!r} has parents {clip.parents.tolist()!r}, "
                f"{first.name!r} has {first.parents.tolist()!r}"
            )
        other = np.mean(clip.local_translations, axis=0)
        difference = float(np.max(np.linalg.norm(other[non_root] - bones[non_root], axis=-1), initial=0.0))
        if difference > 1e-3 * size:
            raise BadDataError(
                f"clips have different skeletons: bone offsets of {clip.name!r} differ from {first.name!r} "
                f"by up to {difference!r} m"
            )
        if clip.root_joint != first.root_joint or clip.foot_joints != first.foot_joints or clip.toe_joints != first.toe_joints:
            raise BadDataError(
                f"clips have different skeletons: {clip.name!r} names root/feet/toes "
                f"{(clip.root_joint, clip.foot_joints, clip.toe_joints)!r}, {first.name!r} "
                f"{(first.root_joint, first.foot_joints, first.toe_joints)!r}"
            )


def _chain_subset(parents: np.ndarray, joints: Sequence[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ancestors-closed subset containing ``joints``: (subset indices, subset parents, columns of ``joints``)."""
    needed: set[int] = set()
    for joint in joints:
        current = int(joint)
        while current >= 0 and current not in needed:
            needed.add(current)
            current = int(parents[current])
    subset = np.array(sorted(needed), dtype=np.int64)
    position = {int(joint): column for column, joint in enumerate(subset)}
    subset_parents = np.array([position[int(parents[joint])] if parents[joint] >= 0 else -1 for joint in subset], dtype=np.int64)
    columns = np.array([position[int(joint)] for joint in joints], dtype=np.int64)
    return subset, subset_parents, columns


def _joint_world_positions(parents, joints, local_translations, local_rotations) -> np.ndarray:
    """World positions (F, len(joints), 3) by forward kinematics over the joints' ancestors only."""
    subset, subset_parents, columns = _chain_subset(parents, joints)
    _, positions = forward_kinematics(subset_parents, local_rotations[:, subset], local_translations[:, subset])
    return positions[:, columns]


def leg_length(clip: Clip) -> float:
    """Mean hip-to-ankle length in metres (thigh plus shank bone), the scale of contact thresholds."""
    lengths = []
    for ankle in clip.foot_joints:
        knee = int(clip.parents[ankle])
        length = float(np.linalg.norm(clip.local_translations[0, ankle]))
        if knee >= 0:
            length += float(np.linalg.norm(clip.local_translations[0, knee]))
        lengths.append(length)
    return max(float(np.mean(lengths)), 1e-6)


def foot_contacts(clip: Clip, *, height_factor: float = 0.06, speed_factor: float = 0.5) -> np.ndarray:
    """(F, 2, C) booleans: contact point c of the (left, right) foot is planted at each frame.

    A point is planted when it is within ``height_factor × leg length`` of its
    ground level (the 5th percentile of its height over the clip) and slower
    than ``speed_factor × leg length`` per second. Contact points are the
    ankle and, if the clip names them, the toe (C = 1 or 2).
    """
    return _contact_tables([clip], height_factor, speed_factor)[0][0]


@dataclass(frozen=True, eq=False)
class _JointFrames:
    """The native frames of all clips, concatenated, for a few joints (sorted indices)."""

    joints: np.ndarray
    parents: np.ndarray
    translations: np.ndarray
    rotations: np.ndarray
    offsets: np.ndarray
    counts: np.ndarray
    rates: np.ndarray

    @classmethod
    def of(cls, clips: Sequence[Clip], joints: Sequence[int]) -> "_JointFrames":
        """A table of ``joints``; ``parents`` are re-indexed within it when the set is closed under ancestors."""
        subset = np.array(sorted(set(int(joint) for joint in joints)), dtype=np.int64)
        position = {int(joint): column for column, joint in enumerate(subset)}
        parents = np.array([position.get(int(clips[0].parents[joint]), -1) for joint in subset], dtype=np.int64)
        counts = np.array([clip.frame_count for clip in clips], dtype=np.int64)
        return cls(
            joints=subset,
            parents=parents,
            translations=np.concatenate([clip.local_translations[:, subset] for clip in clips]),
            rotations=np.concatenate([clip.local_rotations[:, subset] for clip in clips]),
            offsets=np.concatenate(([0], np.cumsum(counts))).astype(np.int64),
            counts=counts,
            rates=np.array([clip.frames_per_second for clip in clips]),
        )

    @classmethod
    def feet_chains(cls, clips: Sequence[Clip]) -> "_JointFrames":
        """The joints from the root down to every contact point."""
        left, right = clips[0].contact_joints()
        subset, _, _ = _chain_subset(clips[0].parents, list(left) + list(right))
        return cls.of(clips, subset)

    def column(self, joints: np.ndarray) -> np.ndarray:
        return np.searchsorted(self.joints, np.asarray(joints, dtype=np.int64))

    def sample(self, clip_index: np.ndarray, times: np.ndarray, columns=slice(None)) -> tuple[np.ndarray, np.ndarray]:
        """Transforms of the table's joints (or ``columns`` of them) at ``times`` seconds of clips ``clip_index``.

        Interpolated exactly as :func:`sample_clip` does, so both give the same numbers.
        """
        clip_index = np.asarray(clip_index, dtype=np.int64)
        counts = self.counts[clip_index]
        position = np.clip(np.asarray(times, dtype=np.float64) * self.rates[clip_index], 0.0, counts - 1.0)
        lower = np.minimum(np.floor(position).astype(np.int64), counts - 2)
        fraction = position - lower
        base = self.offsets[clip_index] + lower
        weight = fraction[:, None, None]
        translations = self.translations[base][:, columns] * (1.0 - weight) + self.translations[base + 1][:, columns] * weight
        rotations = quat.slerp(self.rotations[base][:, columns], self.rotations[base + 1][:, columns], fraction[:, None])
        return translations, rotations

    def world_positions(self, translations: np.ndarray, rotations: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """World position (P, 3) of joint ``joints[p]`` for each chain pose p (forward kinematics on its own chain only)."""
        joints = np.asarray(joints, dtype=np.int64)
        result = np.zeros((joints.size, 3))
        for joint in np.unique(joints):
            chosen = np.flatnonzero(joints == joint)
            columns, parents, (column,) = _chain_subset(self.parents, [int(self.column([joint])[0])])
            _, positions = forward_kinematics(parents, rotations[chosen][:, columns], translations[chosen][:, columns])
            result[chosen] = positions[:, column]
        return result


def _contact_tables(clips: Sequence[Clip], height_factor: float, speed_factor: float,
                    chain: "_JointFrames | None" = None) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per clip: planted flags (F, 2, C) and speeds in m/s (F, 2, C) of the contact points.

    All clips go through one forward-kinematics call over the concatenated
    frames of the feet's joint chains; differences and runs stop at clip
    boundaries.
    """
    first = clips[0]
    left, right = first.contact_joints()
    chain = _JointFrames.feet_chains(clips) if chain is None else chain
    _, world = forward_kinematics(chain.parents, chain.rotations, chain.translations)
    positions = world[:, chain.column(list(left) + list(right))]
    counts = np.array([clip.frame_count for clip in clips])
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    ends = starts + counts - 1
    rates = np.repeat([clip.frames_per_second for clip in clips], counts)
    # np.gradient per clip: central differences inside, one-sided at both ends.
    change = np.zeros_like(positions)
    change[1:-1] = 0.5 * (positions[2:] - positions[:-2])
    change[starts] = positions[np.minimum(starts + 1, ends)] - positions[starts]
    change[ends] = positions[ends] - positions[np.maximum(ends - 1, starts)]
    speeds = np.linalg.norm(change, axis=-1) * rates[:, None]
    heights = positions[..., 1]
    planted = np.empty(heights.shape, dtype=bool)
    for clip, start, count in zip(clips, starts, counts):
        piece = heights[start:start + count]
        ground = np.percentile(piece, 5.0, axis=0)
        planted[start:start + count] = (piece - ground <= height_factor * leg_length(clip)) & (
            speeds[start:start + count] <= speed_factor * leg_length(clip))
    # Mocap noise makes a threshold flicker at touch-down and lift-off; runs
    # and gaps shorter than 50 ms are taken as noise.
    shortest = np.maximum(1, np.rint(0.05 * rates)).astype(np.int64)
    planted = _debounce(planted, shortest, starts)
    tables = []
    for start, count in zip(starts, counts):
        shape = (count, 2, len(left))
        tables.append((planted[start:start + count].reshape(shape), speeds[start:start + count].reshape(shape)))
    return tables


def _debounce(flags: np.ndarray, shortest: np.ndarray, boundaries: np.ndarray) -> np.ndarray:
    """Booleans (F, K): interior gaps, then interior runs, shorter than ``shortest[frame]`` flipped.

    Runs are cut at the frames in ``boundaries`` (clip starts); a run that
    touches a boundary or an end is never interior.
    """
    result = np.array(flags, dtype=bool, copy=True)
    frame_count = result.shape[0]
    cut = np.zeros(frame_count + 1, dtype=bool)
    cut[np.asarray(boundaries, dtype=np.int64)] = True
    cut[frame_count] = True
    for column in range(result.shape[1]):
        values = result[:, column]
        for flipped_value in (False, True):
            change = np.flatnonzero((values[1:] != values[:-1]) | cut[1:frame_count]) + 1
            starts = np.concatenate(([0], change))
            ends = np.concatenate((change, [frame_count]))
            lengths = ends - starts
            interior = ~cut[starts] & ~cut[ends]
            flip = (values[starts] == flipped_value) & (lengths < shortest[starts]) & interior
            values = np.where(np.repeat(flip, lengths), ~values, values)
        result[:, column] = values
    return result


def _runs_ahead(flags: np.ndarray) -> np.ndarray:
    """For booleans (F, …): how many consecutive True values start at each frame (0 where False)."""
    frame_count = flags.shape[0]
    positions = np.arange(frame_count).reshape((-1,) + (1,) * (flags.ndim - 1))
    # The first False at or after each frame, found by a reversed running minimum.
    false_at = np.where(flags, frame_count, positions)
    next_false = np.flip(np.minimum.accumulate(np.flip(false_at, axis=0), axis=0), axis=0)
    return (next_false - positions).astype(np.int64)


# ---------------------------------------------------------------------------
# The analysis grid and the transition cost


@dataclass(frozen=True, eq=False)
class AnalysisGrid:
    """All clips resampled at one rate and concatenated, with their features.

    ``rate`` (Hz) makes ``half`` samples span Δt/2. Sample ``n`` belongs to
    clip ``clip_of[n]`` at ``times[n]`` seconds; clip ``c`` has samples
    ``starts[c] …`` (clips are laid out by speed, not in index order). A transition (row ``a``,
    column ``b``) blends source samples ``a … a + 2·half`` into target samples
    ``b − 2·half … b``; ``row_valid``/``column_valid`` say where that stays
    inside the clips; within one clip, jumps shorter than ``minimum_jump``
    samples are no-ops. ``contacts[c]`` are the native-frame foot contacts of
    clip ``c`` (:func:`foot_contacts`), ``contact_speeds[c]`` their speeds (m/s).
    """

    clips: tuple[Clip, ...]
    rate: float
    half: int
    blend_window: float
    starts: np.ndarray
    clip_of: np.ndarray
    times: np.ndarray
    features: PostureFeatures
    row_valid: np.ndarray
    column_valid: np.ndarray
    minimum_jump: int
    contacts: tuple[np.ndarray, ...]
    contact_speeds: tuple[np.ndarray, ...]
    chain: _JointFrames

    @property
    def size(self) -> int:
        return int(self.clip_of.shape[0])

    @cached_property
    def _float32(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        rotations = self.features.rotations.astype(np.float32)
        left = np.ascontiguousarray(rotations.transpose(1, 0, 2))
        right = np.ascontiguousarray(rotations.transpose(1, 2, 0))
        velocities = (self.features.root_velocities * self.features.velocity_weight).astype(np.float32)
        squared = np.einsum("nc,nc->n", velocities, velocities)
        # One sign per joint brings every sample into a hemisphere around the
        # joint's mean; where that hemisphere is narrow enough, all pairwise
        # dot products are non-negative and the |·| pass can be skipped.
        needs_abs = self._needs_abs()
        return left, right, velocities, squared, (2.0 * self.features.weights).astype(np.float32), needs_abs

    @cached_property
    def _gather_features(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Float32 rotations (N, K, 4), weighted velocities (N, 3) and doubled weights (K,) for pair gathers."""
        return (self.features.rotations.astype(np.float32),
                (self.features.root_velocities * self.features.velocity_weight).astype(np.float32),
                (2.0 * self.features.weights).astype(np.float32))

    def _needs_abs(self) -> np.ndarray:
        rotations = self.features.rotations
        mean = quat.normalize(rotations.mean(axis=0))
        closeness = np.einsum("nkc,kc->nk", rotations, mean)
        return ~(np.min(closeness, axis=0) > math.cos(math.pi / 4) + 1e-6)

    @cached_property
    def native_contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Native-frame contact tables over all clips, concatenated at ``offsets``.

        Returns ``(offsets (C+1,), foot (F,), points (F,), run (F, 2, P),
        speed (F, 2, P))``: ``foot`` is the foot (0 left, 1 right) planted
        alone at a frame or −1, ``points`` the bit mask of its planted contact
        points (1 ankle, 2 toe), ``run[f, foot, point]`` how many consecutive
        frames from ``f`` on that point stays planted, ``speed`` its speed.
        """
        offsets = np.concatenate(([0], np.cumsum([clip.frame_count for clip in self.clips]))).astype(np.int64)
        feet, masks, runs = [], [], []
        for planted in self.contacts:
            foot_planted = planted.any(axis=2)
            alone = foot_planted.sum(axis=1) == 1
            foot = np.where(alone, np.argmax(foot_planted, axis=1), -1)
            point_bits = (1 << np.arange(planted.shape[2]))
            chosen = planted[np.arange(planted.shape[0]), np.maximum(foot, 0)]
            masks.append(np.where(foot >= 0, chosen @ point_bits, 0).astype(np.int64))
            feet.append(foot)
            runs.append(_runs_ahead(planted))
        speeds = np.concatenate(self.contact_speeds)
        return offsets, np.concatenate(feet), np.concatenate(masks), np.concatenate(runs), speeds

    @cached_property
    def sample_contacts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Per-sample contact tables for both ends of a transition.

        As a source (row ``a``, native frame t1 nearest ``times[a]``) and as a
        target (column ``b``, blend start frame ``t2 − Δt``): the single
        planted foot (−1 if none or both) and its planted-point bit mask;
        plus the contact points' speeds (N, 2, P) at t1 and at t2.
        """
        samples = np.arange(self.size)
        source_clip, source_frame, target_clip, target_frame, start_frame = self.native_transition_frames(samples, samples)
        offsets, foot, masks, _, speeds = self.native_contacts
        source_index = offsets[source_clip] + source_frame
        start_index = offsets[target_clip] + start_frame
        return (foot[source_index], masks[source_index], speeds[source_index],
                foot[start_index], masks[start_index], speeds[offsets[target_clip] + target_frame])

    def contact_pairs(self, rows: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """For transitions (row, column): ``(ok, foot, point, slide)``.

        ``ok`` when the same single foot is planted at the source frame t1 and
        at the target's blend start, with a contact point planted in both;
        ``point`` is the first such point (0 ankle, 1 toe). ``slide`` (m/s) is
        that point's speed at t1 in the source plus at t2 in the target: the
        velocity the foot pin takes out of the root at the two ends.
        """
        rows = np.asarray(rows, dtype=np.int64)
        columns = np.asarray(columns, dtype=np.int64)
        source_foot, source_mask, source_speed, target_foot, target_mask, target_speed = self.sample_contacts
        chosen_foot = source_foot[rows]
        common = source_mask[rows] & target_mask[columns]
        ok = (chosen_foot >= 0) & (chosen_foot == target_foot[columns]) & (common > 0)
        point = np.where(common & 1, 0, 1)
        safe_foot = np.maximum(chosen_foot, 0)
        slide = source_speed[rows, safe_foot, point] + target_speed[columns, safe_foot, point]
        return ok, chosen_foot, point, slide

    def mask_invalid(self, theta: np.ndarray, rows: np.ndarray, columns: np.ndarray) -> None:
        """Set ``theta`` (len(rows), len(columns)) to +inf where :meth:`valid_pairs` is false, in place.

        Whole invalid rows and columns are cleared by slices; only blocks that
        meet one clip on both axes need the dense no-op test.
        """
        size = self.size
        safe_rows = np.clip(rows, 0, size - 1)
        safe_columns = np.clip(columns, 0, size - 1)
        row_ok = (rows >= 0) & (rows < size) & self.row_valid[safe_rows]
        column_ok = (columns >= 0) & (columns < size) & self.column_valid[safe_columns]
        theta[~row_ok, :] = np.inf
        theta[:, ~column_ok] = np.inf
        # A clip's samples are contiguous, so no-op jumps only occur where the
        # row and column ranges come within a jump of each other.
        reach = 2 * self.half + self.minimum_jump
        if rows[0] - reach < columns[-1] and columns[0] - reach < rows[-1]:
            row_clips = self.clip_of[safe_rows]
            column_clips = self.clip_of[safe_columns]
            same = row_clips[:, None] == column_clips[None, :]
            jump = np.abs(columns[None, :] - rows[:, None] - 2 * self.half) < self.minimum_jump
            np.putmask(theta, same & jump, np.inf)

    def valid_pairs(self, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
        """Which (row, column) pairs are transitions: in range, and not a near no-op within one clip."""
        rows = np.asarray(rows, dtype=np.int64)
        columns = np.asarray(columns, dtype=np.int64)
        inside = (rows >= 0) & (rows < self.size) & (columns >= 0) & (columns < self.size)
        safe_rows = np.where(inside, rows, 0)
        safe_columns = np.where(inside, columns, 0)
        valid = inside & self.row_valid[safe_rows] & self.column_valid[safe_columns]
        same_clip = self.clip_of[safe_rows] == self.clip_of[safe_columns]
        no_op = same_clip & (np.abs(safe_columns - safe_rows - 2 * self.half) < self.minimum_jump)
        return valid & ~no_op

    def native_transition_frames(self, rows: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(source clip, source frame t1, target clip, target frame t2, target blend start frame) in native frames."""
        rows = np.asarray(rows, dtype=np.int64)
        columns = np.asarray(columns, dtype=np.int64)
        source_clip = self.clip_of[rows]
        target_clip = self.clip_of[columns]
        source_rate = np.array([clip.frames_per_second for clip in self.clips])[source_clip]
        target_rate = np.array([clip.frames_per_second for clip in self.clips])[target_clip]
        target_count = np.array([clip.frame_count for clip in self.clips])[target_clip]
        source_count = np.array([clip.frame_count for clip in self.clips])[source_clip]
        source_frame = np.clip(np.rint(self.times[rows] * source_rate).astype(np.int64), 0, source_count - 1)
        target_frame = np.clip(np.rint(self.times[columns] * target_rate).astype(np.int64), 0, target_count - 1)
        start_frame = np.clip(np.rint(target_frame - self.blend_window * target_rate).astype(np.int64), 0, target_count - 1)
        return source_clip, source_frame, target_clip, target_frame, start_frame


def _analysis_grid(
    clips: Sequence[Clip],
    *,
    blend_window: float,
    analysis_rate: float,
    joint_weights,
    velocity_weight: float,
    minimum_jump: float,
    height_factor: float = 0.06,
    speed_factor: float = 0.5,
) -> AnalysisGrid:
    if not clips:
        raise UsageError("a motion graph needs at least one clip")
    if not (blend_window > 0.0 and math.isfinite(blend_window)):
        raise UsageError(f"blend_window must be a positive number of seconds, got {blend_window!r}")
    if not (analysis_rate > 0.0 and math.isfinite(analysis_rate)):
        raise UsageError(f"analysis_rate must be positive, got {analysis_rate!r}")
    _check_same_skeleton(clips)
    for clip in clips:
        if min(clip.foot_joints) < 0:
            raise BadDataError(f"clip {clip.name!r} does not name its foot joints (foot_joints={clip.foot_joints!r})")
        if clip.duration + 1e-9 < blend_window:
            raise BadDataError(
                f"clip {clip.name!r} lasts {clip.duration!r} s, shorter than the blend window of {blend_window!r} s"
            )
    # The rate nearest the requested one (not above it) at which Δt/2 is a
    # whole number of samples, so Θ's three samples are grid samples.
    half = max(1, int(math.floor(analysis_rate * blend_window / 2.0 + 1e-9)))
    rate = 2.0 * half / blend_window
    weights = _resolve_weights(clips[0], joint_weights)
    counts = np.array([int(math.floor(clip.duration * rate + 1e-9)) + 1 for clip in clips], dtype=np.int64)
    # Clips are laid out slowest first, so the velocity bound of the complete
    # search can skip whole stretches of slow-against-fast blocks.
    speeds = [float(np.mean(np.hypot(*np.diff(clip.local_translations[:, clip.root_joint][:, [0, 2]], axis=0).T)))
              * clip.frames_per_second for clip in clips]
    layout = np.argsort(speeds, kind="stable")
    starts = np.zeros(len(clips), dtype=np.int64)
    starts[layout] = np.concatenate(([0], np.cumsum(counts[layout])[:-1]))
    clip_of = np.repeat(layout, counts[layout])
    local = np.arange(int(counts.sum())) - np.repeat(starts[layout], counts[layout])
    times = local / rate
    last = np.repeat(counts[layout] - 1, counts[layout])
    row_valid = local <= last - 2 * half
    column_valid = local >= 2 * half
    table = _JointFrames.of(clips, list(np.flatnonzero(weights > 0.0)) + [clips[0].root_joint])
    features = _table_features(table, clip_of, times, weights, clips[0].root_joint, _velocity_step(rate), velocity_weight)
    rotations = features.rotations
    # Hemisphere of each joint around its library mean: makes signed dot
    # products equal |dot| wherever the rotations cluster (see _needs_abs).
    mean = quat.normalize(rotations.mean(axis=0))
    signs = np.where(np.einsum("nkc,kc->nk", rotations, mean) < 0.0, -1.0, 1.0)
    features = PostureFeatures(
        root_velocities=features.root_velocities,
        rotations=rotations * signs[..., None],
        weights=features.weights,
        joints=features.joints,
        velocity_weight=float(velocity_weight),
    )
    chain = _JointFrames.feet_chains(clips)
    tables = _contact_tables(clips, height_factor, speed_factor, chain)
    contacts = tuple(table[0] for table in tables)
    contact_speeds = tuple(table[1] for table in tables)
    return AnalysisGrid(
        clips=tuple(clips),
        rate=rate,
        half=half,
        blend_window=float(blend_window),
        starts=starts,
        clip_of=clip_of,
        times=times,
        features=features,
        row_valid=row_valid,
        column_valid=column_valid,
        minimum_jump=int(math.ceil(minimum_jump * rate)),
        contacts=contacts,
        contact_speeds=contact_speeds,
        chain=chain,
    )


def _direct_theta(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, *, chunk: int = 32768) -> np.ndarray:
    """Θ for (row, column) sample pairs from gathered float32 features, in chunks of bounded memory."""
    rows = np.asarray(rows, dtype=np.int64).reshape(-1)
    columns = np.asarray(columns, dtype=np.int64).reshape(-1)
    rotations, velocities, weights = grid._gather_features
    result = np.empty(rows.shape[0])
    half = grid.half
    last = grid.size - 1
    for start in range(0, rows.shape[0], chunk):
        row_chunk = rows[start:start + chunk]
        column_chunk = columns[start:start + chunk]
        total = np.zeros(row_chunk.shape[0], dtype=np.float32)
        for sample, weight in enumerate(SAMPLE_WEIGHTS):
            source = np.clip(row_chunk + sample * half, 0, last)
            target = np.clip(column_chunk - (2 - sample) * half, 0, last)
            dots = np.abs(np.einsum("pkc,pkc->pk", rotations[source], rotations[target]))
            np.minimum(dots, 1.0, out=dots)
            distance = np.arccos(dots, out=dots) @ weights
            distance += np.linalg.norm(velocities[source] - velocities[target], axis=-1)
            total += np.float32(weight) * distance
        result[start:start + chunk] = total
    return result


class _DistanceBlocks:
    """Blockwise float32 posture distances and Θ, the hot loop of the complete search.

    One block of D is ``velocity + Σ_k 2 w_k acos|Q_k Q_kᵀ|`` over a window of
    samples: K small matrix products (one per weighted joint) feeding one
    arccos pass and one weighted sum, all in cache-sized buffers. Because D is
    symmetric, one window serves Θ of block (I, J) and of block (J, I).

    With a ``limit``, the velocity term comes first: it alone is a lower
    bound of D, so Θ from it alone bounds Θ from below, and the joint terms
    are only computed over the part of the window (a bounding box) that
    some Θ below the limit needs. Everything else is +inf. (Clips are laid
    out on the grid by speed, so slow and fast motion fall into different
    blocks and those boxes are small or empty.)
    """

    def __init__(self, grid: AnalysisGrid, block: int, halo: int = 1):
        self.grid = grid
        self.block = int(block)
        self.halo = int(halo)
        self.margin = 2 * grid.half + int(halo)
        self.left, self.right, self.velocities, self.squared, self.weights, self.needs_abs = grid._float32
        self.abs_joints = np.flatnonzero(self.needs_abs)
        window = self.block + 2 * self.margin
        self.product_buffer = np.empty(len(self.weights) * window * window, dtype=np.float32)
        self.sum_buffer = np.empty(window * window, dtype=np.float32)
        self.window = np.empty((window, window), dtype=np.float32)
        self.velocity_window = np.empty((window, window), dtype=np.float32)

    def _velocity(self, r0: int, r1: int, c0: int, c1: int, out: np.ndarray) -> None:
        velocity = self.velocities[r0:r1] @ self.velocities[c0:c1].T
        velocity *= -2.0
        velocity += self.squared[r0:r1, None]
        velocity += self.squared[None, c0:c1]
        np.maximum(velocity, 0.0, out=velocity)
        np.sqrt(velocity, out=out)

    def _joints(self, r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
        rows, columns = r1 - r0, c1 - c0
        joint_count = len(self.weights)
        products = self.product_buffer[:joint_count * rows * columns].reshape(joint_count, rows, columns)
        np.matmul(self.left[:, r0:r1], self.right[:, :, c0:c1], out=products)
        for joint in self.abs_joints:
            np.abs(products[joint], out=products[joint])
        np.minimum(products, 1.0, out=products)
        np.arccos(products, out=products)
        summed = self.sum_buffer[:rows * columns]
        # einsum's own loop: a BLAS matrix-vector product here spawns threads
        # that cost more than the sum on a busy machine.
        np.einsum("k,km->m", self.weights, products.reshape(joint_count, -1), out=summed)
        return summed.reshape(rows, columns)

    def theta_pair(self, i0: int, i1: int, j0: int, j1: int, halo: int, limit: float | None = None
                   ) -> tuple[np.ndarray, np.ndarray | None]:
        """Θ over rows [i0−halo, i1+halo) × columns [j0−halo, j1+halo), and the mirrored block (J rows, I columns) unless I == J.

        ``halo`` must not exceed the engine's. With ``limit``, values at or
        above it may come out as +inf (see the class docstring).
        """
        half = self.grid.half
        margin = self.margin
        size = self.grid.size
        row_start, column_start = i0 - margin, j0 - margin
        size_rows, size_columns = i1 - i0 + 2 * margin, j1 - j0 + 2 * margin
        window = self.window[:size_rows, :size_columns]
        window.fill(np.inf)
        r0, r1 = max(row_start, 0), min(row_start + size_rows, size)
        c0, c1 = max(column_start, 0), min(column_start + size_columns, size)
        a0, a1 = i0 - halo - row_start, i1 + halo - row_start
        b0, b1 = j0 - halo - column_start, j1 + halo - column_start
        mirrored_wanted = not (i0 == j0 and i1 == j1)
        if r1 > r0 and c1 > c0:
            box = (r0, r1, c0, c1)
            if limit is not None:
                velocity = self.velocity_window[:size_rows, :size_columns]
                velocity.fill(np.inf)
                self._velocity(r0, r1, c0, c1, velocity[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start])
                box = self._needed_box(velocity, a0, a1, b0, b1, limit, mirrored_wanted, row_start, column_start)
            if box is not None:
                r0, r1, c0, c1 = box
                target = window[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start]
                target[...] = self._joints(r0, r1, c0, c1)
                if limit is not None:
                    target += self.velocity_window[r0 - row_start:r1 - row_start, c0 - column_start:c1 - column_start]
                else:
                    velocity = self.velocity_window[:r1 - r0, :c1 - c0]
                    self._velocity(r0, r1, c0, c1, velocity)
                    target += velocity
        return self._theta_views(window, a0, a1, b0, b1, half, mirrored_wanted)

    @staticmethod
    def _theta_views(window, a0, a1, b0, b1, half, mirrored_wanted):
        u0, u1, u2 = SAMPLE_WEIGHTS
        theta = u0 * window[a0:a1, b0 - 2 * half:b1 - 2 * half]
        theta += u1 * window[a0 + half:a1 + half, b0 - half:b1 - half]
        theta += u2 * window[a0 + 2 * half:a1 + 2 * half, b0:b1]
        if not mirrored_wanted:
            return theta, None
        # Θ(b, a) = Σ u_s D(b + s·half, a − (2 − s)·half) = Σ u_s D(a − (2 − s)·half, b + s·half).
        mirrored = u0 * window[a0 - 2 * half:a1 - 2 * half, b0:b1]
        mirrored += u1 * window[a0 - half:a1 - half, b0 + half:b1 + half]
        mirrored += u2 * window[a0:a1, b0 + 2 * half:b1 + 2 * half]
        return theta, mirrored.T

    def _needed_box(self, velocity, a0, a1, b0, b1, limit, mirrored_wanted, row_start, column_start):
        """Absolute (r0, r1, c0, c1) of the D samples that Θ below ``limit`` can need, or None."""
        half = self.grid.half
        # A hair of slack: the float32 sums of the bound and of Θ round differently.
        bound_theta, bound_mirrored = self._theta_views(velocity, a0, a1, b0, b1, half, mirrored_wanted)
        row_low, row_high, column_low, column_high = [], [], [], []
        need = bound_theta < limit + 1e-4
        if need.any():
            rows = np.flatnonzero(need.any(axis=1))
            columns = np.flatnonzero(need.any(axis=0))
            row_low.append(a0 + rows[0])
            row_high.append(a0 + rows[-1] + 2 * half + 1)
            column_low.append(b0 + columns[0] - 2 * half)
            column_high.append(b0 + columns[-1] + 1)
        if bound_mirrored is not None:
            need = bound_mirrored.T < limit + 1e-4
            if need.any():
                rows = np.flatnonzero(need.any(axis=1))
                columns = np.flatnonzero(need.any(axis=0))
                row_low.append(a0 + rows[0] - 2 * half)
                row_high.append(a0 + rows[-1] + 1)
                column_low.append(b0 + columns[0])
                column_high.append(b0 + columns[-1] + 2 * half + 1)
        if not row_low:
            return None
        size = self.grid.size
        r0 = max(min(row_low) + row_start, 0)
        r1 = min(max(row_high) + row_start, size)
        c0 = max(min(column_low) + column_start, 0)
        c1 = min(max(column_high) + column_start, size)
        if r1 <= r0 or c1 <= c0:
            return None
        return r0, r1, c0, c1


def _block_ranges(size: int, block: int) -> list[tuple[int, int]]:
    return [(start, min(start + block, size)) for start in range(0, size, block)]


_NEIGHBOURS = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))


def _settled_minima_in(grid: AnalysisGrid, theta: np.ndarray, row0: int, column0: int, halo: int, threshold: float,
                       epsilon: int, slide_weight: float):
    """Local minima of a Θ block below ``threshold``, each settled on its best clean pair within ±epsilon.

    ``theta`` covers rows ``row0 − halo …`` and columns ``column0 − halo …``
    (halo ≥ max(1, epsilon)); it is overwritten with +inf where no transition
    is allowed. A sample is a minimum when no valid 8-neighbour is lower
    (plateaus keep their first sample in raster order). Settling is
    :func:`_settle_on_contacts` done on the block's own Θ values.
    """
    rows_all = np.arange(row0 - halo, row0 - halo + theta.shape[0])
    columns_all = np.arange(column0 - halo, column0 - halo + theta.shape[1])
    grid.mask_invalid(theta, rows_all, columns_all)
    height, width = theta.shape[0] - 2 * halo, theta.shape[1] - 2 * halo
    inner = theta[halo:halo + height, halo:halo + width]
    # The left and right neighbours are tested densely first: that thins the
    # sub-threshold samples (valleys run diagonally) before any gather.
    candidates = inner < threshold
    candidates &= inner < theta[halo:halo + height, halo - 1:halo - 1 + width]
    candidates &= inner <= theta[halo:halo + height, halo + 1:halo + 1 + width]
    local_rows, local_columns = np.nonzero(candidates)
    if local_rows.size == 0:
        return None
    values = inner[local_rows, local_columns]
    is_minimum = np.ones(local_rows.size, dtype=bool)
    for step_row, step_column in _NEIGHBOURS:
        if step_row == 0:
            continue
        neighbour = theta[local_rows + halo + step_row, local_columns + halo + step_column]
        earlier = step_row < 0 or (step_row == 0 and step_column < 0)
        is_minimum &= (values < neighbour) if earlier else (values <= neighbour)
    local_rows, local_columns = local_rows[is_minimum], local_columns[is_minimum]
    if local_rows.size == 0:
        return None
    steps = np.arange(-epsilon, epsilon + 1)
    step_rows, step_columns = (values.ravel() for values in np.meshgrid(steps, steps, indexing="ij"))
    near_rows = local_rows[:, None] + step_rows[None, :]
    near_columns = local_columns[:, None] + step_columns[None, :]
    near_theta = theta[near_rows + halo, near_columns + halo]
    absolute_rows = np.clip(near_rows + row0, 0, grid.size - 1)
    absolute_columns = np.clip(near_columns + column0, 0, grid.size - 1)
    same_clips = (grid.clip_of[absolute_rows] == grid.clip_of[local_rows + row0][:, None]) & (
        grid.clip_of[absolute_columns] == grid.clip_of[local_columns + column0][:, None])
    clean, _, _, slide = grid.contact_pairs(absolute_rows, absolute_columns)
    score = np.where(clean & same_clips & (near_theta < threshold), near_theta + slide_weight * slide, np.inf)
    best = np.argmin(score, axis=1)
    pick = np.arange(best.size)
    chosen_theta = near_theta[pick, best]
    keep = np.isfinite(score[pick, best]) & (chosen_theta < threshold)
    if not np.any(keep):
        return None
    return absolute_rows[pick, best][keep], absolute_columns[pick, best][keep], chosen_theta[keep].astype(np.float64)


def _complete_search(grid: AnalysisGrid, threshold: float, *, epsilon: int, slide_weight: float, block: int = 256,
                     workers: int = 1):
    """S0: every local minimum of Θ below ``threshold`` over all sample pairs, blockwise, settled on clean frames."""
    engine_count = max(1, int(workers))
    halo = max(1, int(epsilon))
    ranges = _block_ranges(grid.size, block)
    jobs = [(first, second) for first in range(len(ranges)) for second in range(first, len(ranges))]

    def run(job_list):
        engine = _DistanceBlocks(grid, block, halo)
        found = []
        for first, second in job_list:
            i0, i1 = ranges[first]
            j0, j1 = ranges[second]
            theta, mirrored = engine.theta_pair(i0, i1, j0, j1, halo=halo, limit=threshold)
            for values, row0, column0 in ((theta, i0, j0), (mirrored, j0, i0)):
                if values is None:
                    continue
                result = _settled_minima_in(grid, values, row0, column0, halo, threshold, epsilon, slide_weight)
                if result is not None:
                    found.append(result)
        return found

    if engine_count == 1 or len(jobs) < 2 * engine_count:
        found = run(jobs)
    else:
        from concurrent.futures import ThreadPoolExecutor

        # The shared tables are built once, before the threads read them.
        grid._float32, grid.sample_contacts  # noqa: B018

        # numpy releases the GIL inside matmul and ufunc loops, so threads
        # share the blocks; interleaved job lists keep the load balanced and
        # the concatenation order (hence the result) fixed.
        shares = [jobs[index::engine_count] for index in range(engine_count)]
        with ThreadPoolExecutor(max_workers=engine_count) as pool:
            found = [item for part in pool.map(run, shares) for item in part]
    if not found:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    rows = np.concatenate([item[0] for item in found])
    columns = np.concatenate([item[1] for item in found])
    values = np.concatenate([item[2] for item in found])
    # Neighbouring minima often settle on the same clean pair; keep one.
    order = np.lexsort((values, columns, rows))
    rows, columns, values = rows[order], columns[order], values[order]
    first = np.ones(rows.size, dtype=bool)
    first[1:] = (rows[1:] != rows[:-1]) | (columns[1:] != columns[:-1])
    return rows[first], columns[first], values[first]


def transition_cost_matrix(
    clips: Sequence[Clip],
    *,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    analysis_rate: float = 30.0,
    joint_weights=None,
    velocity_weight: float = 1.0,
    minimum_jump: float = 0.5,
    block: int = 192,
) -> tuple[np.ndarray, AnalysisGrid]:
    """The full Θ matrix over the analysis grid (float32, NaN where no transition), for small libraries.

    Computed by the same blockwise engine as the complete search. Refuses
    grids whose matrix would exceed 1 GB. Returns ``(theta (N, N), grid)``.
    """
    grid = _analysis_grid(clips, blend_window=blend_window, analysis_rate=analysis_rate, joint_weights=joint_weights,
                          velocity_weight=velocity_weight, minimum_jump=minimum_jump)
    size = grid.size
    if size * size * 4 > 1 << 30:
        raise UsageError(f"a full Θ matrix of {size!r}² samples would exceed 1 GB; use build_motion_graph")
    matrix = np.full((size, size), np.nan, dtype=np.float32)
    engine = _DistanceBlocks(grid, block)
    ranges = _block_ranges(size, block)
    for first in range(len(ranges)):
        for second in range(first, len(ranges)):
            i0, i1 = ranges[first]
            j0, j1 = ranges[second]
            theta, mirrored = engine.theta_pair(i0, i1, j0, j1, halo=0)
            matrix[i0:i1, j0:j1] = theta
            if mirrored is not None:
                matrix[j0:j1, i0:i1] = mirrored
    rows, columns = np.meshgrid(np.arange(size), np.arange(size), indexing="ij")
    matrix[~grid.valid_pairs(rows, columns)] = np.nan
    return matrix, grid


def transition_costs(
    clips: Sequence[Clip],
    pairs: Sequence[tuple[int, float, int, float]],
    *,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    joint_weights=None,
    velocity_weight: float = 1.0,
    velocity_step: float = 1.0 / 30.0,
) -> np.ndarray:
    """Θ for explicit transitions ``(source clip, t1 s, target clip, t2 s)``, float64, directly from the clips.

    Each of the three samples is posture-compared at ``t1 + s`` and
    ``t2 − Δt + s`` seconds; nothing is snapped to the analysis grid.
    """
    weights = _resolve_weights(clips[0], joint_weights)
    costs = np.zeros(len(pairs))
    for index, (source, source_time, target, target_time) in enumerate(pairs):
        offsets = blend_window * np.array([0.0, 0.5, 1.0])
        features_a = posture_features(clips[source], source_time + offsets, joint_weights=weights,
                                      velocity_weight=velocity_weight, velocity_step=velocity_step)
        features_b = posture_features(clips[target], target_time - blend_window + offsets, joint_weights=weights,
                                      velocity_weight=velocity_weight, velocity_step=velocity_step)
        samples = np.arange(3)
        costs[index] = float(np.dot(SAMPLE_WEIGHTS, _feature_distance(features_a, samples, features_b, samples)))
    return costs


# ---------------------------------------------------------------------------
# Construction strategies


def _settle_on_contacts(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, limit: float, epsilon: int,
                        slide_weight: float):
    """Move each transition by up to ±epsilon samples at both ends onto footskate-clean frames.

    Clean means the same single foot planted at the source frame and at the
    target's blend start (:meth:`AnalysisGrid.contact_pairs`). In each
    neighbourhood the clean pair with the least ``Θ + slide_weight · slide``
    wins, so the pinned foot is as still as possible where the pin begins
    and ends. Returns ``(rows, columns, theta)`` of winners below ``limit``;
    transitions without a clean pair nearby are rejected.
    """
    rows = np.asarray(rows, dtype=np.int64)
    columns = np.asarray(columns, dtype=np.int64)
    if rows.size == 0:
        return rows, columns, np.zeros(0)
    steps = np.arange(-epsilon, epsilon + 1)
    step_count = steps.size * steps.size
    chunk = max(1, 65536 // step_count)
    kept_rows, kept_columns, kept_theta = [], [], []
    for start in range(0, rows.size, chunk):
        trial_rows, trial_columns, owner = _window_pairs(rows[start:start + chunk], columns[start:start + chunk], epsilon, epsilon)
        safe_rows = np.clip(trial_rows, 0, grid.size - 1)
        safe_columns = np.clip(trial_columns, 0, grid.size - 1)
        usable = grid.valid_pairs(trial_rows, trial_columns)
        usable &= grid.clip_of[safe_rows] == grid.clip_of[rows[start:start + chunk]][owner]
        usable &= grid.clip_of[safe_columns] == grid.clip_of[columns[start:start + chunk]][owner]
        winners = _cheapest_clean(grid, safe_rows[usable], safe_columns[usable], owner[usable], limit, slide_weight)
        kept_rows.append(winners[0])
        kept_columns.append(winners[1])
        kept_theta.append(winners[2])
    return np.concatenate(kept_rows), np.concatenate(kept_columns), np.concatenate(kept_theta)


def _cheapest_clean(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, owner: np.ndarray, limit: float,
                    slide_weight: float):
    """Per owner, the clean (row, column) pair of least ``Θ + slide_weight · slide``, if its Θ is below ``limit``."""
    clean, _, _, slide = grid.contact_pairs(rows, columns)
    rows, columns, owner, slide = rows[clean], columns[clean], owner[clean], slide[clean]
    if rows.size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    theta = _direct_theta(grid, rows, columns)
    score = theta + slide_weight * slide
    order = np.lexsort((columns, rows, score, owner))
    first = np.ones(order.size, dtype=bool)
    first[1:] = owner[order][1:] != owner[order][:-1]
    best = order[first]
    below = theta[best] < limit
    return rows[best][below], columns[best][below], theta[best][below]


def _valid_samples(grid: AnalysisGrid) -> tuple[np.ndarray, np.ndarray]:
    return np.flatnonzero(grid.row_valid), np.flatnonzero(grid.column_valid)


def _random_search(grid: AnalysisGrid, threshold: float, rng: np.random.Generator, *, max_edges: int, max_tries: int,
                   epsilon: int, slide_weight: float, batch: int = 4096):
    """SR: random sample pairs until ``max_edges`` clean transitions below θ or ``max_tries`` pairs drawn."""
    valid_rows, valid_columns = _valid_samples(grid)
    found_rows, found_columns, found_theta = [], [], []
    accepted = tried = 0
    while accepted < max_edges and tried < max_tries:
        count = min(batch, max_tries - tried)
        rows = valid_rows[rng.integers(0, valid_rows.size, count)]
        columns = valid_columns[rng.integers(0, valid_columns.size, count)]
        tried += count
        keep = grid.valid_pairs(rows, columns)
        rows, columns = rows[keep], columns[keep]
        theta = _direct_theta(grid, rows, columns)
        below = theta < threshold
        rows, columns, theta = _settle_on_contacts(grid, rows[below], columns[below], threshold, epsilon, slide_weight)
        take = min(max_edges - accepted, rows.size)
        found_rows.append(rows[:take])
        found_columns.append(columns[:take])
        found_theta.append(theta[:take])
        accepted += take
    if not found_rows:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    return np.concatenate(found_rows), np.concatenate(found_columns), np.concatenate(found_theta)


def _best_clean_in_windows(grid: AnalysisGrid, rows: np.ndarray, columns: np.ndarray, owner: np.ndarray, limit: float,
                           slide_weight: float):
    """Per owner, the best valid, footskate-clean (row, column) pair below ``limit`` (see :func:`_cheapest_clean`)."""
    inside = grid.valid_pairs(rows, columns)
    return _cheapest_clean(grid, rows[inside], columns[inside], owner[inside], limit, slide_weight)


def _window_pairs(row_centres: np.ndarray, column_centres: np.ndarray, row_radius: int, column_radius: int,
                  row_shift: int = 0, column_shift: int = 0):
    """All (row, column) pairs in rectangles around centre pairs, with the index of their rectangle."""
    row_steps = np.arange(-row_radius, row_radius + 1) + row_shift
    column_steps = np.arange(-column_radius, column_radius + 1) + column_shift
    step_rows, step_columns = (values.ravel() for values in np.meshgrid(row_steps, column_steps, indexing="ij"))
    rows = (np.asarray(row_centres)[:, None] + step_rows[None, :]).ravel()
    columns = (np.asarray(column_centres)[:, None] + step_columns[None, :]).ravel()
    owner = np.repeat(np.arange(len(row_centres)), step_rows.size)
    return rows, columns, owner


def _cycle_search(grid: AnalysisGrid, limit: float, *, window: float, slide_weight: float):
    """SC: per clip, the best clean transition from its last ``window`` seconds back to its first."""
    half = grid.half
    span = max(0, int(round(window * grid.rate)))
    row_centres, column_centres = [], []
    for index in range(len(grid.clips)):
        start = int(grid.starts[index])
        stop = start + int(np.count_nonzero(grid.clip_of == index))
        last_row = stop - 1 - 2 * half
        first_column = start + 2 * half
        if last_row < start:
            continue
        # Rectangle [last_row − span, last_row] × [first_column, first_column + span].
        row_centres.append(last_row - span // 2)
        column_centres.append(first_column + span // 2)
    if not row_centres:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    radius = span // 2
    rows, columns, owner = _window_pairs(np.array(row_centres), np.array(column_centres), radius, radius)
    owner_clip = grid.clip_of[np.clip(np.array(row_centres), 0, grid.size - 1)]
    same = (grid.clip_of[np.clip(rows, 0, grid.size - 1)] == owner_clip[owner]) & (grid.clip_of[np.clip(columns, 0, grid.size - 1)] == owner_clip[owner])
    return _best_clean_in_windows(grid, rows[same], columns[same], owner[same], limit, slide_weight)


def _gait_segments(grid: AnalysisGrid) -> dict[str, np.ndarray]:
    """Segments between touch-downs, per clip: start/end samples, the feet touching down there, heading change (rad)."""
    parts: dict[str, list[np.ndarray]] = {"start": [], "end": [], "start_foot": [], "end_foot": [], "turn": []}
    for index, clip in enumerate(grid.clips):
        foot_planted = grid.contacts[index].any(axis=2)
        touchdown = np.zeros(foot_planted.shape, dtype=bool)
        touchdown[1:] = foot_planted[1:] & ~foot_planted[:-1]
        events = np.flatnonzero(touchdown.any(axis=1))
        if events.size < 2:
            continue
        event_feet = np.argmax(touchdown[events], axis=1)
        heading = _smoothed_heading(clip)[events]
        offset = int(grid.starts[index])
        last = offset + int(np.count_nonzero(grid.clip_of == index)) - 1
        samples = np.clip(np.rint(events / clip.frames_per_second * grid.rate).astype(np.int64) + offset, offset, last)
        parts["start"].append(samples[:-1])
        parts["end"].append(samples[1:])
        parts["start_foot"].append(event_feet[:-1])
        parts["end_foot"].append(event_feet[1:])
        parts["turn"].append(np.diff(heading))
    return {key: (np.concatenate(values) if values else np.zeros(0)) for key, values in parts.items()}


def _smoothed_heading(clip: Clip, seconds: float = 1.0) -> np.ndarray:
    """(F,) unwrapped root heading averaged over ``seconds`` (about one stride), which cancels the pelvis's sway."""
    heading = np.unwrap(root_frames(clip)[:, 0])
    reach = max(1, int(round(0.5 * seconds * clip.frames_per_second)))
    padded = np.concatenate((np.full(reach, heading[0]), heading, np.full(reach, heading[-1])))
    sums = np.concatenate(([0.0], np.cumsum(padded)))
    width = 2 * reach + 1
    return (sums[width:] - sums[:-width]) / width


def _direction_search(grid: AnalysisGrid, threshold: float, rng: np.random.Generator, *, bins_degrees: Sequence[float],
                      representatives: tuple[int, int], epsilon: int, slide_weight: float):
    """SD: gait segments classed by pelvis heading change; best transitions between random representatives of every class pair.

    The heading is averaged over about a stride (:func:`_smoothed_heading`),
    so a segment's class says where the walk is going, not how the pelvis
    sways within the step.

    For every ordered pair of classes, ``representatives[0]`` random source
    segments each try ``representatives[1]`` random target segments that
    open with the foot the source closes with. A transition leaves a source
    segment at its closing touch-down and enters a target segment so that
    the blend starts at the target's opening touch-down, each within
    ±epsilon samples; the best clean one per (source, target) is kept.
    """
    segments = _gait_segments(grid)
    if segments["start"].size == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    # np.digitize over increasing bins numbers the sharpest right turn 0;
    # flip so class indices follow DIRECTION_CLASSES (left first).
    classes = len(DIRECTION_CLASSES) - 1 - np.digitize(np.degrees(segments["turn"]), np.asarray(bins_degrees, dtype=np.float64))
    source_count, target_count = representatives
    row_centres, column_centres = [], []
    for source_class in range(len(DIRECTION_CLASSES)):
        sources = np.flatnonzero(classes == source_class)
        if sources.size == 0:
            continue
        for target_class in range(len(DIRECTION_CLASSES)):
            for source in rng.choice(sources, size=min(source_count, sources.size), replace=False):
                # The target must open with the foot the source closes with,
                # so the same foot can stay planted through the blend.
                targets = np.flatnonzero((classes == target_class) & (segments["start_foot"] == segments["end_foot"][source]))
                if targets.size == 0:
                    continue
                for target in rng.choice(targets, size=min(target_count, targets.size), replace=False):
                    row_centres.append(int(segments["end"][source]))
                    column_centres.append(int(segments["start"][target]) + 2 * grid.half)
    if not row_centres:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    rows, columns, owner = _window_pairs(np.array(row_centres), np.array(column_centres), epsilon, epsilon)
    return _best_clean_in_windows(grid, rows, columns, owner, threshold, slide_weight)


def _suggested_threshold(grid: AnalysisGrid, rng: np.random.Generator, samples: int = 20000) -> float:
    """The 5th percentile of Θ over random valid sample pairs."""
    valid_rows, valid_columns = _valid_samples(grid)
    if valid_rows.size == 0 or valid_columns.size == 0:
        return float("nan")
    rows = valid_rows[rng.integers(0, valid_rows.size, samples)]
    columns = valid_columns[rng.integers(0, valid_columns.size, samples)]
    keep = grid.valid_pairs(rows, columns)
    if not np.any(keep):
        return float("nan")
    return float(np.percentile(_direct_theta(grid, rows[keep], columns[keep]), 5.0))


# ---------------------------------------------------------------------------
# The graph


@dataclass(frozen=True)
class Edge:
    """One edge of a motion graph.

    ``kind`` is ``"clip"`` (play the source clip from the source node's frame
    to the target node's frame) or ``"transition"`` (blend over
    ``blend_window`` seconds into the target clip, arriving at the target
    node's frame). ``cost`` is Θ (0 for clip edges), ``duration`` seconds.
    For transitions, ``alignment`` = (heading rad, x m, z m) is the rigid 2D
    transform about Y that moves the target clip into the source clip's
    space; ``pin_foot`` (0 left, 1 right) and ``pin_joint`` name the planted
    contact point held during the first ``pin_duration`` seconds of the
    blend. ``strategy`` says which strategy found the transition.
    """

    source: int
    target: int
    kind: str
    cost: float
    duration: float
    blend_window: float
    label: str
    alignment: tuple[float, float, float] = (0.0, 0.0, 0.0)
    pin_foot: int = -1
    pin_joint: int = -1
    pin_duration: float = 0.0
    strategy: str = ""


@dataclass(frozen=True)
class PruneReport:
    """What pruning to the largest strongly connected component removed."""

    components: int
    kept_nodes: int
    removed_nodes: int
    removed_edges: int
    removed_transitions: int
    removed_clip_seconds: float
    clips_without_nodes: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class MotionGraph:
    """A motion graph over clips sharing one skeleton, stored as parallel arrays.

    Node ``n`` is frame ``node_frames[n]`` (native) of clip
    ``node_clips[n]``; nodes are sorted by (clip, frame). Edge ``e`` goes
    from ``edge_sources[e]`` to ``edge_targets[e]`` (see :class:`Edge` for
    the meaning of the other ``edge_*`` arrays; ``edge_alignments`` is (E, 3));
    edges are sorted by (source, kind: clip first, target). ``strategies``
    lists the construction strategies applied, ``parameters`` their settings
    (θ, Δt, seed, …), ``pruned`` what the strongly-connected pruning removed
    (None if skipped). :attr:`edges` gives the same edges as objects.
    """

    clips: tuple[Clip, ...]
    node_clips: np.ndarray
    node_frames: np.ndarray
    edge_sources: np.ndarray
    edge_targets: np.ndarray
    edge_kinds: np.ndarray
    edge_costs: np.ndarray
    edge_durations: np.ndarray
    edge_blend_windows: np.ndarray
    edge_labels: np.ndarray
    edge_alignments: np.ndarray
    edge_pin_feet: np.ndarray
    edge_pin_joints: np.ndarray
    edge_pin_durations: np.ndarray
    edge_strategies: np.ndarray
    strategies: tuple[str, ...]
    parameters: Mapping[str, object]
    pruned: PruneReport | None = None

    @property
    def node_count(self) -> int:
        return int(self.node_clips.shape[0])

    @property
    def edge_count(self) -> int:
        return int(self.edge_sources.shape[0])

    @property
    def transition_count(self) -> int:
        return int(np.count_nonzero(self.edge_kinds == "transition"))

    @property
    def frames_per_second(self) -> float:
        """The output rate of synthesis: the first clip's rate."""
        return self.clips[0].frames_per_second

    @cached_property
    def edges(self) -> tuple[Edge, ...]:
        """The edges as :class:`Edge` objects, in edge order."""
        return tuple(
            Edge(int(source), int(target), str(kind), float(cost), float(duration), float(window), str(label),
                 (float(alignment[0]), float(alignment[1]), float(alignment[2])), int(foot), int(joint), float(pin),
                 str(strategy))
            for source, target, kind, cost, duration, window, label, alignment, foot, joint, pin, strategy in zip(
                self.edge_sources.tolist(), self.edge_targets.tolist(), self.edge_kinds.tolist(), self.edge_costs.tolist(),
                self.edge_durations.tolist(), self.edge_blend_windows.tolist(), self.edge_labels.tolist(),
                self.edge_alignments.tolist(), self.edge_pin_feet.tolist(), self.edge_pin_joints.tolist(),
                self.edge_pin_durations.tolist(), self.edge_strategies.tolist())
        )

    @cached_property
    def out_edges(self) -> tuple[tuple[int, ...], ...]:
        """Edge indices leaving each node, in edge order."""
        order = np.argsort(self.edge_sources, kind="stable")
        bounds = np.searchsorted(self.edge_sources[order], np.arange(self.node_count + 1))
        listed = order.tolist()
        return tuple(tuple(listed[bounds[node]:bounds[node + 1]]) for node in range(self.node_count))

    def node(self, clip: int, frame: int) -> int:
        """The node at (clip index, native frame); UsageError if there is none."""
        matches = np.flatnonzero((self.node_clips == clip) & (self.node_frames == frame))
        if matches.size == 0:
            raise UsageError(f"no node at clip {clip!r} frame {frame!r}")
        return int(matches[0])

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Parallel numpy arrays of the graph, keyed like the ``MotionGraph`` USD schema (without ``graph:``).

        Schema attributes: ``nodeClips``, ``nodeFrames``, ``edgeSources``,
        ``edgeTargets``, ``edgeKinds``, ``edgeCosts``, ``edgeDurations``,
        ``edgeBlendWindows``, ``edgeLabels``, ``strategies``, ``threshold``,
        ``blendDuration``, ``maxEdges``, ``seed``. Extra, for a lossless round
        trip (:meth:`from_arrays`): ``edgeAlignments`` (E, 3: heading rad, x m,
        z m), ``edgePinFeet``, ``edgePinJoints``, ``edgePinDurations`` (s),
        ``edgeStrategies``.
        """
        return {
            "nodeClips": self.node_clips.astype(np.int32),
            "nodeFrames": self.node_frames.astype(np.int32),
            "edgeSources": self.edge_sources.astype(np.int32),
            "edgeTargets": self.edge_targets.astype(np.int32),
            "edgeKinds": self.edge_kinds.astype(str),
            "edgeCosts": self.edge_costs.astype(np.float32),
            "edgeDurations": self.edge_durations.astype(np.float32),
            "edgeBlendWindows": self.edge_blend_windows.astype(np.float32),
            "edgeLabels": self.edge_labels.astype(str),
            "strategies": np.array(self.strategies, dtype=str),
            "threshold": np.float32(self.parameters["threshold"]),
            "blendDuration": np.float32(self.parameters["blend_window"]),
            "maxEdges": np.int32(self.parameters["max_edges"] if "SR" in self.strategies else 0),
            "seed": np.int32(self.parameters["seed"]),
            "edgeAlignments": self.edge_alignments.astype(np.float64).reshape(-1, 3),
            "edgePinFeet": self.edge_pin_feet.astype(np.int32),
            "edgePinJoints": self.edge_pin_joints.astype(np.int32),
            "edgePinDurations": self.edge_pin_durations.astype(np.float32),
            "edgeStrategies": self.edge_strategies.astype(str),
        }

    @classmethod
    def from_arrays(cls, clips: Sequence[Clip], arrays: Mapping[str, np.ndarray],
                    parameters: Mapping[str, object] | None = None) -> "MotionGraph":
        """Rebuild a graph from :meth:`to_arrays` output (e.g. read back from a USD layer) and its clips.

        Missing extras default to no alignment and no pin. ``parameters``
        default to the stored threshold, blend window, seed and edge budget;
        search also needs ``analysis_rate``, ``velocity_weight`` and
        ``joint_weights`` for pose queries, taken from the clips' defaults
        when absent.
        """
        clips = tuple(clips)
        node_clips = np.asarray(arrays["nodeClips"], dtype=np.int64)
        node_frames = np.asarray(arrays["nodeFrames"], dtype=np.int64)
        sources = np.asarray(arrays["edgeSources"], dtype=np.int64)
        targets = np.asarray(arrays["edgeTargets"], dtype=np.int64)
        count = sources.shape[0]
        if node_clips.shape != node_frames.shape or targets.shape != (count,):
            raise BadDataError("motion graph arrays differ in length")
        if count and (sources.min() < 0 or targets.min() < 0 or max(sources.max(), targets.max()) >= node_clips.size):
            raise BadDataError("motion graph edges refer to missing nodes")
        if node_clips.size and (node_clips.min() < 0 or node_clips.max() >= len(clips)):
            raise BadDataError(f"motion graph nodes refer to missing clips (have {len(clips)!r})")
        frame_counts = np.array([clip.frame_count for clip in clips])
        if node_clips.size and np.any((node_frames < 0) | (node_frames >= frame_counts[node_clips])):
            raise BadDataError("motion graph nodes refer to frames outside their clips")

        def extra(key, default, dtype):
            return np.asarray(arrays[key], dtype=dtype) if key in arrays else np.full(count, default, dtype=dtype)

        settings = dict(parameters or {})
        settings.setdefault("threshold", float(arrays.get("threshold", DEFAULT_THRESHOLD)))
        settings.setdefault("blend_window", float(arrays.get("blendDuration", DEFAULT_BLEND_WINDOW)))
        settings.setdefault("seed", int(arrays.get("seed", 0)))
        settings.setdefault("max_edges", int(arrays.get("maxEdges", 0)))
        settings.setdefault("velocity_weight", 1.0)
        settings.setdefault("joint_weights", tuple(default_joint_weights(clips[0])))
        settings.setdefault("analysis_rate", 2.0 * max(1, int(math.floor(30.0 * settings["blend_window"] / 2.0 + 1e-9)))
                            / settings["blend_window"])
        alignments = np.asarray(arrays["edgeAlignments"], dtype=np.float64).reshape(-1, 3) if "edgeAlignments" in arrays \
            else np.zeros((count, 3))
        return cls(
            clips=clips, node_clips=node_clips, node_frames=node_frames, edge_sources=sources, edge_targets=targets,
            edge_kinds=np.asarray(arrays["edgeKinds"]).astype(str),
            edge_costs=np.asarray(arrays["edgeCosts"], dtype=np.float64),
            edge_durations=np.asarray(arrays["edgeDurations"], dtype=np.float64),
            edge_blend_windows=np.asarray(arrays["edgeBlendWindows"], dtype=np.float64),
            edge_labels=np.asarray(arrays.get("edgeLabels", np.full(count, ""))).astype(str),
            edge_alignments=alignments,
            edge_pin_feet=extra("edgePinFeet", -1, np.int64),
            edge_pin_joints=extra("edgePinJoints", -1, np.int64),
            edge_pin_durations=extra("edgePinDurations", 0.0, np.float64),
            edge_strategies=np.asarray(arrays.get("edgeStrategies", np.full(count, ""))).astype(str),
            strategies=tuple(str(name) for name in arrays.get("strategies", ())),
            parameters=settings,
        )


def strongly_connected_components(node_count: int, sources: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """(node_count,) component index of every node (Tarjan's algorithm, iterative, no recursion).

    Components are numbered in the order Tarjan completes them (reverse
    topological order of the condensation).
    """
    sources = np.asarray(sources, dtype=np.int64)
    targets = np.asarray(targets, dtype=np.int64)
    order = np.argsort(sources, kind="stable")
    sorted_targets = targets[order].tolist()
    starts = np.searchsorted(sources[order], np.arange(node_count + 1)).tolist()
    index_of = [-1] * node_count
    low = [0] * node_count
    on_stack = [False] * node_count
    component = [-1] * node_count
    stack: list[int] = []
    counter = 0
    components = 0
    for root in range(node_count):
        if index_of[root] >= 0:
            continue
        # Each frame is [node, next edge position]; the explicit stack replaces recursion.
        work = [[root, starts[root]]]
        index_of[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            frame = work[-1]
            node, position = frame
            if position < starts[node + 1]:
                frame[1] = position + 1
                child = sorted_targets[position]
                if index_of[child] < 0:
                    index_of[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack[child] = True
                    work.append([child, starts[child]])
                elif on_stack[child]:
                    low[node] = min(low[node], index_of[child])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index_of[node]:
                while True:
                    member = stack.pop()
                    on_stack[member] = False
                    component[member] = components
                    if member == node:
                        break
                components += 1
    return np.array(component, dtype=np.int64)


def _merge_duplicates(transitions: dict[str, np.ndarray], clips: Sequence[Clip], window: float) -> np.ndarray:
    """Indices of transitions kept after merging proximal duplicates (same clips, both ends within ``window`` s).

    Vectorised suppression on a grid of ``window``-sized cells: each cell
    keeps its cheapest transition, then a survivor is dropped if a cheaper
    survivor in a neighbouring cell lies within ``window`` at both ends.
    Ties go to the earlier strategy.
    """
    count = transitions["theta"].shape[0]
    if count == 0:
        return np.zeros(0, dtype=np.int64)
    rank = np.empty(count, dtype=np.int64)
    rank[np.lexsort((transitions["order"], transitions["theta"]))] = np.arange(count)
    rates = np.array([clip.frames_per_second for clip in clips])
    source_reach = np.maximum(1, np.rint(window * rates[transitions["source_clip"]])).astype(np.int64)
    target_reach = np.maximum(1, np.rint(window * rates[transitions["target_clip"]])).astype(np.int64)
    source_cell = transitions["source_frame"] // source_reach
    target_cell = transitions["target_frame"] // target_reach
    span = int(max(source_cell.max(), target_cell.max())) + 3
    pair = transitions["source_clip"] * len(clips) + transitions["target_clip"]

    def key(pairs, source, target):
        return (pairs * span + source + 1) * span + target + 1

    keys = key(pair, source_cell, target_cell)
    by_rank = np.argsort(rank)
    _, first = np.unique(keys[by_rank], return_index=True)
    survivors = np.sort(by_rank[first])
    survivor_keys = keys[survivors]
    order = np.argsort(survivor_keys)
    sorted_keys = survivor_keys[order]
    dropped = np.zeros(survivors.size, dtype=bool)
    for step_source in (-1, 0, 1):
        for step_target in (-1, 0, 1):
            if step_source == 0 and step_target == 0:
                continue
            wanted = key(pair[survivors], source_cell[survivors] + step_source, target_cell[survivors] + step_target)
            position = np.minimum(np.searchsorted(sorted_keys, wanted), sorted_keys.size - 1)
            other = survivors[order[position]]
            exists = sorted_keys[position] == wanted
            close = (np.abs(transitions["source_frame"][other] - transitions["source_frame"][survivors]) <= source_reach[survivors]) & (
                np.abs(transitions["target_frame"][other] - transitions["target_frame"][survivors]) <= target_reach[survivors])
            dropped |= exists & close & (rank[other] < rank[survivors])
    return survivors[~dropped]


def _transition_geometry(grid: AnalysisGrid, transitions: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Alignment (heading, x, z) and pin (joint, seconds) of transitions, vectorised over all of them.

    The heading aligns the target's root at the blend start with the
    source's at t1; the translation puts the target's pinned contact point,
    at the end of the pinned interval, onto the source's at t1.
    """
    clips = grid.clips
    blend_window = grid.blend_window
    offsets, _, _, runs, _ = grid.native_contacts
    count = transitions["source_clip"].shape[0]
    source_clip, target_clip = transitions["source_clip"], transitions["target_clip"]
    source_frame, target_frame, start_frame = transitions["source_frame"], transitions["target_frame"], transitions["start_frame"]
    foot, point = transitions["foot"], transitions["point"]
    rates = np.array([clip.frames_per_second for clip in clips])
    source_run = runs[offsets[source_clip] + source_frame, foot, point]
    target_run = runs[offsets[target_clip] + start_frame, foot, point]
    pin_duration = np.minimum.reduce([
        np.maximum(source_run - 1, 0) / rates[source_clip],
        np.maximum(target_run - 1, 0) / rates[target_clip],
        np.full(count, blend_window),
    ])
    contact_table = np.array([[list(side) for side in clips[0].contact_joints()]]).reshape(2, -1)
    pin_joint = contact_table[foot, point]
    chain = grid.chain
    root_column = int(chain.column([clips[0].root_joint])[0])
    source_index = chain.offsets[source_clip] + source_frame
    source_translations, source_rotations = chain.translations[source_index], chain.rotations[source_index]
    source_heading = heading_and_tilt(source_rotations[:, root_column])[0]
    source_point = chain.world_positions(source_translations, source_rotations, pin_joint)
    start_times = target_frame / rates[target_clip] - blend_window
    _, start_rotations = chain.sample(target_clip, start_times, slice(root_column, root_column + 1))
    target_heading = heading_and_tilt(start_rotations[:, 0])[0]
    pin_translations, pin_rotations = chain.sample(target_clip, start_times + pin_duration)
    target_point = chain.world_positions(pin_translations, pin_rotations, pin_joint)
    heading = source_heading - target_heading
    x, z = _rotate_xz(heading, target_point[:, 0], target_point[:, 2])
    alignment = np.stack((heading, source_point[:, 0] - x, source_point[:, 2] - z), axis=-1)
    return {"alignment": alignment, "pin_joint": pin_joint, "pin_duration": pin_duration}


def _graph_arrays(clips: Sequence[Clip], transitions: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Nodes and edges as arrays: every clip cut at its transition frames (and its ends), plus the transitions.

    Edges: clip edges first (kind 0), then transitions (kind 1) in the order
    of ``transitions``; ``transition`` indexes the transition of each edge (−1
    for clip edges).
    """
    frame_counts = np.array([clip.frame_count for clip in clips], dtype=np.int64)
    span = int(frame_counts.max()) + 1
    all_clips = np.concatenate((np.arange(len(clips)), np.arange(len(clips)), transitions["source_clip"], transitions["target_clip"]))
    all_frames = np.concatenate((np.zeros(len(clips), np.int64), frame_counts - 1, transitions["source_frame"], transitions["target_frame"]))
    keys = np.unique(all_clips * span + all_frames)
    node_clips, node_frames = keys // span, keys % span
    consecutive = np.flatnonzero(node_clips[1:] == node_clips[:-1])
    rates = np.array([clip.frames_per_second for clip in clips])
    clip_durations = (node_frames[consecutive + 1] - node_frames[consecutive]) / rates[node_clips[consecutive]]
    transition_count = transitions["source_clip"].shape[0]
    return {
        "node_clips": node_clips,
        "node_frames": node_frames,
        "sources": np.concatenate((consecutive, np.searchsorted(keys, transitions["source_clip"] * span + transitions["source_frame"]))),
        "targets": np.concatenate((consecutive + 1, np.searchsorted(keys, transitions["target_clip"] * span + transitions["target_frame"]))),
        "kind": np.concatenate((np.zeros(consecutive.size, np.int64), np.ones(transition_count, np.int64))),
        "duration": np.concatenate((clip_durations, np.full(transition_count, 0.0))),
        "transition": np.concatenate((np.full(consecutive.size, -1, np.int64), np.arange(transition_count))),
    }


def _largest_component(node_count: int, sources: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, int]:
    """Nodes of the largest strongly connected component (ties: the one holding the lowest node), and the component count."""
    component = strongly_connected_components(node_count, sources, targets)
    sizes = np.bincount(component, minlength=1)
    first_node = np.full(sizes.size, node_count)
    np.minimum.at(first_node, component, np.arange(node_count))
    best = int(np.lexsort((first_node, -sizes))[0])
    return component == best, int(sizes.size)


def _edge_arrays(clips: Sequence[Clip], arrays: dict[str, np.ndarray], transitions: dict[str, np.ndarray],
                 keep_edge: np.ndarray, renumber: np.ndarray, blend_window: float) -> dict[str, np.ndarray]:
    """The kept edges as the parallel ``edge_*`` arrays of :class:`MotionGraph`, sorted by (source, kind, target)."""
    kept = np.flatnonzero(keep_edge)
    order = kept[np.lexsort((arrays["targets"][kept], arrays["kind"][kept], renumber[arrays["sources"][kept]]))]
    transition = arrays["transition"][order]
    is_transition = transition >= 0
    index = np.where(is_transition, transition, 0)
    labels = np.array([clip.label for clip in clips], dtype=object)
    clip_labels = labels[arrays["node_clips"][arrays["sources"][order]]]
    if transitions["source_clip"].size:
        source_labels = labels[transitions["source_clip"][index]]
        target_labels = labels[transitions["target_clip"][index]]
    else:
        source_labels = target_labels = np.full(order.size, "", dtype=object)
    mixed = source_labels + ">" + target_labels
    transition_labels = np.where(source_labels == target_labels, source_labels, mixed)

    def pick(key: str, empty):
        """The transitions' ``key`` values on transition edges, ``empty`` on clip edges."""
        where = is_transition if np.ndim(empty) == 0 else is_transition[:, None]
        values = transitions[key][index] if transitions[key].size else np.broadcast_to(empty, (order.size,) + np.shape(empty))
        return np.where(where, values, empty)

    return {
        "edge_sources": renumber[arrays["sources"][order]],
        "edge_targets": renumber[arrays["targets"][order]],
        "edge_kinds": np.where(is_transition, "transition", "clip"),
        "edge_costs": pick("theta", 0.0),
        "edge_durations": np.where(is_transition, float(blend_window), arrays["duration"][order]),
        "edge_blend_windows": np.where(is_transition, float(blend_window), 0.0),
        "edge_labels": np.where(is_transition, transition_labels, clip_labels).astype(str),
        "edge_alignments": pick("alignment", np.zeros(3)),
        "edge_pin_feet": pick("foot", -1),
        "edge_pin_joints": pick("pin_joint", -1),
        "edge_pin_durations": pick("pin_duration", 0.0),
        "edge_strategies": np.where(is_transition, pick("strategy", ""), "").astype(str),
    }


def build_motion_graph(
    clips: Sequence[Clip],
    *,
    strategies: Sequence[str] = ("S0", "SC"),
    threshold: float = DEFAULT_THRESHOLD,
    cycle_threshold: float | None = None,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    analysis_rate: float = 30.0,
    seed: int = 0,
    max_edges: int = 1000,
    max_tries: int = 100000,
    joint_weights=None,
    velocity_weight: float = 1.0,
    minimum_jump: float = 0.5,
    epsilon: float = 0.075,
    merge_window: float = 0.1,
    cycle_window: float = 1.2,
    direction_bins_degrees: Sequence[float] = (-15.0, -5.0, 5.0, 15.0),
    representatives: int | tuple[int, int] = (32, 4),
    slide_weight: float = 1.0,
    prune: bool = True,
    workers: int | None = None,
    block: int = 256,
) -> MotionGraph:
    """Build a motion graph from clips that share one skeleton.

    ``strategies`` (any of :data:`STRATEGIES`, applied together):

    * ``S0`` complete search: every local minimum of Θ over all sample pairs
      below ``threshold`` (blockwise float32 on the analysis grid);
    * ``SR`` random pairs (seeded) until ``max_edges`` transitions or
      ``max_tries`` pairs;
    * ``SC`` cycles: the best transition from the last ``cycle_window`` seconds
      of each clip back to its first, below ``cycle_threshold`` (default θ);
    * ``SD`` direction classes: gait segments between touch-downs, classed by
      pelvis heading change with ``direction_bins_degrees`` into
      :data:`DIRECTION_CLASSES`; best transitions between random
      representatives of every ordered class pair (``representatives`` =
      sources per class pair, targets per source; an int means both).

    ``threshold`` is θ_max for Θ (radians of weighted joint rotation plus
    ``velocity_weight`` × m/s of root velocity difference; the default suits
    CMU locomotion: two walks of one subject match at about 0.2–0.4).
    Every transition is moved by up to ``epsilon`` seconds at both ends onto
    frames where the same single foot is planted (else rejected), preferring
    a still foot (``Θ + slide_weight × foot speed`` in s/m is minimised; see
    :meth:`AnalysisGrid.contact_pairs`), proximal
    duplicates within ``merge_window`` seconds are merged, and with ``prune``
    the graph is cut to its largest strongly connected component
    (:attr:`MotionGraph.pruned` reports the rest). ``analysis_rate`` (Hz) is
    the requested rate of the analysis grid; ``minimum_jump`` seconds bars
    no-op jumps within a clip; ``workers`` threads (default: up to 2, the
    CPU count) share the complete search in ``block``-sample blocks. The
    result does not depend on ``workers`` and is deterministic for a given
    ``seed``.
    """
    started = time.perf_counter()
    strategies = tuple(dict.fromkeys(str(name).upper() for name in strategies))
    unknown = [name for name in strategies if name not in STRATEGIES]
    if unknown or not strategies:
        raise UsageError(f"unknown strategies {unknown!r}; choose from {STRATEGIES!r}")
    for name, value in (("threshold", threshold), ("epsilon", epsilon), ("merge_window", merge_window),
                        ("minimum_jump", minimum_jump), ("slide_weight", slide_weight), ("cycle_window", cycle_window)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
            raise UsageError(f"{name} must be a non-negative number, got {value!r}")
    if threshold <= 0.0:
        raise UsageError(f"threshold must be positive, got {threshold!r}")
    if isinstance(representatives, (int, np.integer)):
        representatives = (int(representatives), int(representatives))
    representatives = tuple(int(value) for value in representatives)
    if int(max_edges) < 0 or int(max_tries) < 0 or len(representatives) != 2 or min(representatives) < 1:
        raise UsageError(f"max_edges, max_tries must be >= 0 and representatives >= 1, got {max_edges!r}, {max_tries!r}, {representatives!r}")
    if workers is not None and int(workers) < 1 or int(block) < 16:
        raise UsageError(f"workers must be >= 1 and block >= 16, got {workers!r} and {block!r}")
    clips = tuple(clips)
    if workers is None:
        workers = min(2, os.cpu_count() or 1)
    grid = _analysis_grid(clips, blend_window=float(blend_window), analysis_rate=float(analysis_rate), joint_weights=joint_weights,
                          velocity_weight=float(velocity_weight), minimum_jump=float(minimum_jump))
    cycle_limit = float(threshold if cycle_threshold is None else cycle_threshold)
    epsilon_samples = int(round(epsilon * grid.rate))
    rng = np.random.default_rng(seed)
    found: list[tuple[str, np.ndarray, np.ndarray, np.ndarray]] = []
    timings: dict[str, float] = {"grid": time.perf_counter() - started}
    for name in strategies:
        began = time.perf_counter()
        if name == "S0":
            rows, columns, theta = _complete_search(grid, threshold, epsilon=epsilon_samples, slide_weight=slide_weight,
                                                    block=block, workers=workers)
        elif name == "SR":
            rows, columns, theta = _random_search(grid, threshold, rng, max_edges=int(max_edges), max_tries=int(max_tries),
                                                  epsilon=epsilon_samples, slide_weight=slide_weight)
        elif name == "SC":
            rows, columns, theta = _cycle_search(grid, cycle_limit, window=cycle_window, slide_weight=slide_weight)
        else:
            rows, columns, theta = _direction_search(grid, threshold, rng, bins_degrees=direction_bins_degrees,
                                                     representatives=representatives, epsilon=max(epsilon_samples, 1) * 2,
                                                     slide_weight=slide_weight)
        found.append((name, rows, columns, theta))
        timings[name] = time.perf_counter() - began
        logger.debug("strategy %s: %d transitions in %.3f s", name, rows.size, timings[name])
    rows = np.concatenate([item[1] for item in found])
    columns = np.concatenate([item[2] for item in found])
    if rows.size == 0:
        suggestion = _suggested_threshold(grid, np.random.default_rng(seed))
        raise BadDataError(
            f"no transitions under θ = {threshold!r} with strategies {list(strategies)!r}; "
            f"try a threshold near {suggestion:.3g} (the 5th percentile of Θ over these clips)"
        )
    theta = np.concatenate([item[3] for item in found])
    strategy_of = np.concatenate([np.full(item[1].size, item[0]) for item in found])
    strategy_order = np.concatenate([np.full(item[1].size, order) for order, item in enumerate(found)])
    source_clip, source_frame, target_clip, target_frame, start_frame = grid.native_transition_frames(rows, columns)
    _, foot, point, _ = grid.contact_pairs(rows, columns)
    transitions = {
        "source_clip": source_clip, "source_frame": source_frame, "target_clip": target_clip,
        "target_frame": target_frame, "start_frame": start_frame, "theta": theta, "foot": foot, "point": point,
        "strategy": strategy_of, "order": strategy_order,
    }
    kept = _merge_duplicates(transitions, clips, merge_window)
    transitions = {key: value[kept] for key, value in transitions.items()}
    arrays = _graph_arrays(clips, transitions)
    timings["merge"] = time.perf_counter() - started - sum(timings.values())
    node_count = arrays["node_clips"].shape[0]
    keep_node = np.ones(node_count, dtype=bool)
    report = None
    if prune:
        keep_node, components = _largest_component(node_count, arrays["sources"], arrays["targets"])
        keep_edge = keep_node[arrays["sources"]] & keep_node[arrays["targets"]]
        removed_clip = ~keep_edge & (arrays["kind"] == 0)
        remaining = set(arrays["node_clips"][keep_node].tolist())
        report = PruneReport(
            components=components,
            kept_nodes=int(keep_node.sum()),
            removed_nodes=int(node_count - keep_node.sum()),
            removed_edges=int((~keep_edge).sum()),
            removed_transitions=int((~keep_edge & (arrays["kind"] == 1)).sum()),
            removed_clip_seconds=float(arrays["duration"][removed_clip].sum()),
            clips_without_nodes=tuple(clip.name for index, clip in enumerate(clips) if index not in remaining),
        )
        logger.info(
            "pruned to the largest of %d strongly connected components: removed %d nodes, %d edges (%d transitions, %.2f s of clips)",
            report.components, report.removed_nodes, report.removed_edges, report.removed_transitions, report.removed_clip_seconds,
        )
    else:
        keep_edge = np.ones(arrays["sources"].shape[0], dtype=bool)
    if prune and not np.any(keep_edge & (arrays["kind"] == 1)):
        suggestion = _suggested_threshold(grid, np.random.default_rng(seed))
        raise BadDataError(
            f"the {rows.size} transitions under θ = {threshold!r} form no cycle, so pruning would leave a graph "
            f"without transitions; try a threshold near {suggestion:.3g} (the 5th percentile of Θ) or add SC"
        )
    timings["prune"] = time.perf_counter() - started - sum(timings.values())
    renumber = np.cumsum(keep_node) - 1
    # Alignments and pins only for the transitions that survived pruning.
    used = arrays["transition"][keep_edge & (arrays["kind"] == 1)]
    transitions["alignment"] = np.zeros((kept.size, 3))
    transitions["pin_joint"] = np.full(kept.size, -1, dtype=np.int64)
    transitions["pin_duration"] = np.zeros(kept.size)
    # In chunks: the forward kinematics of every transition at once would
    # hold gigabytes for a long library of similar clips.
    for start in range(0, used.size, 32768):
        chunk = used[start:start + 32768]
        geometry = _transition_geometry(grid, {key: value[chunk] for key, value in transitions.items()})
        for key, value in geometry.items():
            transitions[key][chunk] = value
    timings["geometry"] = time.perf_counter() - started - sum(timings.values())
    edge_arrays = _edge_arrays(clips, arrays, transitions, keep_edge, renumber, grid.blend_window)
    node_clips, node_frames = arrays["node_clips"][keep_node], arrays["node_frames"][keep_node]
    parameters = {
        "threshold": float(threshold),
        "cycle_threshold": cycle_limit,
        "blend_window": float(blend_window),
        "analysis_rate": grid.rate,
        "requested_analysis_rate": float(analysis_rate),
        "seed": int(seed),
        "max_edges": int(max_edges),
        "max_tries": int(max_tries),
        "velocity_weight": float(velocity_weight),
        "joint_weights": tuple(float(value) for value in _resolve_weights(clips[0], joint_weights)),
        "minimum_jump": float(minimum_jump),
        "epsilon": float(epsilon),
        "merge_window": float(merge_window),
        "cycle_window": float(cycle_window),
        "direction_bins_degrees": tuple(float(value) for value in direction_bins_degrees),
        "representatives": representatives,
        "slide_weight": float(slide_weight),
        "candidates": {item[0]: int(item[1].size) for item in found},
        "merged": int(rows.size - kept.size),
    }
    timings["total"] = time.perf_counter() - started
    logger.debug("motion graph built in %.3f s: %s", timings["total"], timings)
    return MotionGraph(
        clips=clips,
        node_clips=node_clips,
        node_frames=node_frames,
        **edge_arrays,
        strategies=strategies,
        parameters=parameters,
        pruned=report,
    )


# ---------------------------------------------------------------------------
# Transitions as motion


@dataclass(frozen=True, eq=False)
class TransitionMotion:
    """The frames of one blended transition, in the source clip's space.

    ``local_translations`` (F, J, 3) metres and ``local_rotations`` (F, J, 4,
    x y z w) at ``frames_per_second``, frame ``k`` at ``k / rate`` seconds
    into the blend (the first frame equals the source clip at t1; with
    ``include_end`` the last equals the aligned target at t2).
    ``alignment`` (heading rad, x m, z m) moves the target clip into the
    source's space; ``root_correction`` (F, 2) is the horizontal root shift
    Δφ (x, z metres) that keeps the pinned contact point in place.
    """

    local_translations: np.ndarray
    local_rotations: np.ndarray
    frames_per_second: float
    alignment: np.ndarray
    root_correction: np.ndarray


def blend_transition(
    clip_a: Clip,
    frame_a: int,
    clip_b: Clip,
    frame_b: int,
    *,
    blend_window: float = DEFAULT_BLEND_WINDOW,
    alignment: Sequence[float] = (0.0, 0.0, 0.0),
    pin_joint: int = -1,
    pin_duration: float = 0.0,
    frames_per_second: float | None = None,
    include_end: bool = False,
) -> TransitionMotion:
    """Blend ``clip_a`` from frame ``frame_a`` into ``clip_b`` arriving at ``frame_b``, over ``blend_window`` s.

    Source times ``t1 + s`` and target times ``t2 − Δt + s`` for ``s`` in
    [0, Δt); both clips hold their end poses where the window runs past them.
    The target's root is first moved by ``alignment``; the root position is
    interpolated linearly and every joint rotation by slerp with ``α(s) =
    smoothstep(s/Δt)``. With ``pin_joint`` ≥ 0 the root is shifted
    horizontally so that joint stays at its position at ``s = 0`` for the
    first ``pin_duration`` seconds; the shift then fades out (smoothstep) by
    the end of the window. The output rate defaults to ``clip_a``'s.
    """
    rate = clip_a.frames_per_second if frames_per_second is None else float(frames_per_second)
    if not (rate > 0.0 and math.isfinite(rate)):
        raise UsageError(f"frames_per_second must be positive, got {frames_per_second!r}")
    window = float(blend_window)
    if not (window > 0.0 and math.isfinite(window)):
        raise UsageError(f"blend_window must be a positive number of seconds, got {blend_window!r}")
    count = max(1, int(round(window * rate)))
    offsets = np.minimum(np.arange(count + (1 if include_end else 0)) / rate, window)
    alignment = np.asarray(alignment, dtype=np.float64).reshape(3)
    translations, rotations, correction = _blend_at(clip_a, frame_a, clip_b, frame_b, offsets, window, alignment,
                                                    int(pin_joint), float(pin_duration))
    return TransitionMotion(
        local_translations=translations,
        local_rotations=rotations,
        frames_per_second=rate,
        alignment=alignment,
        root_correction=correction,
    )


def _blend_at(clip_a: Clip, frame_a: int, clip_b: Clip, frame_b: int, offsets: np.ndarray, window: float,
              alignment: np.ndarray, pin_joint: int, pin_duration: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Blended local (translations, rotations) and the root shift (x, z) at ``offsets`` seconds into the blend."""
    offsets = np.asarray(offsets, dtype=np.float64)
    pin_end = float(np.clip(pin_duration, 0.0, window))
    # Two extra samples: the anchor (s = 0) and the pin's end, where the fade starts from the exact shift.
    sample_offsets = np.concatenate((offsets, [0.0, pin_end]))
    translations_a, rotations_a = sample_clip(clip_a, frame_a / clip_a.frames_per_second + sample_offsets)
    translations_b, rotations_b = sample_clip(clip_b, frame_b / clip_b.frames_per_second - window + sample_offsets)
    root = clip_a.root_joint
    translations_b[:, root], rotations_b[:, root] = _apply_rigid_to_root(alignment, translations_b[:, root], rotations_b[:, root])
    weight = smoothstep(sample_offsets / window)
    translations = translations_a * (1.0 - weight)[:, None, None] + translations_b * weight[:, None, None]
    rotations = quat.slerp(rotations_a, rotations_b, weight[:, None])
    correction = np.zeros((sample_offsets.size, 2))
    if pin_joint >= 0:
        pinned = _joint_world_positions(clip_a.parents, [pin_joint], translations, rotations)[:, 0]
        held = pinned[-2, [0, 2]] - pinned[:, [0, 2]]
        fade = 1.0 - smoothstep((sample_offsets - pin_end) / max(window - pin_end, 1e-9))
        correction = np.where((sample_offsets <= pin_end)[:, None], held, held[-1][None, :] * fade[:, None])
        translations[:, root, 0] += correction[:, 0]
        translations[:, root, 2] += correction[:, 1]
    return translations[:-2], rotations[:-2], correction[:-2]


def transition_motion(graph: MotionGraph, edge_index: int, *, frames_per_second: float | None = None,
                      include_end: bool = False) -> TransitionMotion:
    """The blended frames of transition edge ``edge_index`` of ``graph`` (see :func:`blend_transition`)."""
    if not 0 <= edge_index < graph.edge_count:
        raise UsageError(f"edge {edge_index!r} is not an edge of the graph (0…{graph.edge_count - 1})")
    edge = graph.edges[edge_index]
    if edge.kind != "transition":
        raise UsageError(f"edge {edge_index!r} is a {edge.kind!r} edge, not a transition")
    source_clip = int(graph.node_clips[edge.source])
    target_clip = int(graph.node_clips[edge.target])
    return blend_transition(
        graph.clips[source_clip], int(graph.node_frames[edge.source]),
        graph.clips[target_clip], int(graph.node_frames[edge.target]),
        blend_window=edge.blend_window, alignment=edge.alignment, pin_joint=edge.pin_joint,
        pin_duration=edge.pin_duration,
        frames_per_second=graph.frames_per_second if frames_per_second is None else frames_per_second,
        include_end=include_end,
    )
