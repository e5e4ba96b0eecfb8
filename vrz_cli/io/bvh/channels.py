"""BVH channels ↔ joint-local transforms: the reading of position and rotation channels.

A joint's rotation channels, in file order, compose its rotation left to
right: ``Zrotation Xrotation Yrotation`` is ``R = Rz · Rx · Ry`` (intrinsic
rotations, column vectors; degrees in the file, radians here). Quaternions
are x, y, z, w. Position channels replace the OFFSET on the axes they name
(or add to it, on request). :func:`local_transforms` reads motion this way;
the writer uses the same column layout and the inverse Euler decomposition.
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import UsageError
from vrz_cli.io.bvh.file import BvhFile

_AXES = "XYZ"


def channel_layout(channels: Sequence[Sequence[str]]):
    """Column bookkeeping shared by the reader and the writer.

    Returns ``(position_joints, position_axes, position_columns, rotation_groups)``
    where ``rotation_groups`` maps a rotation order (``"ZXY"``, ``"Z"`` …) to
    ``(joints, columns)``: the joints with that order and their (G, len(order))
    motion columns.
    """
    position_joints: list[int] = []
    position_axes: list[int] = []
    position_columns: list[int] = []
    rotation_groups: dict[str, tuple[list[int], list[list[int]]]] = {}
    column = 0
    for joint, names in enumerate(channels):
        order = ""
        rotation_columns: list[int] = []
        for name in names:
            axis = _AXES.index(name[0])
            if name.endswith("position"):
                position_joints.append(joint)
                position_axes.append(axis)
                position_columns.append(column)
            else:
                order += name[0]
                rotation_columns.append(column)
            column += 1
        if order:
            joints, columns = rotation_groups.setdefault(order, ([], []))
            joints.append(joint)
            columns.append(rotation_columns)
    return (
        np.array(position_joints, dtype=np.int64),
        np.array(position_axes, dtype=np.int64),
        np.array(position_columns, dtype=np.int64),
        {order: (np.array(joints, dtype=np.int64), np.array(columns, dtype=np.int64)) for order, (joints, columns) in rotation_groups.items()},
    )


def local_transforms(
    bvh: BvhFile, *, position_channels: str = "replace", scale: float = 1.0
) -> tuple[np.ndarray, np.ndarray]:
    """Joint-local translations and rotations for every frame.

    Returns ``(local_translations, local_rotations)``: (F, J, 3) in file units
    × ``scale``, and (F, J, 4) unit quaternions x, y, z, w, relative to the
    parent joint (skel space for roots), frame ``f`` at ``f * frame_time``
    seconds.

    ``position_channels="replace"`` (default) lets a joint's position channels
    replace its OFFSET on the axes they name; other axes, and joints without
    position channels, use the OFFSET. ``"add"`` adds them to the OFFSET
    instead. Rotation channels compose in file order, ``R = R_a · R_b · R_c``
    for channels a, b, c (intrinsic, column vectors; degrees in the file).
    Quaternions are normalised and hemisphere-continuous over time.
    """
    if position_channels not in ("replace", "add"):
        raise UsageError(f"position_channels must be 'replace' or 'add', got {position_channels!r}")
    try:
        scale = float(scale)
    except (TypeError, ValueError):
        raise UsageError(f"scale must be a number, got {scale!r}") from None
    if not math.isfinite(scale):
        raise UsageError(f"scale must be finite, got {scale!r}")
    motion = bvh.motion
    frame_count, joint_count = motion.shape[0], bvh.joint_count
    position_joints, position_axes, position_columns, rotation_groups = channel_layout(bvh.channels)

    local_translations = np.empty((frame_count, joint_count, 3))
    local_translations[...] = bvh.offsets
    if position_joints.size:
        values = motion[:, position_columns]
        if position_channels == "replace":
            local_translations[:, position_joints, position_axes] = values
        else:
            local_translations[:, position_joints, position_axes] += values
    if scale != 1.0:
        local_translations *= scale

    local_rotations = quat.identity((frame_count, joint_count))
    for order, (joints, columns) in rotation_groups.items():
        # One from_euler call per distinct order, all frames and joints at once.
        angles = np.deg2rad(motion[:, columns])
        local_rotations[:, joints] = quat.from_euler(angles, order)
    # Products of unit quaternions drift from unit length only by rounding;
    # an in-place rescale is cheaper than quat.normalize's zero guard.
    local_rotations /= np.sqrt(np.einsum("...i,...i->...", local_rotations, local_rotations))[..., None]
    local_rotations = quat.make_continuous(local_rotations, axis=0)
    return local_translations, local_rotations


def _partial_euler(rotations: np.ndarray, order: str) -> np.ndarray:
    """Angles (radians) for a 1- or 2-axis order such that ``from_euler(angles, order)`` is ±q.

    Exact when the rotation has that form, a close fit otherwise. For
    ``R_i(a) R_j(b)`` the quaternion is ``cos(b/2)·(cos(a/2), sin(a/2) e_i) +
    sin(b/2)·(cos(a/2) e_j, ±sin(a/2) e_k)``, so ``a`` comes from whichever of
    the two pairs is larger, then ``b`` from ``R_i(a)⁻¹ R``.
    """
    first = _AXES.index(order[0])
    w = rotations[..., 3]
    if len(order) == 1:
        return quat.wrap_angle(2.0 * np.arctan2(rotations[..., first], w))[..., None]
    second = _AXES.index(order[1])
    third = 3 - first - second
    sign = 1.0 if (second - first) % 3 == 1 else -1.0
    cos_pair = np.hypot(w, rotations[..., first])
    sin_pair = np.hypot(rotations[..., second], rotations[..., third])
    half_first = np.where(
        cos_pair >= sin_pair,
        np.arctan2(rotations[..., first], w),
        np.arctan2(sign * rotations[..., third], rotations[..., second]),
    )
    first_angle = 2.0 * half_first
    axis = np.zeros(3)
    axis[first] = 1.0
    remainder = quat.multiply(quat.conjugate(quat.from_axis_angle(axis, first_angle)), rotations)
    second_angle = 2.0 * np.arctan2(remainder[..., second], remainder[..., 3])
    return quat.wrap_angle(np.stack((first_angle, second_angle), axis=-1))


def euler_for_order(rotations: np.ndarray, order: str) -> np.ndarray:
    """Angles (radians) for ``order`` such that ``from_euler(angles, order)`` is ±``rotations``."""
    if len(order) != 3:
        return _partial_euler(rotations, order)
    return quat.to_euler(rotations, order)
