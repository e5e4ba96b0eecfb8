"""BVH writing: :func:`format_bvh` (text) and :func:`write_bvh` (atomic file), the inverse of reading.

Output is deterministic: joints depth first, LF line endings, tab
indentation, a fixed number of decimals, no negative zeros, a final newline.
"""

from __future__ import annotations

import logging
import os
from typing import Sequence

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import UsageError
from vrz_cli.io.atomic import write_text
from vrz_cli.io.bvh.channels import channel_layout, euler_for_order
from vrz_cli.io.bvh.file import CHANNEL_BY_LOWER, MAX_CHANNELS_PER_JOINT, BvhEndSite, frame_seconds

logger = logging.getLogger(__name__)


def _normalise_channels(channels: Sequence[Sequence[str]], joint_count: int) -> tuple[tuple[str, ...], ...]:
    if len(channels) != joint_count:
        raise UsageError(f"channels has {len(channels)} entries for {joint_count} joints")
    result = []
    for joint, names in enumerate(channels):
        if isinstance(names, str):
            raise UsageError(f"channels[{joint}] must be a sequence of channel names, got {names!r}")
        normalised = []
        for name in names:
            channel = CHANNEL_BY_LOWER.get(str(name).lower())
            if channel is None:
                raise UsageError(f"unknown channel {name!r} for joint {joint}")
            if channel in normalised:
                raise UsageError(f"channel {channel!r} listed twice for joint {joint}")
            normalised.append(channel)
        if len(normalised) > MAX_CHANNELS_PER_JOINT:
            raise UsageError(f"joint {joint} has {len(normalised)} channels, at most {MAX_CHANNELS_PER_JOINT}")
        result.append(tuple(normalised))
    return tuple(result)


def _check_name(name: object) -> str:
    if not isinstance(name, str) or not name.strip():
        raise UsageError(f"joint names must be non-empty strings, got {name!r}")
    if name != name.strip() or "\n" in name or "\r" in name or name.endswith("{"):
        raise UsageError(f"joint name {name!r} cannot be written to BVH unchanged")
    return name


def _depth_first_order(parents: np.ndarray) -> list[int]:
    """Pre-order walk of the forest (children in index order), without recursion."""
    children: list[list[int]] = [[] for _ in range(len(parents))]
    roots = []
    for joint, parent in enumerate(parents.tolist()):
        (roots if parent < 0 else children[parent]).append(joint)
    order: list[int] = []
    stack = list(reversed(roots))
    while stack:
        joint = stack.pop()
        order.append(joint)
        stack.extend(reversed(children[joint]))
    return order


def format_bvh(
    joint_names: Sequence[str],
    parents: np.ndarray,
    offsets: np.ndarray,
    channels: Sequence[Sequence[str]],
    end_sites: Sequence[BvhEndSite],
    local_translations: np.ndarray,
    local_rotations: np.ndarray,
    frame_time: float,
    *,
    precision: int = 6,
) -> str:
    """BVH text for joint-local motion, the inverse of :func:`local_transforms`.

    ``local_translations`` (F, J, 3, file units) and ``local_rotations``
    (F, J, 4, x y z w) are joint-local. Each joint gets the channels named in
    ``channels`` (file order), ``offsets`` (J, 3) are written as OFFSETs and
    ``end_sites`` (:class:`BvhEndSite` or ``(parent, offset)`` pairs) as End
    Sites. Position channels carry the translation values (the "replace"
    reading); rotation channels the Euler angles of the joint's order in
    degrees, unwrapped over frames so they never jump by 360°. Rotations that a
    joint's channels cannot express (no or too few rotation channels) are
    dropped with a warning. ``frame_time`` is seconds per frame.

    Joints are written depth first (children in index order), which is the
    given order for anything that came from :func:`parse_bvh`. Output is
    deterministic: LF line endings, tab indentation, ``precision`` decimals,
    no negative zeros, a final newline.
    """
    names = tuple(_check_name(name) for name in joint_names)
    joint_count = len(names)
    parents = np.asarray(parents, dtype=np.int64)
    if parents.shape != (joint_count,) or np.any(parents >= np.arange(joint_count)) or np.any(parents < -1):
        raise UsageError(f"parents must be (J,) with -1 for roots and parents first, got {parents.tolist()!r}")
    offsets = np.asarray(offsets, dtype=np.float64)
    if offsets.shape != (joint_count, 3) or not np.isfinite(offsets).all():
        raise UsageError(f"offsets must be finite with shape ({joint_count}, 3), got shape {offsets.shape!r}")
    channels = _normalise_channels(channels, joint_count)
    local_translations = np.asarray(local_translations, dtype=np.float64)
    local_rotations = np.asarray(local_rotations, dtype=np.float64)
    if local_translations.ndim != 3 or local_translations.shape[1:] != (joint_count, 3):
        raise UsageError(f"local_translations must be (F, {joint_count}, 3), got {local_translations.shape!r}")
    frame_count = local_translations.shape[0]
    if local_rotations.shape != (frame_count, joint_count, 4):
        raise UsageError(f"local_rotations must be ({frame_count}, {joint_count}, 4), got {local_rotations.shape!r}")
    if not (np.isfinite(local_translations).all() and np.isfinite(local_rotations).all()):
        raise UsageError("local_translations and local_rotations must be finite")
    if not isinstance(precision, (int, np.integer)) or not 0 <= precision <= 17:
        raise UsageError(f"precision must be an integer from 0 to 17, got {precision!r}")
    seconds = frame_seconds(frame_time)
    sites: list[tuple[int, np.ndarray]] = []
    for site in end_sites:
        parent, offset = (site.parent, site.offset) if isinstance(site, BvhEndSite) else site
        offset = np.asarray(offset, dtype=np.float64)
        if not (0 <= int(parent) < joint_count) or offset.shape != (3,) or not np.isfinite(offset).all():
            raise UsageError(f"end site needs a joint index and a finite 3-vector offset, got {site!r}")
        sites.append((int(parent), offset))

    order = _depth_first_order(parents)
    written_channels = tuple(channels[joint] for joint in order)
    rotations = quat.normalize(local_rotations[:, order])
    translations = local_translations[:, order]
    motion = np.zeros((frame_count, sum(len(names) for names in written_channels)))
    position_joints, position_axes, position_columns, rotation_groups = channel_layout(written_channels)
    if position_joints.size:
        motion[:, position_columns] = translations[:, position_joints, position_axes]
    expressed = np.zeros(joint_count, dtype=bool)
    for rotation_order, (joints, columns) in rotation_groups.items():
        angles = np.unwrap(euler_for_order(rotations[:, joints], rotation_order), axis=0)
        motion[:, columns] = np.rad2deg(angles)
        if len(rotation_order) == 3:
            expressed[joints] = True
        elif frame_count:
            rebuilt = quat.from_euler(angles, rotation_order)
            error = quat.angle_between(rebuilt, rotations[:, joints]).max(axis=0)
            expressed[joints] = error <= 1e-6
    if frame_count:
        dropped = ~expressed & (quat.angle_between(rotations, quat.IDENTITY).max(axis=0) > 1e-6)
        for position in np.flatnonzero(dropped):
            logger.warning(
                "joint %r: its rotation channels %r cannot express its rotation; written as the closest they can",
                names[order[position]], written_channels[position],
            )

    number = f"%.{int(precision)}f"

    def numbers(values: np.ndarray) -> str:
        cleaned = np.round(np.asarray(values, dtype=np.float64), int(precision)) + 0.0
        return " ".join(number % value for value in cleaned.tolist())

    sites_by_joint: list[list[np.ndarray]] = [[] for _ in range(joint_count)]
    for parent, offset in sites:
        sites_by_joint[parent].append(offset)
    parent_list = parents.tolist()
    depth = [0] * joint_count
    for joint in range(joint_count):
        if parent_list[joint] >= 0:
            depth[joint] = depth[parent_list[joint]] + 1

    lines = ["HIERARCHY"]
    # Closing a joint's block waits until the walk leaves its subtree: a
    # stack of open joints, popped when the next joint is not a descendant.
    open_joints: list[int] = []

    def close_until(level: int) -> None:
        while len(open_joints) > level:
            joint = open_joints.pop()
            indent = "\t" * (depth[joint] + 1)
            for offset in sites_by_joint[joint]:
                lines.append(f"{indent}End Site")
                lines.append(f"{indent}{{")
                lines.append(f"{indent}\tOFFSET {numbers(offset)}")
                lines.append(f"{indent}}}")
            lines.append("\t" * depth[joint] + "}")

    for position, joint in enumerate(order):
        close_until(depth[joint])
        indent = "\t" * depth[joint]
        lines.append(f"{indent}{'ROOT' if parent_list[joint] < 0 else 'JOINT'} {names[joint]}")
        lines.append(f"{indent}{{")
        lines.append(f"{indent}\tOFFSET {numbers(offsets[joint])}")
        joint_channels = written_channels[position]
        lines.append(f"{indent}\tCHANNELS {len(joint_channels)}" + "".join(f" {name}" for name in joint_channels))
        open_joints.append(joint)
    close_until(0)
    lines.append("MOTION")
    lines.append(f"Frames: {frame_count}")
    lines.append(f"Frame Time: {np.format_float_positional(seconds, trim='-')}")
    header = "\n".join(lines) + "\n"
    if frame_count == 0 or motion.shape[1] == 0:
        return header + "\n" * frame_count
    cleaned = np.round(motion, int(precision)) + 0.0
    # One formatting call for the whole block instead of one per frame.
    row_format = " ".join([number] * motion.shape[1]) + "\n"
    return header + (row_format * frame_count) % tuple(cleaned.ravel().tolist())


def write_bvh(path: str | os.PathLike, *motion, **options) -> None:
    """Write ``format_bvh(*motion, **options)`` to ``path`` atomically.

    The arguments after ``path`` are :func:`format_bvh`'s (one signature,
    documented there). The text goes to a temporary file in the same
    directory, which then replaces ``path`` in one ``os.replace``: readers
    see the old file or the new one, never half of it; bad motion raises
    before anything is written.
    """
    write_text(path, format_bvh(*motion, **options))
