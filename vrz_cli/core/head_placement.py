"""Where a generated head sits on a skeleton: the head joint and bone, the head's frame, and the mannequin's crown bone.

Two users: the mannequin (:mod:`vrz_cli.core.mannequin_bones`) makes its top end
bone round and heavy (:func:`crown_bone`), and the speaking face of
:mod:`vrz_cli.speech.face` places the parts of :mod:`vrz_cli.core.head` with
a :class:`HeadFrame`, which scales head coordinates (lateral, up, forward;
see :mod:`vrz_cli.core.head`) by its semi-axes and places them in skel space
(``skel = centre + (head · semi_axes) @ basis``). Positions are skel space in
stage units; ``up_axis`` is the stage's, "Y" or "Z".

**Size and place** (:func:`head_frame`). The head bone runs from the head
joint to its tip (an end-effector site such as H-Anim ``skull_tip``, else a
child joint pointing up). Its length ``L`` gives anatomical semi-axes
``(0.52, 0.78, 0.66) · L`` (half width, half height, half depth: 7.6 × 11.4 ×
9.6 cm for H-Anim's 14.6 cm ``skullbase`` → ``skull_tip``), the crown at the
tip. Geometry already on the head joint (the mannequin's head) can be passed
as ``enclose_points``: along each axis the head then spans both its
anatomical extent and that geometry's, and grows uniformly until it contains
every point with a 4 % margin, so the face is never hidden inside another
mesh.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vrz_cli.errors import BadDataError, UsageError

# The figure's front for each up axis (as the mannequin): +Z for Y up, -Y for Z up.
_FORWARD = {"Y": np.array([0.0, 0.0, 1.0]), "Z": np.array([0.0, -1.0, 0.0])}
_UP = {"Y": np.array([0.0, 1.0, 0.0]), "Z": np.array([0.0, 0.0, 1.0])}
# Half width, half height, half depth over the head bone's length, from an
# adult head (15 × 23 × 19 cm) on H-Anim's skullbase -> skull_tip (14.6 cm).
_ANATOMICAL_SEMI_AXES = np.array([0.52, 0.78, 0.66])
# The head's centre sits this fraction of the bone length in front of the bone.
_CENTRE_FORWARD = 0.1
# Head bone length over skeleton height, when the head joint has no tip.
_HEAD_OVER_HEIGHT = 0.084
ENCLOSE_MARGIN = 1.04


@dataclass(frozen=True, eq=False)
class HeadFrame:
    """Where the head is: ``centre`` (3,) and unit axes ``lateral`` (towards the
    character's left), ``up`` and ``forward`` in skel space, and ``semi_axes``
    (3,) along them in stage units. ``(lateral, up, forward)`` is right-handed."""

    centre: np.ndarray
    lateral: np.ndarray
    up: np.ndarray
    forward: np.ndarray
    semi_axes: np.ndarray

    @property
    def basis(self) -> np.ndarray:
        """(3, 3) rows lateral, up, forward: ``skel = centre + head_coordinates @ basis``."""
        return np.stack((self.lateral, self.up, self.forward))


def _axis(up_axis: str, table) -> np.ndarray:
    if up_axis not in table:
        raise UsageError(f"up axis must be Y or Z, got {up_axis!r}")
    return table[up_axis]


def find_head_joint(parents: np.ndarray, joint_positions: np.ndarray, hanim_joint_names=(), up_axis: str = "Y") -> int:
    """The joint carrying the head: the one named ``skullbase`` in ``hanim_joint_names``,
    else the end joint (no children) highest along the up axis."""
    parents = np.asarray(parents, dtype=np.int64)
    if len(parents) == 0:
        raise BadDataError("the skeleton has no joints to put a head on")
    names = list(hanim_joint_names or ())
    if "skullbase" in names and names.index("skullbase") < len(parents):
        return names.index("skullbase")
    has_child = np.zeros(len(parents), dtype=bool)
    has_child[parents[parents >= 0]] = True
    leaves = np.flatnonzero(~has_child)
    heights = np.asarray(joint_positions, dtype=np.float64)[leaves] @ _axis(up_axis, _UP)
    return int(leaves[int(np.argmax(heights))])


def head_bone(head_joint: int, parents: np.ndarray, joint_positions: np.ndarray, tips=(),
              up_axis: str = "Y") -> tuple[np.ndarray, np.ndarray]:
    """``(base, tip)`` of the head bone in skel space.

    ``tips`` are ``(joint index, skel-space position, site name)`` of end
    effectors; the farthest one on the head joint is the tip (names ending in
    ``_tip`` first). Without one, the farthest child joint within 45° of the
    stage's up direction; without that, a bone along the neck direction (or
    up) of :data:`_HEAD_OVER_HEIGHT` times the skeleton's height.
    """
    positions = np.asarray(joint_positions, dtype=np.float64)
    parents = np.asarray(parents, dtype=np.int64)
    base = positions[head_joint]
    up = _axis(up_axis, _UP)
    candidates = [(name.endswith("_tip"), float(np.linalg.norm(np.asarray(position) - base)), np.asarray(position))
                  for joint, position, name in tips if joint == head_joint]
    candidates = [entry for entry in candidates if entry[1] > 0.0]
    if candidates:
        best = max(candidates, key=lambda entry: (entry[0], entry[1]))
        return base, np.asarray(best[2], dtype=np.float64)
    children = np.flatnonzero(parents == head_joint)
    if len(children):
        offsets = positions[children] - base
        lengths = np.linalg.norm(offsets, axis=1)
        upward = ((offsets @ up) > np.cos(np.pi / 4) * lengths) & (lengths > 0)
        if np.any(upward):
            return base, positions[children[upward][np.argmax(lengths[upward])]]
    direction = up
    parent = parents[head_joint]
    if parent >= 0:
        neck = base - positions[parent]
        if np.linalg.norm(neck) > 0:
            direction = neck / np.linalg.norm(neck)
    height = float(np.ptp(positions @ up)) if len(positions) > 1 else 0.0
    length = _HEAD_OVER_HEIGHT * height if height > 0 else 0.2
    return base, base + direction * length


def head_frame(base, tip, *, up_axis: str = "Y", enclose_points=None, margin: float = ENCLOSE_MARGIN) -> HeadFrame:
    """The head's centre, axes and semi-axes from its bone (see the module docstring).

    ``base``/``tip`` are skel-space points; ``enclose_points`` (P, 3) optional
    skel-space points the head must contain (with ``margin``, a scale > 1).
    """
    base = np.asarray(base, dtype=np.float64)
    bone = np.asarray(tip, dtype=np.float64) - base
    length = float(np.linalg.norm(bone))
    if not np.isfinite(length) or length <= 0.0:
        raise BadDataError(f"the head bone has no length ({length!r})")
    up = bone / length
    forward = None
    for hint in (_axis(up_axis, _FORWARD), -_axis(up_axis, _UP), np.array([1.0, 0.0, 0.0])):
        candidate = hint - (hint @ up) * up
        if np.linalg.norm(candidate) > 1e-6:
            forward = candidate / np.linalg.norm(candidate)
            break
    lateral = np.cross(up, forward)
    basis = np.stack((lateral, up, forward))
    semi_axes = _ANATOMICAL_SEMI_AXES * length
    centre = base + up * (length - semi_axes[1]) + forward * (_CENTRE_FORWARD * length)
    if enclose_points is not None and len(enclose_points):
        local = (np.asarray(enclose_points, dtype=np.float64).reshape(-1, 3) - centre) @ basis.T
        # Along each axis the head spans both its anatomical extent and the geometry's.
        low = np.minimum(local.min(axis=0), -semi_axes)
        high = np.maximum(local.max(axis=0), semi_axes)
        centre = centre + (0.5 * (low + high)) @ basis
        semi_axes = 0.5 * (high - low)
        local = (np.asarray(enclose_points, dtype=np.float64).reshape(-1, 3) - centre) @ basis.T
        reach = float(np.max(np.linalg.norm(local / semi_axes, axis=1)))
        semi_axes = semi_axes * max(1.0, reach * margin)
    return HeadFrame(centre, lateral, up, forward, semi_axes)


# --------------------------------------------------------------------------- the mannequin's head

# The mannequin's head bone: its radius relative to its length, and how many
# times its length it counts in the downstream length of the bones carrying
# it (a head is heavy, so the neck is not a thread).
CROWN_RADIUS = 0.8
CROWN_LOAD = 4.0


def crown_bone(ends: np.ndarray, distal_joints: np.ndarray, directions: np.ndarray, up: np.ndarray) -> int:
    """The mannequin's head: the end bone reaching highest, if it points up (cos > 0.5); else -1.

    ``ends`` (B, 3) are the bones' far ends in skel space, ``distal_joints``
    (B,) the joint at each far end (-1 for tips and stubs), ``directions``
    (B, 3) unit bone directions, ``up`` the skeleton's vertical.
    """
    if len(ends) == 0:
        return -1
    top = int(np.argmax(ends @ up))
    if distal_joints[top] < 0 and float(directions[top] @ up) > 0.5:
        return top
    return -1
